"""
The launch file and the params file ship with the package and are well formed.

`launch` is not installable here, so the launch file is parsed and read from its syntax tree; the
YAML is exercised on a real node in test_node_startup.py. Their topics, parameters and defaults
are checked against the node's tables in test_docs_reference.py.
"""

import ast

from rot_convert.testing.processes import package_file

LAUNCH = package_file('launch', 'converter.launch.py')


def test_launch_file_parses_and_defines_generate_launch_description():
    tree = ast.parse(LAUNCH.read_text(), str(LAUNCH))
    functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    assert 'generate_launch_description' in functions
    strings = {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant)
               and isinstance(n.value, str)}
    assert {'namespace', 'params_file', 'node_name', 'converter', 'rot_convert',
            'converter.yaml'} <= strings


def test_setup_py_installs_launch_and_config():
    setup = package_file('setup.py').read_text()
    assert "glob('launch/*.launch.py')" in setup and "glob('config/*.yaml')" in setup


def _node_keywords(tree):
    [node] = [n for n in ast.walk(tree) if isinstance(n, ast.Call)
              and getattr(n.func, 'id', '') == 'Node']
    return {k.arg: ast.unparse(k.value) for k in node.keywords}


def test_colour_codes_only_on_a_terminal():
    """Issue 24: a pseudo-terminal (and so rcutils' colours) only when launch's stdout is one."""
    keywords = _node_keywords(ast.parse(LAUNCH.read_text(), str(LAUNCH)))
    assert keywords['emulate_tty'] == 'sys.stdout.isatty()'
    assert keywords['output'] == "'screen'"


def test_the_converter_exiting_ends_the_launch_non_zero_if_it_failed():
    """Issue 24: OnProcessExit on the node -> Shutdown; a non-zero exit raises (launch exits 1)."""
    tree = ast.parse(LAUNCH.read_text(), str(LAUNCH))
    source = ast.unparse(tree)
    assert 'RegisterEventHandler(OnProcessExit(target_action=node, on_exit=_on_exit))' in source
    handler = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == '_on_exit')
    text = ast.unparse(handler)
    assert 'Shutdown(reason=reason)' in text and 'event.returncode != 0' in text
    failed = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == '_failed')
    assert any(isinstance(n, ast.Raise) for n in ast.walk(failed))
