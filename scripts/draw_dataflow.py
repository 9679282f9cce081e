#!/usr/bin/env python3
"""
Draw docs/dataflow.svg from the node's own tables.

The inputs and outputs come from the topic table (``rot_convert.ros.topics``), the parameter box
from the parameter records (``rot_convert.ros.parameters``) and the service boxes from
``rot_convert_interfaces/srv/ConvertRotation.srv``, so the picture cannot drift from the node:
``test_docs_dataflow.py`` checks that the committed file is what this script draws.

Usage (in the project's environment, ``source scripts/env.sh``)::

    python scripts/draw_dataflow.py            # rewrite docs/dataflow.svg
    python scripts/draw_dataflow.py --check    # exit 1 if docs/dataflow.svg is stale
"""

import argparse
from html import escape
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
SVG = ROOT / 'docs' / 'dataflow.svg'
SRV = ROOT / 'rot_convert_interfaces' / 'srv' / 'ConvertRotation.srv'

WIDTH = 1240
BOX_HEIGHT = 50
IN_STEP = 60
OUT_STEP = 64
TOP = 92

STYLE = """\
    <style>
      text { font-family: 'DejaVu Sans', 'Helvetica', 'Arial', sans-serif; fill: #222; }
      .mono { font-family: 'DejaVu Sans Mono', 'Menlo', 'Consolas', monospace; }
      .topic { font-size: 14px; font-weight: bold; }
      .type { font-size: 12px; fill: #444; }
      .field { font-size: 11px; fill: #666; font-style: italic; }
      .small { font-size: 12px; }
      .tiny { font-size: 11px; fill: #444; }
      .heading { font-size: 16px; font-weight: bold; }
      .title { font-size: 20px; font-weight: bold; }
      .in { fill: #e8f1fb; stroke: #3d7cc9; stroke-width: 1.5; }
      .out { fill: #eaf6ea; stroke: #3f9a45; stroke-width: 1.5; }
      .diag { fill: #f3f3f3; stroke: #888; stroke-width: 1.5; }
      .node { fill: #fffaf0; stroke: #c98a1c; stroke-width: 2; }
      .part { fill: #ffffff; stroke: #c98a1c; stroke-width: 1.2; }
      .hub { fill: #fdecc8; stroke: #c98a1c; stroke-width: 2; }
      .params { fill: #fff3dc; stroke: #c98a1c; stroke-width: 1.2; stroke-dasharray: 5 3; }
      .srv { fill: #f4ecfa; stroke: #8a55b8; stroke-width: 1.5; }
      .flow { stroke: #555; stroke-width: 1.3; fill: none; marker-end: url(#arrow); }
      .dash { stroke: #c98a1c; stroke-width: 1.2; fill: none; stroke-dasharray: 4 3;
              marker-end: url(#arrow); }
    </style>"""

NUMBER_WORDS = ('no', 'one', 'two', 'three', 'four', 'five', 'six', 'seven', 'eight', 'nine',
                'ten', 'eleven', 'twelve')


def count_words(n):
    """Return n in words for the picture's description (digits beyond twelve)."""
    return NUMBER_WORDS[n] if n < len(NUMBER_WORDS) else str(n)


def short_content(content, room):
    """Return a topic's content text as a box label of at most ``room`` characters."""
    text = content.replace('`', '')
    for stop in (' (', ';', ' = '):
        text = text.split(stop)[0]
    if len(text) > room and ', ' in text:
        text = text.split(', ')[0]
    return text if len(text) <= room else text[:room - 1].rstrip(' ,') + '…'


def short_type(type_name):
    """Return ``pkg/msg/Name`` as ``pkg/Name``."""
    return type_name.replace('/msg/', '/')


def default_text(parameter):
    """Return a parameter's default as the box shows it."""
    value = parameter.default
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, list):
        return f'all {len(value)}'
    return str(value)


def service_fields(path=SRV):
    """Return (request field names, response field names) of the .srv file, in order."""
    request, response = [], []
    part = request
    for line in path.read_text().splitlines():
        line = line.split('#')[0].strip()
        if line == '---':
            part = response
        elif line:
            part.append(line.split()[1])
    return request, response


