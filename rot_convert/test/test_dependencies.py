"""
Every third-party import maps to a rosdep key that package.xml declares.

`rosdep install --from-paths src` installs what package.xml names, and nothing else, so a module
that is imported but not declared works here (the pinned .venv has it) and fails in a ROS
workspace. This scans the imports of the package, its launch file, tests and benchmarks with
`ast` (so nothing is imported), drops the standard library (`sys.stdlib_module_names`), this
repository's own modules (`rot_convert` and sibling helper modules such as `conftest`), and
requires each remaining top-level module to be in ROSDEP below, with its key declared in
package.xml: as an exec dependency for the package and its launch file, as an exec or test
dependency for tests, benchmarks and scripts/*.py.
"""

import ast
import importlib.util
import pathlib
import sys

from catkin_pkg.package import parse_package
import pytest

PACKAGE = pathlib.Path(__file__).resolve().parents[1]
REPO = PACKAGE.parent

# Top-level module -> rosdep key (rosdistro's rosdep/python.yaml for python3-*, the package name
# for ROS packages), or None with the reason there is no key.
ROSDEP = {
    'rclpy': 'rclpy',
    'rcl_interfaces': 'rcl_interfaces',
    'builtin_interfaces': 'builtin_interfaces',
    'geometry_msgs': 'geometry_msgs',
    'sensor_msgs': 'sensor_msgs',
    'nav_msgs': 'nav_msgs',
    'std_msgs': 'std_msgs',
    'diagnostic_msgs': 'diagnostic_msgs',
    'lifecycle_msgs': 'lifecycle_msgs',
    'rot_convert_interfaces': 'rot_convert_interfaces',
    'launch': 'launch',
    'launch_ros': 'launch_ros',
    'ament_index_python': 'ament_index_python',
    'ament_flake8': 'ament_flake8',
    'ament_pep257': 'ament_pep257',
    'numpy': 'python3-numpy',
    'pytest': 'python3-pytest',
    'hypothesis': 'python3-hypothesis',
    'mpmath': 'python3-mpmath',
    'scipy': 'python3-scipy',
    'transforms3d': 'python3-transforms3d',
    'psutil': 'python3-psutil',
    'yaml': 'python3-yaml',
    'catkin_pkg': 'python3-catkin-pkg-modules',
    'matplotlib': 'python3-matplotlib',
    # rosdistro has a pip key for rosbags (`python3-rosbags-pip`, pip install rosbags); apsw
    # (its sqlite3 back-end) is installed with it.
    'rosbags': 'python3-rosbags-pip',
    'apsw': 'python3-rosbags-pip',
    'mcap': None,  # no rosdep key: `pip install mcap`; tests reading MCAP directly skip if absent
    'mcap_ros2': None,  # no rosdep key: `pip install mcap-ros2-support`; its tests skip if absent
    'lz4': 'python3-rosbags-pip',  # MCAP chunk codec, installed with rosbags (as apsw)
    'transformations': None,  # no rosdep key: `pip install transformations`; tests skip if absent
    'pandas': 'python3-pandas',
    'duckdb': 'python-duckdb-pip',  # rosdistro's pip key for duckdb
    'distributed': None,  # no rosdep key: `pip install dask distributed`; its test skips if absent
    # No rosdep key; a runtime import only of `bag --parquet` and convert_bag, which say
    # `pip install pyarrow` when it is missing (OPTIONAL_RUNTIME).
    'pyarrow': None,
}

# Runtime imports without a rosdep key, each of one optional feature that names its pip command
# when the module is missing (package.xml says so in a comment): module -> the file that asks.
OPTIONAL_RUNTIME = {'pyarrow': 'rot_convert/rot_convert/bag/parquet.py'}

# Calls that import the module named by their first argument, seen by the scan as imports.
DYNAMIC_IMPORTS = ('importorskip', 'import_module')

# Declared although no module imports them: pytest plugins, loaded by pytest itself.
DECLARED_WITHOUT_IMPORT = {'python3-pytest-timeout'}


