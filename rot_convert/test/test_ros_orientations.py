"""The orientation finder on real generated ROS message classes (no rclpy.init needed)."""

from geometry_msgs.msg import Pose, PoseArray, PoseWithCovarianceStamped, TransformStamped
from nav_msgs.msg import Odometry
import pytest
from sensor_msgs.msg import Imu

from rot_convert.orientations import (
    message_class,
    orientation_problem,
    quaternion_paths,
    rclpy_fields_of,
    read_quaternions,
)


@pytest.mark.parametrize('type_name, expected', [
    ('sensor_msgs/msg/Imu', ['orientation']),
    ('geometry_msgs/msg/PoseStamped', ['pose.orientation']),
    ('geometry_msgs/msg/PoseWithCovarianceStamped', ['pose.pose.orientation']),
    ('nav_msgs/msg/Odometry', ['pose.pose.orientation']),
    ('geometry_msgs/msg/TransformStamped', ['transform.rotation']),
    ('geometry_msgs/msg/QuaternionStamped', ['quaternion']),
    ('geometry_msgs/msg/PoseArray', ['poses[].orientation']),
    ('visualization_msgs/msg/MarkerArray', ['markers[].pose.orientation']),
    ('geometry_msgs/msg/Vector3Stamped', []),
    ('std_msgs/msg/String', []),
])
def test_paths_of_common_types(type_name, expected):
    assert [str(p) for p in quaternion_paths(type_name, rclpy_fields_of)] == expected


def test_read_from_real_messages():
    odom = Odometry()
    odom.pose.pose.orientation.z = 1.0
    odom.pose.pose.orientation.w = 0.0
    (path,) = quaternion_paths('nav_msgs/Odometry', rclpy_fields_of)
    assert read_quaternions(odom, path) == [('pose.pose.orientation', (0.0, 0.0, 1.0, 0.0))]

    poses = PoseArray(poses=[Pose(), Pose()])
    poses.poses[1].orientation.x = 1.0
    (path,) = quaternion_paths('geometry_msgs/PoseArray', rclpy_fields_of)
    assert [label for label, _ in read_quaternions(poses, path)] == [
        'poses[0].orientation', 'poses[1].orientation']

    cov = PoseWithCovarianceStamped()
    (path,) = quaternion_paths('geometry_msgs/PoseWithCovarianceStamped', rclpy_fields_of)
    assert read_quaternions(cov, path)[0][1] == (0.0, 0.0, 0.0, 1.0)
    transform = TransformStamped()
    (path,) = quaternion_paths('geometry_msgs/TransformStamped', rclpy_fields_of)
    assert read_quaternions(transform, path)[0][0] == 'transform.rotation'


def test_imu_without_orientation():
    imu = Imu()
    imu.orientation_covariance[0] = -1.0
    (path,) = quaternion_paths('sensor_msgs/Imu', rclpy_fields_of)
    assert 'REP 145' in orientation_problem(imu, path, read_quaternions(imu, path)[0][1])


def test_message_class_errors_name_the_package():
    assert message_class('sensor_msgs/Imu') is Imu
    with pytest.raises(ImportError, match='no_such_pkg'):
        message_class('no_such_pkg/msg/Thing')
    with pytest.raises(ImportError, match='Nope'):
        message_class('std_msgs/msg/Nope')
    with pytest.raises(ValueError, match='not a message type'):
        message_class('justaname')
