"""
One source for the node's reference tables (issue 17.5): the docs and shipped files are checked.

The sources are the node's topic table (``rot_convert.ros.topics``: names, message types and
contents of ``~/in/*`` and ``~/out/*``) and its parameter records (``rot_convert.ros.parameters``:
the descriptors, defaults and read-only flags). Checked against them, so that a change in one
place without the others fails here:

- the topic and parameter tables of README.md and docs/node.md (names, order, message types,
  contents; parameter types, defaults, read-only flags);
- config/converter.yaml (every parameter, its default, a comment above it);
- the launch file (its remap arguments come from the topic table; parameters from the params
  file).
"""

import ast
import re

import pytest
from rot_convert.testing.processes import package_file, repository_root
import yaml


pytestmark = pytest.mark.ros  # imports the node's modules (rclpy, message packages)

REPO = repository_root()
DOCS = ('README.md', 'docs/node.md')
NUMBER_WORDS = {1: 'one', 2: 'two', 3: 'three', 4: 'four', 5: 'five', 6: 'six', 7: 'seven',
                8: 'eight', 9: 'nine', 10: 'ten'}


# -- the sources ---------------------------------------------------------------------------------

def topic_table():
    """Return {'in': [Topic...], 'out': [Topic...]}: the node's topic table."""
    from rot_convert.ros.topics import INPUTS, OUTPUTS

    return {'in': list(INPUTS), 'out': list(OUTPUTS)}


def parameter_table():
    """Return {name: Parameter}: the node's parameter records (the descriptors' source)."""
    from rot_convert.ros.parameters import PARAMETERS

    return {p.name: p for p in PARAMETERS}


def _docs_type(topic):
    return topic.type_name.replace('/msg/', '/')  # the docs write geometry_msgs/PoseStamped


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


def _yaml_value(value):
    return list(value) if isinstance(value, tuple) else value


def _render(value):
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, (list, tuple)):
        return '[%s]' % ', '.join(value)
    return str(value)


# -- the tests -----------------------------------------------------------------------------------

@pytest.mark.parametrize('path', DOCS)
@pytest.mark.parametrize('direction,header', [('in', 'input'), ('out', 'output')])
def test_topic_tables_match_the_topic_table(path, direction, header):
    rows = _tables(_section(_doc(path), 'Topics')).get(header)
    assert rows, f'{path}: no "{header}" table under ## Topics'
    documented = [tuple(row[:3]) for row in rows]
    expected = [(f'`{t.relative}`', _docs_type(t), t.content) for t in topic_table()[direction]]
    assert documented == expected, f'{path} ## Topics drifted from rot_convert.ros.topics'


@pytest.mark.parametrize('path', DOCS)
def test_parameter_tables_match_the_descriptors_and_defaults(path):
    rows = _tables(_section(_doc(path), 'Parameters')).get('name')
    assert rows, f'{path}: no parameter table under ## Parameters'
    params = parameter_table()
    assert [row[0] for row in rows] == [f'`{name}`' for name in params], path
    for row in rows:
        p = params[row[0].strip('`')]
        assert row[1] == p.type_name, (path, p.name, row[1])
        assert f'`{_render(p.default)}`' in row[2], (path, p.name, row[2], p.default)
        if isinstance(p.default, (list, tuple)):  # "all eight: [...]" must count right
            words = re.match(r'all (\w+):', row[2])
            assert words and words.group(1) == NUMBER_WORDS[len(p.default)], (path, row[2])
        assert row[3].startswith('no') is p.read_only, (path, p.name, row[3])
        assert ('read-only' in row[3]) is p.read_only, (path, p.name, row[3])


def test_params_file_holds_every_parameter_with_its_default_and_a_comment():
    path = package_file('config', 'converter.yaml')
    text = path.read_text()
    params = parameter_table()
    values = yaml.safe_load(text)['/**']['ros__parameters']
    assert values == {name: _yaml_value(p.default) for name, p in params.items()}
    lines = [line.strip() for line in text.splitlines()]
    keys = [f'{name}:' for name in params]
    for name, p in params.items():
        index = next(i for i, line in enumerate(lines) if line.startswith(f'{name}:'))
        # The comment block above the key, or above the group of keys it belongs to.
        while index > 0 and any(lines[index - 1].startswith(k) for k in keys):
            index -= 1
        comment = []
        while index > 0 and lines[index - 1].startswith('#'):
            index -= 1
            comment.insert(0, lines[index])
        assert comment, f'config/converter.yaml: no comment above {name}'
        assert ('read-only' in ' '.join(comment)) is p.read_only, (name, comment)


def test_params_file_comments_name_only_real_topics_in_its_qos_example():
    text = package_file('config', 'converter.yaml').read_text()
    topics = {t.relative.replace('~', '/rot_convert') for ts in topic_table().values() for t in ts}
    for name in re.findall(r'/rot_convert/(?:in|out)/\w+', text):
        assert name in topics, name


def _launch_tree():
    path = package_file('launch', 'converter.launch.py')
    return ast.parse(path.read_text(), str(path))


def test_launch_file_takes_its_remap_arguments_from_the_topic_table():
    tree = _launch_tree()
    strings = {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant)
               and isinstance(n.value, str)}
    assert {'namespace', 'node_name', 'params_file', 'log_level'} <= strings
    imports = {(n.module, a.name) for n in tree.body if isinstance(n, ast.ImportFrom)
               for a in n.names}
    assert ('rot_convert.ros.topics', 'TOPICS') in imports
    # No copy of a topic name in the launch file: every remap argument comes from the table.
    names = {t.name for ts in topic_table().values() for t in ts}
    arguments = {t.launch_argument for ts in topic_table().values() for t in ts}
    assert not (strings & (names | arguments)), strings & (names | arguments)
    source = ast.unparse(tree)
    assert 'topic.launch_argument' in source and 'topic.relative' in source


def test_launch_file_passes_parameters_only_through_the_params_file():
    tree = _launch_tree()
    nodes = [n for n in ast.walk(tree) if isinstance(n, ast.Call)
             and getattr(n.func, 'id', getattr(n.func, 'attr', '')) == 'Node']
    assert len(nodes) == 1
    keywords = {k.arg: k.value for k in nodes[0].keywords}
    # Parameters come from the params file (config/converter.yaml, checked above), not a
    # parallel dict of names and defaults in the launch file.
    assert ast.unparse(keywords['parameters']) == "[LaunchConfiguration('params_file')]"
