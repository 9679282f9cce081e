"""
Shared test set-up: ROS isolation, the hypothesis profile, and the real-process ROS fixtures.

Every test session gets its own random ROS_DOMAIN_ID and localhost-only discovery, set here before
anything imports rclpy, so parallel sessions on one machine never hear each other. The process
fixtures and their helpers live in rot_convert.testing.processes (shared with bench/); processes a
test starts are stopped by the fixture that started them; every wait has a bounded timeout.

File names say how a test runs ROS: ``test_ros_*.py`` only in this process (message classes,
nodes built here by the ``converter`` fixture, callbacks called directly); ``test_node_*.py`` the
node as it ships, as real processes (or, test_node_launch.py, its launch and params files).
"""

import fnmatch
import importlib.util
import os
import pathlib

from hypothesis import settings
import pytest

from rot_convert.testing import processes
from rot_convert.testing.processes import (  # noqa: F401 - fixtures, found by pytest by name
    converter,
    module_ros,
    process_env,
    rclpy_context,
    ros,
    start_module_node,
    start_node,
    start_process,
)
from rot_convert.testing.vmath import (  # noqa: F401 - fixtures, found by pytest by name
    perturbed_vmath,
    vmath_session,
    vmath_test_seed,
)

processes.isolate_ros_environment()

# 'ci' is reproducible for a given tree, but Hypothesis also draws literals from the project's
# own source, so any change to the code reshuffles the examples. 'explore' (a fresh random draw
# per run) looks for what 'ci' has not met yet: HYPOTHESIS_PROFILE=explore scripts/test-py312.
settings.register_profile('ci', derandomize=True, deadline=None, print_blob=True)
settings.register_profile('explore', deadline=None, print_blob=True)
settings.load_profile(os.environ.get('HYPOTHESIS_PROFILE', 'ci'))

REPO = pathlib.Path(__file__).resolve().parents[2]
PACKAGE_SOURCE = REPO / 'rot_convert'

# The ROS-free tests: they import neither rclpy nor any ROS package and start no ROS process, so
# they also run on Ubuntu 24.04's Python 3.12 + numpy 1.26.4 without ROS (`pytest --ros-free`,
# scripts/test-py312). test_test_selection.py proves that these files are ROS-free and that every
# other test file is not.
ROS_FREE_TESTS = ('test_core_*.py', 'test_cli*.py')

# Test-only libraries the tests compare against. A user's machine may lack one (Gohlke's
# `transformations` has no rosdep key), and the tests that need it then skip, naming it. CI
# installs them all (requirements/), so under CI=true a missing oracle, or a test skipped because
# something could not be imported, fails the run.
ORACLES = ('scipy', 'transforms3d', 'transformations')
MISSING = ('could not import', 'not installed', 'No module named')


def pytest_addoption(parser):
    parser.addoption('--ros-free', action='store_true',
                     help='collect only the ROS-free tests (' + ', '.join(ROS_FREE_TESTS) + ')')


def pytest_ignore_collect(collection_path, config):
    if not config.getoption('--ros-free') or collection_path.is_dir():
        return None
    name = collection_path.name
    if name.startswith('test_') and name.endswith('.py'):
        return not any(fnmatch.fnmatch(name, pattern) for pattern in ROS_FREE_TESTS) or None
    return None


def _missing_under_ci(terminalreporter):
    """Return (absent oracles, skips for a missing import) when CI=true, else nothing."""
    if os.environ.get('CI') != 'true':
        return [], []
    absent = [name for name in ORACLES if importlib.util.find_spec(name) is None]
    skips = [report for report in terminalreporter.stats.get('skipped', [])
             if any(text in str(report.longrepr) for text in MISSING)]
    return absent, skips


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    absent, skips = _missing_under_ci(terminalreporter)
    if absent:
        terminalreporter.write_line(f'CI=true: oracle(s) not installed: {absent}', red=True)
    if skips:
        terminalreporter.write_line(
            f'CI=true: {len(skips)} test(s) skipped for a missing import; CI installs every '
            'oracle (requirements/), so this is a failure:', red=True)
        for report in skips:
            terminalreporter.write_line(f'  {report.nodeid}: {report.longrepr[2]}', red=True)


@pytest.hookimpl(trylast=True)
def pytest_sessionfinish(session, exitstatus):
    reporter = session.config.pluginmanager.get_plugin('terminalreporter')
    if exitstatus == 0 and reporter is not None and any(_missing_under_ci(reporter)):
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