def _sources():
    """Yield (path, scope) for every Python file whose imports must be declared."""
    runtime = [PACKAGE / 'rot_convert', PACKAGE / 'launch']
    testing = [PACKAGE / 'test', PACKAGE / 'rot_convert' / 'testing', REPO / 'bench',
               REPO / 'scripts']
    for folder in runtime + testing:
        for path in sorted(folder.rglob('*.py')) + sorted(folder.glob('*.launch.py')):
            in_testing = any(t == path.parent or t in path.parents for t in testing)
            yield path, 'test' if in_testing else 'exec'


def _dynamic_import(node):
    """Return the module named by `pytest.importorskip('m')` or `importlib.import_module('m')`."""
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
            and node.func.attr in DYNAMIC_IMPORTS and node.args
            and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)):
        return node.args[0].value
    return None


def _imported_modules(path):
    """
    Return the top-level names of the absolute imports in the file at `path`.

    Calls of importorskip and import_module with a literal name count too, where that module is
    installed here (a test of the skip itself may name a module that exists nowhere).
    """
    tree = ast.parse(path.read_text(), filename=str(path))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name.split('.')[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split('.')[0])
        else:
            module = _dynamic_import(node)
            name = module.split('.')[0] if module else ''
            if name and importlib.util.find_spec(name) is not None:
                names.add(name)
    return names


def _is_own(name, path):
    return name == 'rot_convert' or (path.parent / f'{name}.py').is_file()


def _third_party_imports():
    """Return {(module, scope): [files]} of every third-party import."""
    found = {}
    for path, scope in _sources():
        for name in _imported_modules(path):
            if name in sys.stdlib_module_names or _is_own(name, path):
                continue
            found.setdefault((name, scope), []).append(str(path.relative_to(REPO)))
    return found


@pytest.fixture(scope='module')
def manifest():
    return parse_package(str(PACKAGE / 'package.xml'))


def test_every_third_party_import_has_a_declared_rosdep_key(manifest):
    exec_keys = {d.name for d in manifest.exec_depends}
    test_keys = {d.name for d in manifest.test_depends} | exec_keys
    problems = []
    for (name, scope), files in sorted(_third_party_imports().items()):
        if name not in ROSDEP:
            problems.append(f'{name} (imported by {files[0]}) is not in ROSDEP: find its rosdep '
                            'key, declare it in package.xml and add it to ROSDEP')
            continue
        key = ROSDEP[name]
        if key is None:
            assert scope == 'test' or name in OPTIONAL_RUNTIME, (
                f'{name} has no rosdep key and cannot be a runtime import')
            continue
        declared = exec_keys if scope == 'exec' else test_keys
        if key not in declared:
            kind = 'exec_depend' if scope == 'exec' else 'test_depend'
            problems.append(f'{name} (imported by {files[0]}) needs <{kind}>{key}</{kind}>')
    assert not problems, '\n'.join(problems)


def test_every_declared_key_is_used(manifest):
    used = {ROSDEP[name] for name, _ in _third_party_imports()}
    declared = {d.name for d in manifest.exec_depends + manifest.test_depends}
    unused = declared - used - DECLARED_WITHOUT_IMPORT
    assert not unused, f'declared in package.xml but imported nowhere: {sorted(unused)}'


def test_the_scan_sees_the_imports_it_must_see():
    found = {name for name, _ in _third_party_imports()}
    assert {'rclpy', 'numpy', 'pytest', 'launch', 'launch_ros', 'ament_index_python'} <= found
    assert 'os' not in found and 'rot_convert' not in found and 'rot_convert_interfaces' in found
    calls = ("pytest.importorskip('mcap.reader')", "importlib.import_module('transformations')",
             "importlib.import_module('a.' + b)", 'importorskip(name)')
    assert [_dynamic_import(ast.parse(c).body[0].value) for c in calls] == [
        'mcap.reader', 'transformations', None, None]


def test_optional_runtime_imports_say_how_to_install():
    for name, asking in OPTIONAL_RUNTIME.items():
        files = [f for (module, scope), f in _third_party_imports().items()
                 if module == name and scope == 'exec']
        assert files, f'{name} is in OPTIONAL_RUNTIME but no runtime file imports it'
        assert f'pip install {name}' in (REPO / asking).read_text()
        assert name in (PACKAGE / 'package.xml').read_text()
