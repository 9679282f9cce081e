"""
The ROS-free selection (`pytest --ros-free`, run on Python 3.12 by scripts/test-py312) is sound.

conftest.py's ROS_FREE_TESTS names the test files that must also pass without ROS, on Ubuntu
24.04's Python 3.12 and numpy 1.26.4. A file there that needs ROS would fail in that
environment, and a wrong rule could hide a ROS test from it or a ROS-free test from it, so this
checks the rule two ways:

- statically (`ast`, following the test helper modules they import): a selected file imports
  only the standard library, `rot_convert` outside `rot_convert.ros`, its own helper modules and
  what requirements/ubuntu-24.04.txt installs; it uses none of the ROS fixtures, no `ros`
  marker, and starts no `python -m rot_convert` node;
- by running: `pytest --ros-free --collect-only` in a subprocess in which every ROS module is
  made unimportable collects without errors, and exactly the files the rule names.
"""

import ast
import fnmatch
import os
import pathlib
import subprocess
import sys
import textwrap

import pytest

TEST_DIR = pathlib.Path(__file__).resolve().parent
PACKAGE = TEST_DIR.parent
REPO = PACKAGE.parent
TESTING = PACKAGE / 'rot_convert' / 'testing'

ROS_FIXTURES = {'ros', 'module_ros', 'rclpy_context', 'start_node', 'start_module_node',
                'converter'}
# Top-level modules of requirements/ubuntu-24.04.txt (the packages' import names).
# The subprocesses below run pytest on their own; options of this run (colcon's) stay out.
CLEAN_ENV = {k: v for k, v in os.environ.items() if k != 'PYTEST_ADDOPTS'}
PY312_MODULES = {'numpy', 'scipy', 'pytest', '_pytest', 'hypothesis', 'transforms3d',
                 'transformations', 'psutil', 'yaml', 'mpmath'}


def _ros_free_patterns(config):
    conftest = config.pluginmanager.get_plugin(str(TEST_DIR / 'conftest.py'))
    return conftest.ROS_FREE_TESTS


def _selected(config):
    patterns = _ros_free_patterns(config)
    return sorted(p.name for p in TEST_DIR.glob('test_*.py')
                  if any(fnmatch.fnmatch(p.name, pat) for pat in patterns))


def _helper_file(module):
    """Return the file of a test helper module (a sibling or rot_convert.testing), or None."""
    parts = module.split('.')
    if len(parts) == 1 and (TEST_DIR / f'{module}.py').is_file():
        return TEST_DIR / f'{module}.py'
    if parts[:2] == ['rot_convert', 'testing']:
        base = TESTING.joinpath(*parts[2:])
        for candidate in (base.with_suffix('.py'), base / '__init__.py'):
            if candidate.is_file():
                return candidate
    return None


def _import_time_nodes(tree):
    """Yield the nodes that run when a module is imported (not the bodies of its functions)."""
    stack = [tree]
    while stack:
        node = stack.pop()
        yield node
        if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            stack.extend(ast.iter_child_nodes(node))


def _ros_evidence(path, seen=None):
    """
    Return the reasons why the test file at `path`, or a helper module it imports, needs ROS.

    All of a test file counts; of a helper module, what runs when it is imported (a helper may
    import rclpy inside a function that only the ROS tests call).
    """
    seen = set() if seen is None else seen
    if path in seen:
        return []
    helper = bool(seen)
    seen.add(path)
    tree = ast.parse(path.read_text(), filename=str(path))
    where = path.relative_to(REPO)
    reasons = []
    modules = []
    submodules = []  # `from package import name`: name may be a helper module
    for node in (_import_time_nodes(tree) if helper else ast.walk(tree)):
        if isinstance(node, ast.Import):
            modules += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            modules.append(node.module)
            submodules += [f'{node.module}.{alias.name}' for alias in node.names]
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and not helper:
            used = {a.arg for a in node.args.args} & ROS_FIXTURES
            if used:
                reasons.append(f'{where}: {node.name} uses the fixture(s) {sorted(used)}')
        elif isinstance(node, ast.Attribute) and node.attr == 'ros' and \
                isinstance(node.value, ast.Attribute) and node.value.attr == 'mark':
            reasons.append(f'{where}:{node.lineno}: pytest.mark.ros')
        elif isinstance(node, (ast.List, ast.Tuple)):
            values = [e.value for e in node.elts if isinstance(e, ast.Constant)]
            if any(values[i:i + 2] == ['-m', 'rot_convert'] for i in range(len(values))):
                reasons.append(f'{where}:{node.lineno}: starts `python -m rot_convert` (the node)')
    for module in submodules:
        helper = _helper_file(module)
        if helper is not None:
            reasons += _ros_evidence(helper, seen)
    for module in modules:
        top = module.split('.')[0]
        helper = _helper_file(module)
        if module == 'conftest':
            continue  # loaded in every run; its ROS imports are inside the ROS fixtures
        if helper is not None:
            reasons += _ros_evidence(helper, seen)
        elif module.startswith(('rot_convert.ros', 'rot_convert.demo')):
            reasons.append(f'{where}: imports {module}')
        elif top == 'rot_convert' or top in sys.stdlib_module_names or top in PY312_MODULES:
            continue
        else:
            reasons.append(f'{where}: imports {module}, which the ROS-free environment lacks')
    return reasons


