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
