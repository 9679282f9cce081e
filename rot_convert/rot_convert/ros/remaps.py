"""
Remap rules from the command line, and the ones that match nothing of a node.

A rule ``-r FROM:=TO`` (or ``--remap``, optionally ``NODE:FROM:=TO``) whose FROM names none of
the node's topics or services does nothing, silently. The usual cause is the shell: bash expands
an unquoted ``~/in/imu:=/imu/data`` to ``$HOME/in/imu:=/imu/data``. :func:`unmatched` finds such
rules so the node can name them in a warning at start-up.

"""

import os
from typing import NamedTuple


class Rule(NamedTuple):
    """One remap rule as typed: ``node`` (or None), ``source``, ``target``, the ``text``."""

    node: object
    source: str
    target: str
    text: str


def rules(argv):
    """
    Return the topic and service remap rules in the ``--ros-args`` parts of argv.

    ``__ns`` and ``__node`` are left out. A ``--ros-args`` part ends at ``--`` or at the next
    ``--ros-args``; rules with a ``rostopic://`` or ``rosservice://`` prefix keep it in
    ``source``.

    """
    found = []
    inside = False
    items = iter(argv or ())
    for item in items:
        if item == '--ros-args':
            inside = True
        elif item == '--':
            inside = False
        elif inside and item in ('-r', '--remap'):
            text = next(items, '')
            rule = _parse(text)
            if rule is not None:
                found.append(rule)
    return found


def _parse(text):
    source, sep, target = text.partition(':=')
    if not sep:
        return None
    node = None
    scheme = ''
    for prefix in ('rostopic://', 'rosservice://'):
        if source.startswith(prefix):
            scheme, source = prefix, source[len(prefix):]
    if ':' in source:
        node, _, source = source.partition(':')
    if source.startswith('__'):
        return None  # __ns, __node, __name: not a topic or service
    return Rule(node, scheme + source, target, text)


def unmatched(found, node_name, names, expand):
    """
    Return ``(rule, reason)`` for each rule of `found` that applies to none of `names`.

    `names` are the node's topic and service names as expanded without remapping (for example
    ``/rot_convert/in/imu``); ``expand(name)`` expands a rule's source the same way (rclpy's
    ``node.resolve_topic_name(name, only_expand=True)``).

    """
    result = []
    names = set(names)
    for rule in found:
        if rule.node is not None and rule.node != node_name:
            result.append((rule, f'it is for node {rule.node!r}, this node is {node_name!r}'))
            continue
        source = rule.source.split('://', 1)[-1]
        try:
            expanded = expand(source)
        except Exception as exc:  # noqa: BLE001 - any invalid name is reported, not raised
            result.append((rule, f'{source!r} is not a valid name ({exc})'))
            continue
        if expanded in names:
            continue
        reason = f'{expanded} is not a topic or service of this node'
        home = os.path.expanduser('~')
        if home not in ('', '~', '/') and source.startswith(home + '/'):
            reason += (f"; {home} looks like a '~' the shell expanded: quote the rule, "
                       f"-r '~{source[len(home):]}:={rule.target}'")
        result.append((rule, reason))
    return result
