"""The orientation finder on real generated ROS message classes (no rclpy.init needed)."""

from geometry_msgs.msg import Pose, PoseArray, PoseWithCovarianceStamped, TransformStamped
from nav_msgs.msg import Odometry
import pytest
from rot_convert.orientations.fields import message_class, quaternion_paths, rclpy_fields_of
from rot_convert.orientations.reader import NO_ORIENTATION, reader_for
from sensor_msgs.msg import Imu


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


def _records(msg, type_name):
    (path,) = quaternion_paths(type_name, rclpy_fields_of)
    return reader_for(type_name, path, rclpy_fields_of).records(msg)


def test_read_from_real_messages():
    odom = Odometry()
    odom.header.frame_id, odom.child_frame_id = 'odom', 'base_link'
    odom.header.stamp.sec, odom.header.stamp.nanosec = 3, 7
    odom.pose.pose.orientation.z = 1.0
    odom.pose.pose.orientation.w = 0.0
    (record,) = _records(odom, 'nav_msgs/Odometry')
    assert record == ('pose.pose.orientation', (0.0, 0.0, 1.0, 0.0), 3_000_000_007, 'odom',
                      'base_link', None)

    poses = PoseArray(poses=[Pose(), Pose()])
    poses.poses[1].orientation.x = 1.0
    assert [r.label for r in _records(poses, 'geometry_msgs/PoseArray')] == [
        'poses[0].orientation', 'poses[1].orientation']

    cov = PoseWithCovarianceStamped()
    assert _records(cov, 'geometry_msgs/PoseWithCovarianceStamped')[0].quaternion == (
        0.0, 0.0, 0.0, 1.0)
    transform = TransformStamped()
    assert _records(transform, 'geometry_msgs/TransformStamped')[0].label == 'transform.rotation'


def test_imu_without_orientation():
    imu = Imu()
    imu.orientation_covariance[0] = -1.0
    (record,) = _records(imu, 'sensor_msgs/Imu')
    assert record.problem == NO_ORIENTATION and 'REP 145' in record.problem


def test_message_class_errors_name_the_package():
    assert message_class('sensor_msgs/Imu') is Imu
    with pytest.raises(ImportError, match='no_such_pkg'):
        message_class('no_such_pkg/msg/Thing')
    with pytest.raises(ImportError, match='Nope'):
        message_class('std_msgs/msg/Nope')
    with pytest.raises(ValueError, match='not a message type'):
        message_class('justaname')
