"""
In-process tests of the node's topic table and message adapters, with real message objects.

No node and no DDS: the adapters only move and check fields. Expected values are the fields the
test itself set.
"""

import math

from geometry_msgs.msg import (
    PoseStamped,
    PoseWithCovarianceStamped,
    Quaternion,
    QuaternionStamped,
    TransformStamped,
    Vector3Stamped,
)
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rot_convert import REPRESENTATIONS
from rot_convert.orientations.fields import quaternion_paths, rclpy_fields_of
from rot_convert.orientations.reader import reader_for
from rot_convert.ros.messages import (
    fill_quaternion,
    MessageError,
    quaternion_input,
    QUATERNION_NORM_TOLERANCE,
    write_pose,
    write_quaternion,
    write_vector,
)
from rot_convert.ros.topics import INPUT, INPUT_NAMES, OUTPUT, OUTPUT_NAMES, TOPICS
from sensor_msgs.msg import Imu

Q = (0.1, -0.2, 0.3, math.sqrt(1 - 0.14))  # a unit quaternion, x y z w
P = (1.5, -2.25, 3.125)


def _set_q(q_msg, q=Q):
    q_msg.x, q_msg.y, q_msg.z, q_msg.w = q


def _set_p(p_msg, p=P):
    p_msg.x, p_msg.y, p_msg.z = p


def _pose(q=Q, p=P):
    msg = PoseStamped()
    _set_q(msg.pose.orientation, q)
    _set_p(msg.pose.position, p)
    return msg


def _odom(q=Q, p=P):
    msg = Odometry()
    _set_q(msg.pose.pose.orientation, q)
    _set_p(msg.pose.pose.position, p)
    return msg


def _pose_cov(q=Q, p=P):
    msg = PoseWithCovarianceStamped()
    _set_q(msg.pose.pose.orientation, q)
    _set_p(msg.pose.pose.position, p)
    msg.pose.covariance = [float(i) for i in range(36)]  # ignored by the node
    return msg


def _transform(q=Q, p=P):
    msg = TransformStamped()
    _set_q(msg.transform.rotation, q)
    _set_p(msg.transform.translation, p)
    return msg


def _quaternion(q=Q):
    msg = QuaternionStamped()
    _set_q(msg.quaternion, q)
    return msg


def _imu(q=Q):
    msg = Imu()
    _set_q(msg.orientation, q)
    return msg


def _vector(v=P):
    msg = Vector3Stamped()
    _set_p(msg.vector, v)
    return msg


BUILDERS = {'pose': _pose, 'odom': _odom, 'transform': _transform, 'quaternion': _quaternion,
            'imu': _imu, 'pose_cov': _pose_cov}
POSED = ('pose', 'odom', 'transform', 'pose_cov')


def test_the_table_holds_the_documented_topics_once_each():
    assert INPUT_NAMES == ('pose', 'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'imu',
                           'odom', 'transform', 'pose_cov')
    assert OUTPUT_NAMES == ('quaternion', 'euler', 'rodrigues', 'rotation_vector', 'pose')
    assert len({t.relative for t in TOPICS}) == len(TOPICS) == 14
    assert {t.type_name for t in TOPICS} == {
        'geometry_msgs/msg/PoseStamped', 'geometry_msgs/msg/PoseWithCovarianceStamped',
        'geometry_msgs/msg/QuaternionStamped',
        'geometry_msgs/msg/Vector3Stamped', 'sensor_msgs/msg/Imu', 'nav_msgs/msg/Odometry',
        'geometry_msgs/msg/TransformStamped'}
    assert INPUT['imu'].relative == '~/in/imu' and INPUT['imu'].launch_argument == 'in_imu'
    assert OUTPUT['pose'].relative == '~/out/pose'
    assert all(t.representation in REPRESENTATIONS for t in TOPICS)
    assert [n for n in INPUT_NAMES if INPUT[n].carries_position] == list(POSED)


@pytest.mark.parametrize('name', list(BUILDERS))
def test_quaternion_inputs_give_xyzw_and_their_position(name):
    values, position, norm = INPUT[name].adapter(BUILDERS[name]())
    assert values == Q
    assert position == (P if name in POSED else None)
    assert norm is None
    assert all(type(v) is float for v in values)


