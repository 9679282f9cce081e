"""
One message layer for node, echo and bag: rclpy messages and rosbags' objects read the same.

Each message is built as an rclpy message, serialised by rclpy (CDR, as a recorder writes it),
and deserialised by rosbags (the bag tool's reader): the shared reader
(:mod:`rot_convert.orientations.reader`), built once from rclpy's field lists and once from
rosbags' typestore, gives identical records for both objects, problems (REP 145, NaN, zero) in
the same words. The expected records of some are also written out by hand.
"""

import math

from geometry_msgs.msg import (
    Pose,
    PoseArray,
    PoseStamped,
    PoseWithCovarianceStamped,
    QuaternionStamped,
    TransformStamped,
)
from nav_msgs.msg import Odometry, Path
import pytest
from rclpy.serialization import serialize_message
from rosbags.typesys import get_typestore, Stores
from rot_convert.bag.source import typestore_fields_of
from rot_convert.orientations.fields import quaternion_paths, rclpy_fields_of
from rot_convert.orientations.reader import NO_ORIENTATION, NON_FINITE, reader_for, Record, ZERO
from sensor_msgs.msg import Imu

STORE = get_typestore(Stores.ROS2_JAZZY)


def _stamp(msg, sec, nanosec, frame_id):
    msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
    msg.header.frame_id = frame_id
    return msg


def _set(q, x, y, z, w):
    q.x, q.y, q.z, q.w = x, y, z, w


def imu(covariance0=0.0, q=(0.0, 0.0, 0.6, 0.8)):
    msg = _stamp(Imu(), 12, 345, 'imu_link')
    _set(msg.orientation, *q)
    msg.orientation_covariance[0] = covariance0
    return msg


def odom():
    msg = _stamp(Odometry(), 1, 2, 'odom')
    msg.child_frame_id = 'base_link'
    _set(msg.pose.pose.orientation, 0.6, 0.0, 0.0, 0.8)
    return msg


def transform():
    msg = _stamp(TransformStamped(), 100, 999_999_999, 'map')
    msg.child_frame_id = 'odom'
    _set(msg.transform.rotation, 0.0, 0.6, 0.0, 0.8)
    return msg


def path():
    # A sequence of stamped elements (as TFMessage.transforms[]; tf2_msgs is not installed
    # here): each element's own header is the nearest one.
    msg = _stamp(Path(), 1, 1, 'path')
    for i, frame in enumerate(('map', 'odom')):
        element = _stamp(PoseStamped(), 100 + i, 999_999_999, frame)
        _set(element.pose.orientation, 0.0, 0.6 * i, 0.0, 1.0 - 0.2 * i)
        msg.poses.append(element)
    return msg


def poses(count):
    msg = _stamp(PoseArray(), 5, 0, 'map')
    msg.poses = [Pose() for _ in range(count)]
    for i, pose in enumerate(msg.poses):
        _set(pose.orientation, 0.0, 0.0, math.sin(0.1 * i), math.cos(0.1 * i))
    return msg


def pose(q):
    msg = _stamp(PoseStamped(), 7, 8, 'world')
    _set(msg.pose.orientation, *q)
    return msg


def pose_cov():
    msg = _stamp(PoseWithCovarianceStamped(), 9, 10, 'map')
    msg.pose.covariance = [float(i) for i in range(36)]
    return msg


def quaternion():
    msg = _stamp(QuaternionStamped(), -3, 500, '')
    _set(msg.quaternion, 0.0, 1.0, 0.0, 0.0)
    return msg


