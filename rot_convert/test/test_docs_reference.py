"""
One source for the node's reference tables (issue 17.5): the docs and shipped files are checked.

The sources are the node's topic table (names and message types of ``~/in/*`` and ``~/out/*``)
and its parameter descriptors with their defaults. Checked against them, so that a change in one
place without the others fails here:

- the topic and parameter tables of README.md and docs/node.md (names, order, message types,
  parameter types, defaults, read-only flags);
- config/converter.yaml (every parameter, its default, a comment above it);
- the launch file (a remap argument for every topic; parameters come from the params file).
"""

import ast
import re

import pytest
import yaml

from rot_convert.testing.processes import package_file, repository_root

pytestmark = pytest.mark.ros  # imports the node's modules (rclpy, message packages)

REPO = repository_root()
DOCS = ('README.md', 'docs/node.md')
NUMBER_WORDS = {1: 'one', 2: 'two', 3: 'three', 4: 'four', 5: 'five', 6: 'six', 7: 'seven',
                8: 'eight', 9: 'nine', 10: 'ten'}
PARAMETER_TYPES = {'PARAMETER_BOOL': 'bool', 'PARAMETER_STRING': 'string',
                   'PARAMETER_STRING_ARRAY': 'string[]', 'PARAMETER_DOUBLE': 'double',
                   'PARAMETER_INTEGER': 'integer'}


# -- the sources ---------------------------------------------------------------------------------

def _type_name(msg_class):
    return '%s/%s' % (msg_class.__module__.split('.')[0], msg_class.__name__)


def topic_table():
    """Return {'in': [(name, 'pkg/Type')...], 'out': [...]} from the node's topic table."""
    from rot_convert.ros import messages, settings

    return {'in': [(name, _type_name(messages.INPUT_TYPES[name])) for name in settings.INPUTS],
            'out': [(name, _type_name(messages.OUTPUT_TYPES[name])) for name in settings.OUTPUTS]}


def parameter_table():
    """Return {name: (type, default, read_only)} from the node's descriptors and defaults."""
    from rcl_interfaces.msg import ParameterType

    from rot_convert.ros import node, settings

    names = {getattr(ParameterType, k): v for k, v in PARAMETER_TYPES.items()}
    return {name: (names[d.type], settings.DEFAULTS[name], bool(d.read_only))
            for name, d in node._parameter_descriptors().items()}


# -- reading the docs ----------------------------------------------------------------------------

def _section(text, heading):
    match = re.search(r'^## %s\n(.*?)(?=^## |\Z)' % re.escape(heading), text, re.S | re.M)
    assert match, f'no "## {heading}" section'
    return match.group(1)


def _tables(section):
    """Return {first header cell: [row cells...]} of the Markdown tables in `section`."""
    tables = {}
    for block in re.findall(r'(?:^\|.*\|\n)+', section, re.M):
        lines = block.strip().splitlines()
        rows = [[c.strip() for c in line.strip().strip('|').split('|')] for line in lines]
        tables[rows[0][0]] = rows[2:]
    return tables


def _doc(path):
    if REPO is None:
        pytest.skip('README.md and docs/ are not here: not a repository checkout')
    return (REPO / path).read_text()


def _render(value):
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, (list, tuple)):
        return '[%s]' % ', '.join(value)
    return str(value)


# -- the tests -----------------------------------------------------------------------------------

@pytest.mark.parametrize('path', DOCS)
@pytest.mark.parametrize('direction,header', [('in', 'input'), ('out', 'output')])
def test_topic_tables_name_every_topic_in_order_with_its_type(path, direction, header):
    rows = _tables(_section(_doc(path), 'Topics')).get(header)
    assert rows, f'{path}: no "{header}" table under ## Topics'
    documented = [(row[0], row[1]) for row in rows]
    expected = [(f'`~/{direction}/{name}`', msg_type)
                for name, msg_type in topic_table()[direction]]
    assert documented == expected, f'{path} ## Topics drifted from the topic table'


