"""
Shared test set-up: ROS isolation, the hypothesis profile, and the real-process ROS fixtures.

Every test session gets its own random ROS_DOMAIN_ID and localhost-only discovery, set here before
anything imports rclpy, so parallel sessions on one machine never hear each other. The process
fixtures and their helpers live in rot_convert.testing.processes (shared with bench/); processes a
test starts are stopped by the fixture that started them; every wait has a bounded timeout.
"""

import os
import pathlib

from hypothesis import settings

from rot_convert.testing import processes
from rot_convert.testing.processes import (  # noqa: F401 - fixtures, found by pytest by name
    module_ros,
    process_env,
    rclpy_context,
    ros,
    start_module_node,
    start_node,
    start_process,
)

processes.isolate_ros_environment()

settings.register_profile('ci', derandomize=True, deadline=None, print_blob=True)
settings.load_profile(os.environ.get('HYPOTHESIS_PROFILE', 'ci'))

REPO = pathlib.Path(__file__).resolve().parents[2]
PACKAGE_SOURCE = REPO / 'rot_convert'
INSTALL = REPO / 'install'
