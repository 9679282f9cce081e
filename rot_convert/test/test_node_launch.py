"""
The launch file and the params file ship with the package and are well formed.

`launch` is not installable here, so the launch file is parsed and its launch arguments are read
from its syntax tree; the YAML is exercised on a real node in test_node_startup.py.
"""

import ast

import yaml

from rot_convert.testing.processes import package_file

LAUNCH = package_file('launch', 'converter.launch.py')
CONFIG = package_file('config', 'converter.yaml')


def test_launch_file_parses_and_defines_generate_launch_description():
    tree = ast.parse(LAUNCH.read_text(), str(LAUNCH))
    functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    assert 'generate_launch_description' in functions
    strings = {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant)
               and isinstance(n.value, str)}
    assert {'namespace', 'params_file', 'node_name', 'converter', 'rot_convert',
            'converter.yaml'} <= strings


def test_launch_file_offers_a_remap_argument_per_topic():
    tree = ast.parse(LAUNCH.read_text())
    # Read only the module's literal tables (INPUTS, OUTPUTS), not its imports.
    tables = {n.targets[0].id: n.value for n in tree.body
              if isinstance(n, ast.Assign) and isinstance(n.targets[0], ast.Name)}
    assert ast.literal_eval(tables['INPUTS']) == ('pose', 'quaternion', 'euler', 'rodrigues',
                                                  'rotation_vector', 'imu', 'odom', 'transform')
    assert ast.literal_eval(tables['OUTPUTS']) == ('quaternion', 'euler', 'rodrigues',
                                                   'rotation_vector', 'pose')
    assert 'REMAPS' in tables


def test_params_file_holds_the_documented_defaults():
    params = yaml.safe_load(CONFIG.read_text())['/**']['ros__parameters']
    assert params == {
        'euler_convention': 'sxyz', 'degrees': False,
        'inputs': ['pose', 'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'imu', 'odom',
                   'transform'],
        'outputs': ['quaternion', 'euler', 'rodrigues', 'rotation_vector', 'pose']}


def test_setup_py_installs_launch_and_config():
    setup = package_file('setup.py').read_text()
    assert "glob('launch/*.launch.py')" in setup and "glob('config/*.yaml')" in setup