@pytest.mark.parametrize('path', DOCS)
def test_parameter_tables_match_the_descriptors_and_defaults(path):
    rows = _tables(_section(_doc(path), 'Parameters')).get('name')
    assert rows, f'{path}: no parameter table under ## Parameters'
    params = parameter_table()
    assert [row[0] for row in rows] == [f'`{name}`' for name in params], path
    for row in rows:
        name = row[0].strip('`')
        param_type, default, read_only = params[name]
        assert row[1] == param_type, (path, name, row[1])
        assert f'`{_render(default)}`' in row[2], (path, name, row[2], default)
        if isinstance(default, list):  # "all eight: [...]" must count right
            words = re.match(r'all (\w+):', row[2])
            assert words and words.group(1) == NUMBER_WORDS[len(default)], (path, name, row[2])
        assert row[3].startswith('no') is read_only, (path, name, row[3], read_only)
        assert ('read-only' in row[3]) is read_only, (path, name, row[3])


def test_params_file_holds_every_parameter_with_its_default_and_a_comment():
    path = package_file('config', 'converter.yaml')
    text = path.read_text()
    params = parameter_table()
    values = yaml.safe_load(text)['/**']['ros__parameters']
    assert values == {name: default for name, (_, default, _) in params.items()}
    lines = [line.strip() for line in text.splitlines()]
    keys = [f'{name}:' for name in params]
    for name, (_, _, read_only) in params.items():
        index = next(i for i, line in enumerate(lines) if line.startswith(f'{name}:'))
        # The comment block above the key, or above the group of keys it belongs to.
        while index > 0 and any(lines[index - 1].startswith(k) for k in keys):
            index -= 1
        comment = []
        while index > 0 and lines[index - 1].startswith('#'):
            index -= 1
            comment.insert(0, lines[index])
        assert comment, f'config/converter.yaml: no comment above {name}'
        assert ('read-only' in ' '.join(comment)) is read_only, (name, comment)


def test_params_file_comments_name_only_real_topics_in_its_qos_example():
    text = package_file('config', 'converter.yaml').read_text()
    topics = {f'/rot_convert/{d}/{n}' for d, rows in topic_table().items() for n, _ in rows}
    for name in re.findall(r'/rot_convert/(?:in|out)/\w+', text):
        assert name in topics, name


def _launch_tree():
    path = package_file('launch', 'converter.launch.py')
    return ast.parse(path.read_text(), str(path))


def test_launch_file_offers_a_remap_argument_for_every_topic_of_the_table():
    tree = _launch_tree()
    strings = {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant)
               and isinstance(n.value, str)}
    assert {'namespace', 'node_name', 'params_file', 'log_level'} <= strings
    tables = {n.targets[0].id: n.value for n in tree.body
              if isinstance(n, ast.Assign) and isinstance(n.targets[0], ast.Name)}
    if 'INPUTS' in tables and isinstance(tables['INPUTS'], ast.Tuple):
        # The launch file keeps its own copy of the topic names: it must equal the table.
        assert ast.literal_eval(tables['INPUTS']) == tuple(n for n, _ in topic_table()['in'])
        assert ast.literal_eval(tables['OUTPUTS']) == tuple(n for n, _ in topic_table()['out'])
    else:
        imported = {alias.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)
                    and (n.module or '').startswith('rot_convert') for alias in n.names}
        assert imported, 'the launch file neither lists the topics nor imports the topic table'
    # One argument per topic, named <direction>_<name>, declared from the REMAPS table.
    assert "f'{direction}_{name}'" in ast.unparse(tree) or all(
        f'{d}_{n}' in strings for d, rows in topic_table().items() for n, _ in rows)


def test_launch_file_passes_parameters_only_through_the_params_file():
    tree = _launch_tree()
    nodes = [n for n in ast.walk(tree) if isinstance(n, ast.Call)
             and getattr(n.func, 'id', getattr(n.func, 'attr', '')) == 'Node']
    assert len(nodes) == 1
    keywords = {k.arg: k.value for k in nodes[0].keywords}
    # Parameters come from the params file (config/converter.yaml, checked above), not a
    # parallel dict of names and defaults in the launch file.
    assert ast.unparse(keywords['parameters']) == "[LaunchConfiguration('params_file')]"