MESSAGES = {
    'imu': ('sensor_msgs/msg/Imu', imu),
    'imu REP 145': ('sensor_msgs/msg/Imu', lambda: imu(covariance0=-1.0)),
    'imu zero': ('sensor_msgs/msg/Imu', lambda: imu(q=(0.0, 0.0, 0.0, 0.0))),
    'odom': ('nav_msgs/msg/Odometry', odom),
    'transform': ('geometry_msgs/msg/TransformStamped', transform),
    'path': ('nav_msgs/msg/Path', path),
    'poses': ('geometry_msgs/msg/PoseArray', lambda: poses(3)),
    'no poses': ('geometry_msgs/msg/PoseArray', lambda: poses(0)),
    'pose NaN': ('geometry_msgs/msg/PoseStamped', lambda: pose((math.nan, 0.0, 0.0, 1.0))),
    'pose inf': ('geometry_msgs/msg/PoseStamped', lambda: pose((0.0, -math.inf, 0.0, 1.0))),
    'pose_cov': ('geometry_msgs/msg/PoseWithCovarianceStamped', pose_cov),
    'quaternion': ('geometry_msgs/msg/QuaternionStamped', quaternion),
}


def _records(type_name, msg, fields_of):
    return [record for path in quaternion_paths(type_name, fields_of)
            for record in reader_for(type_name, path, fields_of).records(msg)]


def both(name):
    """Return the records of message `name` as rclpy reads it and as rosbags reads it."""
    type_name, build = MESSAGES[name]
    msg = build()
    from_bag = STORE.deserialize_cdr(serialize_message(msg), type_name)
    assert type(from_bag).__module__ != type(msg).__module__  # two different objects
    return (_records(type_name, msg, rclpy_fields_of),
            _records(type_name, from_bag, typestore_fields_of(STORE)))


def _same(a, b):
    """Assert the records are equal, NaN equal to NaN (both read a NaN component as NaN)."""
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        assert x._replace(quaternion=None) == y._replace(quaternion=None)
        for u, v in zip(x.quaternion, y.quaternion, strict=True):
            assert u == v or (math.isnan(u) and math.isnan(v))
            assert type(u) is float and type(v) is float


@pytest.mark.parametrize('name', list(MESSAGES))
def test_rclpy_and_rosbags_objects_give_identical_records(name):
    from_rclpy, from_rosbags = both(name)
    _same(from_rclpy, from_rosbags)


def test_the_records_by_hand():
    from_rclpy, _ = both('imu')
    assert from_rclpy == [Record('orientation', (0.0, 0.0, 0.6, 0.8), 12_000_000_345,
                                 'imu_link', None, None)]
    from_rclpy, _ = both('odom')
    assert from_rclpy == [Record('pose.pose.orientation', (0.6, 0.0, 0.0, 0.8), 1_000_000_002,
                                 'odom', 'base_link', None)]
    from_rclpy, _ = both('transform')
    assert from_rclpy == [Record('transform.rotation', (0.0, 0.6, 0.0, 0.8), 100_999_999_999,
                                 'map', 'odom', None)]
    from_rclpy, _ = both('path')  # each element its own header
    assert [(r.label, r.stamp_ns, r.frame_id, r.child_frame_id) for r in from_rclpy] == [
        ('poses[0].pose.orientation', 100_999_999_999, 'map', None),
        ('poses[1].pose.orientation', 101_999_999_999, 'odom', None)]
    from_rclpy, _ = both('poses')  # the message's header for every unstamped element
    assert [(r.label, r.stamp_ns, r.frame_id) for r in from_rclpy] == [
        (f'poses[{i}].orientation', 5_000_000_000, 'map') for i in range(3)]
    assert both('no poses') == ([], [])
    from_rclpy, _ = both('quaternion')  # before the epoch: -3 s + 500 ns
    assert from_rclpy[0].stamp_ns == -2_999_999_500 and from_rclpy[0].frame_id == ''


@pytest.mark.parametrize('name, problem', [
    ('imu REP 145', 'no orientation (orientation_covariance[0] = -1, REP 145)'),
    ('imu zero', 'zero quaternion'),
    ('pose NaN', 'non-finite quaternion component'),
    ('pose inf', 'non-finite quaternion component'),
    ('imu', None), ('pose_cov', None),
])
def test_problems_in_one_wording(name, problem):
    from_rclpy, from_rosbags = both(name)
    assert [r.problem for r in from_rclpy] == [r.problem for r in from_rosbags] == [problem]
    assert problem in (None, NO_ORIENTATION, NON_FINITE, ZERO)