@pytest.mark.parametrize('name', list(BUILDERS))
def test_quaternion_inputs_read_the_field_the_shared_finder_finds(name):
    # The table's paths and the orientation finder of rot-convert echo agree, input by input:
    # set a distinct quaternion at the finder's one path, and the extractor reads exactly it.
    (path,) = quaternion_paths(INPUT[name].type_name, rclpy_fields_of)
    msg = BUILDERS[name]()
    (record,) = reader_for(INPUT[name].type_name, path, rclpy_fields_of).records(msg)
    label = record.label
    target = msg
    for step in label.split('.'):
        target = getattr(target, step)
    _set_q(target, (0.5, -0.5, 0.5, 0.5))
    assert INPUT[name].adapter(msg)[0] == (0.5, -0.5, 0.5, 0.5)
    assert INPUT[name].representation == 'quaternion'


def test_the_finder_built_extractor_refuses_types_without_one_plain_orientation():
    assert quaternion_input('geometry_msgs/msg/PoseWithCovarianceStamped')(
        _pose_cov()) == (Q, None, None)
    with pytest.raises(ValueError,
                       match=r"PoseArray has orientations at \['poses\[\]\.orientation'\]"):
        quaternion_input('geometry_msgs/msg/PoseArray')
    with pytest.raises(ValueError, match=r'String has orientations at \[\]'):
        quaternion_input('std_msgs/msg/String')


@pytest.mark.parametrize('name', ['euler', 'rodrigues', 'rotation_vector'])
def test_vector_inputs_give_xyz_and_no_position(name):
    assert INPUT[name].adapter(_vector()) == (P, None, None)


@pytest.mark.parametrize('name', POSED)
@pytest.mark.parametrize('bad', [math.nan, math.inf, -math.inf])
def test_a_non_finite_position_is_a_message_error(name, bad):
    with pytest.raises(MessageError, match=r'position is not finite: \(1\.5, .*\)'):
        INPUT[name].adapter(BUILDERS[name](p=(1.5, bad, 0.0)))


def test_an_imu_without_orientation_is_a_message_error():
    msg = _imu()
    msg.orientation_covariance[0] = -1.0
    with pytest.raises(MessageError,
                       match=r'^no orientation \(orientation_covariance\[0\] = -1, REP 145\)$'):
        INPUT['imu'].adapter(msg)
    msg.orientation_covariance[0] = 0.01  # a covariance: the orientation is given
    assert INPUT['imu'].adapter(msg)[0] == Q


@pytest.mark.parametrize('q, norm', [
    ((0.0, 0.0, 0.0, 2.0), 2.0),
    ((0.0, 0.0, 0.0, 1.0 + 2 * QUATERNION_NORM_TOLERANCE), 1.0 + 2 * QUATERNION_NORM_TOLERANCE),
    ((0.0, 0.0, 0.0, 1.0 + QUATERNION_NORM_TOLERANCE / 2), None),
    ((0.0, 0.0, 0.0, 0.0), None),  # the core rejects it: no norm warning on top
    ((math.nan, 0.0, 0.0, 1.0), None),
    ((math.inf, 0.0, 0.0, 1.0), None),
])
def test_the_norm_is_reported_only_when_off_1_and_convertible(q, norm):
    assert INPUT['quaternion'].adapter(_quaternion(q))[2] == norm


def test_writers_put_plain_floats_into_messages():
    q = np.array([0.0, 0.0, np.sqrt(0.5), np.sqrt(0.5)])
    out = QuaternionStamped()
    write_quaternion(out, q, None)
    assert [out.quaternion.x, out.quaternion.y, out.quaternion.z, out.quaternion.w] == list(q)
    assert all(type(v) is float for v in (out.quaternion.z, out.quaternion.w))
    vec = Vector3Stamped()
    write_vector(vec, np.array([1.0, 2.0, 3.0]), None)
    assert (vec.vector.x, vec.vector.y, vec.vector.z) == (1.0, 2.0, 3.0)
    assert type(vec.vector.y) is float
    pose = _pose()
    write_pose(pose, q, None)  # an angle input: no position -> the origin
    assert (pose.pose.position.x, pose.pose.position.y, pose.pose.position.z) == (0.0, 0.0, 0.0)
    write_pose(pose, q, np.array(P))
    assert (pose.pose.position.x, pose.pose.position.y, pose.pose.position.z) == P
    assert type(pose.pose.position.x) is float
    msg = Quaternion()
    fill_quaternion(msg, (np.float64(0.5),) * 4)
    assert type(msg.w) is float and msg.w == 0.5
