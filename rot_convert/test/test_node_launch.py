"""
The launch file and the params file ship with the package and are well formed.

`launch` is not installable here, so the launch file is compiled and its launch arguments are read
from its syntax tree; the YAML is exercised on a real node in test_node_startup.py.
"""

import ast

from conftest import PACKAGE_SOURCE
import yaml

LAUNCH = PACKAGE_SOURCE / 'launch' / 'converter.launch.py'
CONFIG = PACKAGE_SOURCE / 'config' / 'converter.yaml'


def test_launch_file_compiles_and_defines_generate_launch_description():
    source = LAUNCH.read_text()
    compile(source, str(LAUNCH), 'exec')
    tree = ast.parse(source)
    functions = {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}
    assert 'generate_launch_description' in functions
    strings = {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant)
               and isinstance(n.value, str)}
    assert {'namespace', 'params_file', 'node_name', 'converter', 'rot_convert',
            'converter.yaml'} <= strings


def test_launch_file_offers_a_remap_argument_per_topic():
    namespace = {}
    tree = ast.parse(LAUNCH.read_text())
    # Evaluate only the module's constant tables (INPUTS, OUTPUTS, REMAPS), not its imports.
    tables = [n for n in tree.body if isinstance(n, ast.Assign)]
    exec(compile(ast.Module(body=tables, type_ignores=[]), str(LAUNCH), 'exec'), namespace)
    assert namespace['INPUTS'] == ('pose', 'quaternion', 'euler', 'rodrigues',
                                   'rotation_vector', 'imu', 'odom', 'transform')
    assert namespace['OUTPUTS'] == ('quaternion', 'euler', 'rodrigues', 'rotation_vector',
                                    'pose')
    assert len(namespace['REMAPS']) == 13


def test_params_file_holds_the_documented_defaults():
    params = yaml.safe_load(CONFIG.read_text())['/**']['ros__parameters']
    assert params == {
        'euler_convention': 'sxyz', 'degrees': False,
        'inputs': ['pose', 'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'imu', 'odom',
                   'transform'],
        'outputs': ['quaternion', 'euler', 'rodrigues', 'rotation_vector', 'pose']}


def test_setup_py_installs_launch_and_config():
    setup = (PACKAGE_SOURCE / 'setup.py').read_text()
    assert "glob('launch/*.launch.py')" in setup and "glob('config/*.yaml')" in setup