def _topic_box(x, y, width, klass, topic):
    name_x = x + 12
    end_x = x + width - 12
    # About 8.4 px per character of the bold 14 px name, 5.6 px per character of the label.
    room = int((width - 24 - 8.4 * len(topic.relative) - 12) / 5.6)
    return [
        f'    <rect x="{x}" y="{y}" width="{width}" height="{BOX_HEIGHT}" rx="6" '
        f'class="{klass}"/>',
        f'    <text x="{name_x}" y="{y + 21}" class="mono topic">{escape(topic.relative)}</text>',
        f'    <text x="{end_x}" y="{y + 21}" class="field" text-anchor="end">'
        f'{escape(short_content(topic.content, room))}</text>',
        f'    <text x="{name_x}" y="{y + 41}" class="mono type">'
        f'{escape(short_type(topic.type_name))}</text>',
    ]


def _field_lines(x, y, fields, per_line=2):
    lines = []
    for k in range(0, len(fields), per_line):
        chunk = ', '.join(fields[k:k + per_line])
        tail = ',' if k + per_line < len(fields) else ''
        lines.append(f'  <text x="{x}" y="{y + 18 * (k // per_line)}" class="mono tiny">'
                     f'{escape(chunk + tail)}</text>')
    return lines


def render(inputs, outputs, parameters, request, response):
    """Return the SVG text for the given topic records, parameter records and service fields."""
    n_in, n_out = len(inputs), len(outputs)
    in_bottom = TOP + (n_in - 1) * IN_STEP + BOX_HEIGHT
    params_top = 370
    params_height = 78 + 17 * len(parameters)
    node_bottom = max(in_bottom, params_top + params_height + 72) + 18
    srv_top = node_bottom + 70
    srv_height = 60 + 18 * ((max(len(request), len(response)) + 1) // 2)
    height = srv_top + srv_height + 60
    hub_y = 238
    adapter_top, adapter_bottom = 126, 350

    svg = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        "<!-- Drawn by scripts/draw_dataflow.py from the node's topic table, parameter records "
        'and service definition; do not edit by hand. -->',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" '
        f'viewBox="0 0 {WIDTH} {height}"',
        '     role="img" aria-labelledby="title desc">',
        '  <title id="title">rot_convert data flow</title>',
        f'  <desc id="desc">{count_words(n_in).capitalize()} input topics on the left go through '
        "the converter node's message adapters into the core's unit-quaternion hub and out as "
        f'{count_words(n_out)} output topics on the right; the node also publishes /diagnostics '
        'and serves the ~/convert service, whose request goes through the same core to the '
        'response.</desc>',
        '  <defs>',
        '    <marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" '
        'markerHeight="7" orient="auto-start-reverse">',
        '      <path d="M 0 0 L 10 5 L 0 10 z" fill="#555"/>',
        '    </marker>',
        STYLE,
        '  </defs>',
        f'  <rect x="0" y="0" width="{WIDTH}" height="{height}" fill="#ffffff"/>',
        '  <text x="20" y="32" class="title">rot_convert: data flow</text>',
        '  <text x="20" y="52" class="small">message → tuple → core (unit quaternion hub) → '
        'tuple → message. Topic names are private: ~ = node namespace + name, /rot_convert by '
        'default.</text>',
        f'  <!-- Inputs: {n_in} topics -->',
        '  <text x="20" y="80" class="heading">inputs (subscriptions)</text>',
        '  <g>',
    ]
    for k, topic in enumerate(inputs):
        svg += _topic_box(20, TOP + k * IN_STEP, 340, 'in', topic)
    svg += ['  </g>', '  <g>']
    for k in range(n_in):
        y_from = TOP + k * IN_STEP + 25
        y_to = adapter_top + 16 + round(k * (adapter_bottom - adapter_top - 32) / max(1, n_in - 1))
        svg.append(f'    <path d="M 360 {y_from} L 418 {y_to}" class="flow"/>')
    svg += [
        '  </g>',
        '  <!-- The node -->',
        f'  <rect x="400" y="66" width="450" height="{node_bottom - 66}" rx="10" class="node"/>',
        '  <text x="416" y="90" class="heading">node /rot_convert</text>',
        '  <text x="416" y="108" class="mono tiny">python -m rot_convert · ros2 run rot_convert '
        'converter</text>',
        f'  <rect x="420" y="{adapter_top}" width="120" height="{adapter_bottom - adapter_top}" '
        'rx="6" class="part"/>',
        '  <text x="480" y="212" class="small" text-anchor="middle" font-weight="bold">message'
        '</text>',
        '  <text x="480" y="228" class="small" text-anchor="middle" font-weight="bold">→ tuple'
        '</text>',
        '  <text x="480" y="248" class="tiny" text-anchor="middle">adapters</text>',
        '  <text x="480" y="263" class="mono tiny" text-anchor="middle">ros/messages.py</text>',
        '  <text x="480" y="283" class="tiny" text-anchor="middle">header kept</text>',
        f'  <circle cx="635" cy="{hub_y}" r="76" class="hub"/>',
        '  <text x="635" y="202" class="heading" text-anchor="middle">core</text>',
        '  <text x="635" y="224" class="mono tiny" text-anchor="middle">to_quaternion</text>',
        '  <text x="635" y="243" class="small" text-anchor="middle" font-weight="bold">'
        'unit quaternion</text>',
        '  <text x="635" y="259" class="mono tiny" text-anchor="middle">x y z w, w ≥ 0</text>',
        '  <text x="635" y="278" class="mono tiny" text-anchor="middle">from_quaternion</text>',
        f'  <rect x="730" y="{adapter_top}" width="104" height="{adapter_bottom - adapter_top}" '
        'rx="6" class="part"/>',
        '  <text x="782" y="212" class="small" text-anchor="middle" font-weight="bold">tuple'
        '</text>',
        '  <text x="782" y="228" class="small" text-anchor="middle" font-weight="bold">'
        '→ message</text>',
        '  <text x="782" y="248" class="tiny" text-anchor="middle">one per</text>',
        '  <text x="782" y="263" class="tiny" text-anchor="middle">enabled output,</text>',
        '  <text x="782" y="278" class="tiny" text-anchor="middle">input\'s header</text>',
        f'  <path d="M 540 {hub_y} L 557 {hub_y}" class="flow"/>',
        f'  <path d="M 711 {hub_y} L 728 {hub_y}" class="flow"/>',
        f'  <path d="M 635 {params_top - 2} L 635 {hub_y + 78}" class="dash"/>',
        f'  <rect x="420" y="{params_top}" width="414" height="{params_height}" rx="6" '
        'class="params"/>',
        f'  <text x="432" y="{params_top + 20}" class="small" font-weight="bold">parameters '
        '(validated on set, apply from the next message)</text>',
        '  <g class="tiny">',
    ]
    for k, parameter in enumerate(parameters):
        y = params_top + 40 + 17 * k
        svg.append(f'    <text x="432" y="{y}">{escape(parameter.name)}</text>'
                   f'<text x="600" y="{y}">{escape(parameter.type_name)}</text>'
                   f'<text x="670" y="{y}">{escape(default_text(parameter))}</text>'
                   + (f'<text x="740" y="{y}">read-only</text>'
                      if parameter.read_only else ''))
    qos_y = params_top + 40 + 17 * len(parameters) + 4
    svg += [
        '  </g>',
        f'  <text x="432" y="{qos_y}" class="tiny">QoS: subscriptions best effort, publishers '
        'reliable, depth 10;</text>',
        f'  <text x="432" y="{qos_y + 16}" class="tiny">per topic: '
        'qos_overrides.&lt;topic&gt;.{subscription,publisher}.*</text>',
    ]
    note_y = params_top + params_height + 24
    svg += [
        f'  <text x="625" y="{note_y}" class="tiny" text-anchor="middle">bad message (NaN, ∞, '
        'zero quaternion): nothing published,</text>',
        f'  <text x="625" y="{note_y + 15}" class="tiny" text-anchor="middle">throttled warning, '
        'counted; an output that cannot represent</text>',
        f'  <text x="625" y="{note_y + 30}" class="tiny" text-anchor="middle">a rotation (180° '
        'has no Gibbs vector) is skipped for that message</text>',
        f'  <!-- Outputs: {n_out} topics -->',
        '  <text x="890" y="80" class="heading">outputs (publishers)</text>',
        '  <g>',
    ]
    for k, topic in enumerate(outputs):
        svg += _topic_box(890, TOP + k * OUT_STEP, 330, 'out', topic)
    svg += ['  </g>', '  <g>']
    for k in range(n_out):
        y_from = adapter_top + 24 + round(k * (adapter_bottom - adapter_top - 48)
                                          / max(1, n_out - 1))
        svg.append(f'    <path d="M 834 {y_from} L 888 {TOP + k * OUT_STEP + 25}" class="flow"/>')
    diag_y = TOP + n_out * OUT_STEP + 56
    svg += [
        '  </g>',
        f'  <rect x="890" y="{diag_y}" width="330" height="70" rx="6" class="diag"/>',
        f'  <text x="902" y="{diag_y + 21}" class="mono topic">/diagnostics</text>',
        f'  <text x="902" y="{diag_y + 40}" class="mono type">diagnostic_msgs/DiagnosticArray'
        '</text>',
        f'  <text x="902" y="{diag_y + 58}" class="tiny">about 1 Hz: received, converted, '
        'rejected per input</text>',
        f'  <path d="M 850 {diag_y + 35} L 888 {diag_y + 35}" class="flow"/>',
        '  <!-- The service -->',
        f'  <text x="20" y="{srv_top - 16}" class="heading">service ~/convert  '
        '(rot_convert_interfaces/srv/ConvertRotation)</text>',
        f'  <rect x="20" y="{srv_top}" width="340" height="{srv_height}" rx="6" class="srv"/>',
        f'  <text x="32" y="{srv_top + 22}" class="small" font-weight="bold">request</text>',
    ]
    svg += _field_lines(32, srv_top + 44, request)
    middle = srv_top + srv_height // 2
    svg += [
        f'  <rect x="400" y="{middle - 55}" width="450" height="110" rx="10" class="node"/>',
        f'  <circle cx="625" cy="{middle}" r="44" class="hub"/>',
        f'  <text x="625" y="{middle - 4}" class="heading" text-anchor="middle">core</text>',
        f'  <text x="625" y="{middle + 14}" class="mono tiny" text-anchor="middle">convert()'
        '</text>',
        f'  <text x="420" y="{middle - 27}" class="tiny">same node and core,</text>',
        f'  <text x="420" y="{middle - 12}" class="tiny">no topics involved</text>',
        f'  <text x="830" y="{middle - 27}" class="tiny" text-anchor="end">any of 7 '
        'representations</text>',
        f'  <text x="830" y="{middle - 12}" class="tiny" text-anchor="end">in and out</text>',
        f'  <rect x="890" y="{srv_top}" width="330" height="{srv_height}" rx="6" class="srv"/>',
        f'  <text x="902" y="{srv_top + 22}" class="small" font-weight="bold">response</text>',
    ]
    svg += _field_lines(902, srv_top + 44, response)
    svg += [
        f'  <path d="M 360 {middle} L 579 {middle}" class="flow"/>',
        f'  <path d="M 669 {middle} L 888 {middle}" class="flow"/>',
        f'  <text x="20" y="{height - 20}" class="tiny">Types are ROS 2 interfaces; angles in '
        'radians unless a degrees setting says otherwise. Remap any topic with --ros-args -r '
        "'~/in/imu:=/imu/data'.</text>",
        '</svg>',
    ]
    return '\n'.join(svg) + '\n'


def draw():
    """Return the SVG text of the node as it is now."""
    sys.path.insert(0, str(ROOT / 'rot_convert'))  # this checkout's tables, not an install's
    from rot_convert.ros.parameters import PARAMETERS
    from rot_convert.ros.topics import INPUTS, OUTPUTS

    request, response = service_fields()
    return render(INPUTS, OUTPUTS, PARAMETERS, request, response)


def main(argv=None):
    """Write docs/dataflow.svg, or with --check only compare it."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--check', action='store_true',
                        help='exit 1 if docs/dataflow.svg differs from what would be drawn')
    args = parser.parse_args(argv)
    text = draw()
    if args.check:
        if SVG.read_text() != text:
            print(f'{SVG} is stale: run python scripts/draw_dataflow.py', file=sys.stderr)
            return 1
        return 0
    SVG.write_text(text)
    return 0


#: What the README's alt text says: "N input topics ... M output topics".
ALT_COUNTS = re.compile(r'(\d+) input topics .* (\d+) output topics')

if __name__ == '__main__':
    sys.exit(main())
