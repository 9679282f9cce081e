"""The repository's foundation: package manifests, the interface build, and real processes."""

import os
import pathlib
import signal
import sys
import textwrap

from ament_index_python.packages import get_package_prefix
from catkin_pkg.package import parse_package
from diagnostic_msgs.msg import DiagnosticArray
import pytest
from rot_convert_interfaces.srv import ConvertRotation

REPO = pathlib.Path(__file__).resolve().parents[2]


def test_rot_convert_manifest_parses_with_catkin_pkg():
    package = parse_package(str(REPO / 'rot_convert' / 'package.xml'))
    package.validate()
    assert package.name == 'rot_convert'
    assert package.package_format == 3
    assert package.get_build_type() == 'ament_python'
    assert list(package.licenses) == ['Apache-2.0']
    exec_depends = {d.name for d in package.exec_depends}
    assert {'rclpy', 'geometry_msgs', 'sensor_msgs', 'nav_msgs', 'diagnostic_msgs',
            'rot_convert_interfaces', 'launch', 'launch_ros'} <= exec_depends
    assert 'python3-pytest' in {d.name for d in package.test_depends}


def test_interfaces_manifest_parses_with_catkin_pkg():
    package = parse_package(str(REPO / 'rot_convert_interfaces' / 'package.xml'))
    package.validate()
    assert package.name == 'rot_convert_interfaces'
    assert package.get_build_type() == 'ament_cmake'
    assert list(package.licenses) == ['Apache-2.0']
    assert 'rosidl_interface_packages' in {g.name for g in package.member_of_groups}
    assert 'geometry_msgs' in {d.name for d in package.build_depends}


def test_generated_service_type_has_the_documented_fields():
    request, response = ConvertRotation.Request(), ConvertRotation.Response()
    assert request.get_fields_and_field_types() == {
        'from_representation': 'string', 'from_convention': 'string',
        'values': 'sequence<double>', 'to_representation': 'string',
        'to_convention': 'string', 'degrees': 'boolean'}
    assert response.get_fields_and_field_types() == {
        'success': 'boolean', 'message': 'string', 'values': 'sequence<double>',
        'quaternion': 'geometry_msgs/Quaternion', 'gimbal_lock': 'boolean'}
    assert response.quaternion.w == 1.0


def _receive_diagnostics(ros, node_name, timeout=20.0):
    received = ros.collect(DiagnosticArray, '/diagnostics')

    def from_node():
        return any(s.name.startswith(node_name) for m in received for s in m.status)

    return ros.spin_until(from_node, timeout)


@pytest.mark.ros
def test_node_process_publishes_over_a_real_topic(ros, start_node):
    node = start_node()
    assert _receive_diagnostics(ros, 'rot_convert'), node.output()
    code, elapsed = node.stop(signal.SIGINT)
    assert code == 0, node.output()
    assert 'Traceback' not in node.output()


@pytest.mark.ros
def test_colcon_installed_executable_starts(ros, start_process):
    # The install space comes from the environment (the ament index on AMENT_PREFIX_PATH), as in
    # any colcon workspace: scripts/setup's install/ here, <ws>/install in a workspace.
    executable = pathlib.Path(get_package_prefix('rot_convert'), 'lib', 'rot_convert', 'converter')
    assert executable.is_file(), f'{executable}: rot_convert is not installed by colcon'
    # The installed copy, not the source tree: only the install space is on the path.
    env = dict(os.environ)
    assert str(REPO / 'rot_convert') not in env.get('PYTHONPATH', '').split(os.pathsep)
    node = start_process([str(executable), '--ros-args', '-r', '__node:=installed_converter'],
                         env=env)
    assert _receive_diagnostics(ros, 'installed_converter'), node.output()
    code, _ = node.stop(signal.SIGTERM)
    assert code == 0, node.output()


THROWAWAY_SERVER = textwrap.dedent("""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rot_convert_interfaces.srv import ConvertRotation

    def handle(request, response):
        response.success = True
        response.message = f'{request.from_representation}->{request.to_representation}'
        response.values = [2.0 * v for v in request.values]
        response.quaternion.z = 1.0
        response.quaternion.w = 0.0
        response.gimbal_lock = bool(request.degrees)
        return response

    rclpy.init()
    node = rclpy.create_node('throwaway_convert_server')
    node.create_service(ConvertRotation, 'throwaway_convert', handle)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()
""")


@pytest.mark.ros
def test_convert_rotation_service_works_across_processes(ros, start_process, tmp_path):
    script = pathlib.Path(tmp_path, 'server.py')
    script.write_text(THROWAWAY_SERVER)
    server = start_process([sys.executable, str(script)])
    client = ros.node.create_client(ConvertRotation, '/throwaway_convert')
    request = ConvertRotation.Request(from_representation='euler', to_representation='matrix',
                                      values=[0.5, -1.0, 3.0], degrees=True)
    response = ros.call(client, request, timeout=20.0)
    assert response is not None, server.output()
    assert response.success is True
    assert response.message == 'euler->matrix'
    assert list(response.values) == [1.0, -2.0, 6.0]
    assert (response.quaternion.z, response.quaternion.w) == (1.0, 0.0)
    assert response.gimbal_lock is True