def test_the_selection_names_the_core_and_cli_tests(pytestconfig):
    selected = _selected(pytestconfig)
    assert 'test_core_convert.py' in selected and 'test_cli.py' in selected, selected
    assert 'conftest.py' not in selected


def test_no_selected_file_needs_ros(pytestconfig):
    reasons = []
    for name in _selected(pytestconfig):
        reasons += _ros_evidence(TEST_DIR / name)
    assert not reasons, 'ROS_FREE_TESTS selects files that need ROS:\n' + '\n'.join(reasons)


def test_the_ros_tests_are_recognised():
    """Guard the static check itself: the known ROS test files must show ROS evidence."""
    for name in ('test_service.py', 'test_node_topics.py', 'test_foundation.py'):
        if (TEST_DIR / name).is_file():
            assert _ros_evidence(TEST_DIR / name), name


BLOCK_ROS = textwrap.dedent("""
    import importlib.abc
    import sys

    ROS_ROOTS = ('rclpy', 'rcl_interfaces', 'rot_convert_interfaces', 'launch', 'launch_ros',
                 'ament_index_python', 'catkin_pkg', 'rosidl_runtime_py', 'rpyutils')

    class BlockRos(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            top = name.split('.')[0]
            if (top in ROS_ROOTS or top.startswith(('rosidl', 'rmw', 'ament_'))
                    or top.endswith(('_msgs', '_srvs', '_interfaces'))
                    or name.startswith(('rot_convert.ros', 'rot_convert.demo'))):
                raise ImportError(f'{name} is blocked: the ROS-free tests must not import it')
            return None

    sys.meta_path.insert(0, BlockRos())
    import pytest
    sys.exit(pytest.main(sys.argv[1:]))
""")


def test_ros_free_collection_succeeds_without_ros(pytestconfig):
    done = subprocess.run(
        [sys.executable, '-c', BLOCK_ROS, '--ros-free', '--collect-only', '-q',
         '-p', 'no:cacheprovider'],
        cwd=REPO, capture_output=True, text=True, timeout=120, env=CLEAN_ENV)
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-4000:]
    files = {line.split('::')[0].rsplit('/', 1)[-1]
             for line in done.stdout.splitlines() if '::' in line}
    assert sorted(files) == _selected(pytestconfig)


@pytest.mark.parametrize('ci, expected', [('true', 1), ('', 0)])
def test_a_missing_oracle_fails_only_under_ci(tmp_path, ci, expected):
    test = tmp_path / 'test_oracle_absent.py'
    test.write_text(textwrap.dedent("""
        import pytest

        def test_needs_an_absent_oracle():
            pytest.importorskip('rot_convert_no_such_oracle')
    """))
    env = {'PATH': '/usr/bin:/bin', 'PYTHONPATH': f'{TEST_DIR}{":"}{PACKAGE}', 'CI': ci}
    done = subprocess.run(
        [sys.executable, '-m', 'pytest', '-p', 'conftest', '-p', 'no:cacheprovider',
         '-c', '/dev/null', '--rootdir', str(tmp_path), str(test)],
        capture_output=True, text=True, timeout=120, env=env)
    assert done.returncode == expected, done.stdout + done.stderr
    assert '1 skipped' in done.stdout
    if ci:
        assert 'skipped for a missing import' in done.stdout


def test_the_blocker_blocks():
    """Guard the run-time check itself: a ROS test file does not collect under it."""
    done = subprocess.run(
        [sys.executable, '-c', BLOCK_ROS, '--collect-only', '-q', '-p', 'no:cacheprovider',
         'rot_convert/test/test_service.py'],
        cwd=REPO, capture_output=True, text=True, timeout=120, env=CLEAN_ENV)
    assert done.returncode != 0 and 'is blocked' in done.stdout + done.stderr, done.stdout


#: What starts a real process in a test file (the process fixtures, subprocess).
PROCESS_STARTERS = {'start_process', 'start_node', 'start_module_node', 'subprocess'}


def _names_used(path):
    tree = ast.parse(path.read_text())
    names = {node.id for node in ast.walk(tree) if isinstance(node, ast.Name)}
    names |= {node.arg for node in ast.walk(tree) if isinstance(node, ast.arg)}
    return names


def test_the_test_names_say_how_ros_runs():
    # conftest.py's rule: test_ros_* in this process only, test_node_* real node processes
    # (test_node_launch.py reads the launch and params files).
    in_process = sorted(TEST_DIR.glob('test_ros_*.py'))
    processes = sorted(p for p in TEST_DIR.glob('test_node_*.py')
                       if p.name != 'test_node_launch.py')
    assert in_process and processes
    for path in in_process:
        assert not _names_used(path) & PROCESS_STARTERS, path.name
    for path in processes:
        assert _names_used(path) & PROCESS_STARTERS, path.name
