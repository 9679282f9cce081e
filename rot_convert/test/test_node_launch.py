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
    # The launch file takes its remap arguments from the node's topic table.
    tree = ast.parse(LAUNCH.read_text())
    imports = {(n.module, a.name) for n in tree.body if isinstance(n, ast.ImportFrom)
               for a in n.names}
    assert ('rot_convert.ros.topics', 'TOPICS') in imports
    from rot_convert.ros.topics import TOPICS

    assert [(t.launch_argument, t.relative) for t in TOPICS] == [
        (f'{d}_{n}', f'~/{d}/{n}') for d, names in (
            ('in', ('pose', 'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'imu', 'odom',
                    'transform', 'pose_cov')),
            ('out', ('quaternion', 'euler', 'rodrigues', 'rotation_vector', 'pose')))
        for n in names]


def test_params_file_holds_the_documented_defaults():
    params = yaml.safe_load(CONFIG.read_text())['/**']['ros__parameters']
    assert params == {
        'euler_convention': 'sxyz', 'degrees': False, 'continuous': False,
        'inputs': ['pose', 'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'imu', 'odom',
                   'transform', 'pose_cov'],
        'outputs': ['quaternion', 'euler', 'rodrigues', 'rotation_vector', 'pose']}


def test_setup_py_installs_launch_and_config():
    setup = (PACKAGE_SOURCE / 'setup.py').read_text()
    assert "glob('launch/*.launch.py')" in setup and "glob('config/*.yaml')" in setup
