"""
In-process tests of the node's ``continuous`` parameter and of the ``pose_cov`` input.

A real ConverterNode, its callbacks called directly with real messages; the outputs travel over
real DDS to a test node in the same process. Every output row is checked against scipy's
Rotation (the same rotation as the input, to 1e-12) and against hand-derived angles.
"""

import math
import random
import time

from geometry_msgs.msg import (
    PoseStamped,
    PoseWithCovarianceStamped,
    QuaternionStamped,
    TransformStamped,
    Vector3Stamped,
)
import pytest
from rclpy.parameter import Parameter
from rot_convert.testing.ros_messages import quaternion_of as quat
from rot_convert.testing.ros_messages import quaternion_stamped as quaternion_msg
from rot_convert.testing.ros_messages import vector_of as vec
from scipy.spatial.transform import Rotation

NS = '/inproc_continuous'
NODE = f'{NS}/rot_convert'
CONTINUOUS = ('quaternion', 'euler', 'rotation_vector')
TYPES = {'quaternion': QuaternionStamped, 'euler': Vector3Stamped,
         'rotation_vector': Vector3Stamped, 'pose': PoseStamped}


class Link:
    """Sends messages into one callback and collects one message per output for each."""

    def __init__(self, ros, node, name, outputs, received=None):
        self.ros = ros
        self.callback = node.make_callback(name)
        self.received = received or {
            o: ros.collect(TYPES[o], f'{NODE}/out/{o}', 100) for o in outputs}

    def send(self, msg, timeout=10.0):
        """Call the callback once, wait for every output; return {output: message}."""
        counts = {o: len(r) for o, r in self.received.items()}
        self.callback(msg)
        done = self.ros.spin_until(
            lambda: all(len(r) > counts[o] for o, r in self.received.items()), timeout)
        assert done, 'an output did not arrive'
        return {o: r[-1] for o, r in self.received.items()}

    def warm_up(self, msg, timeout=10.0):
        """Send `msg` until every output is heard (discovery), then forget what arrived."""
        deadline = time.monotonic() + timeout
        while not all(self.received.values()) and time.monotonic() < deadline:
            self.callback(msg)
            self.ros.spin_until(lambda: all(self.received.values()), 0.2)
        assert all(self.received.values()), 'outputs not discovered'
        self.ros.spin_for(0.1)
        for r in self.received.values():
            r.clear()


def rotations_of(outs, degrees):
    """Return {output: scipy Rotation} read from the output messages (the oracle's reading)."""
    found = {}
    if 'euler' in outs:
        found['euler'] = Rotation.from_euler('xyz', vec(outs['euler']), degrees=degrees)
    if 'rotation_vector' in outs:
        found['rotation_vector'] = Rotation.from_rotvec(vec(outs['rotation_vector']),
                                                        degrees=degrees)
    if 'quaternion' in outs:
        found['quaternion'] = Rotation.from_quat(quat(outs['quaternion'].quaternion))
    if 'pose' in outs:
        found['pose'] = Rotation.from_quat(quat(outs['pose'].pose.orientation))
    return found


def assert_same_rotation(outs, rotation, degrees):
    for name, got in rotations_of(outs, degrees).items():
        assert (got.inv() * rotation).magnitude() < 1e-12, name


def test_yaw_spinning_past_180_keeps_growing_and_quaternion_signs_stay(ros, converter):
    node = converter(continuous=True, output_degrees=True,
                     outputs=['quaternion', 'euler', 'rotation_vector', 'pose'])
    link = Link(ros, node, 'quaternion', ('quaternion', 'euler', 'rotation_vector', 'pose'))
    link.warm_up(quaternion_msg(Rotation.identity(), sec=1))
    signs = random.Random(15)
    previous_q = None
    for i in range(0, 73):  # 0 to 720 degrees of yaw in 10 degree steps, random input signs
        yaw = 10.0 * i
        rotation = Rotation.from_euler('z', yaw, degrees=True)
        outs = link.send(quaternion_msg(rotation, sec=2 + i, flip=signs.random() < 0.5))
        assert_same_rotation(outs, rotation, degrees=True)
        # Hand-derived: roll and pitch 0, yaw the input's own, unwrapped; so is the rotation
        # vector's z (a fixed axis: its norm grows past 180 degrees).
        assert vec(outs['euler']) == pytest.approx([0.0, 0.0, yaw], abs=1e-9)
        assert vec(outs['rotation_vector']) == pytest.approx([0.0, 0.0, yaw], abs=1e-9)
        q = quat(outs['quaternion'].quaternion)
        if previous_q is not None:
            assert sum(a * b for a, b in zip(q, previous_q, strict=True)) >= 0.0  # no sign flip
        previous_q = q
        assert outs['pose'].pose.orientation.w >= 0.0  # ~/out/pose stays canonical
    assert q == pytest.approx([0.0, 0.0, 0.0, 1.0], abs=1e-12)  # two turns: w back to +1
    assert outs['pose'].pose.orientation.w == pytest.approx(1.0, abs=1e-12)


def test_a_frame_change_or_a_stamp_going_back_starts_afresh(ros, converter):
    node = converter(continuous=True, output_degrees=True, outputs=['euler', 'rotation_vector'])
    link = Link(ros, node, 'quaternion', ('euler', 'rotation_vector'))
    link.warm_up(quaternion_msg(Rotation.identity(), sec=1))

    def yaw_after(yaw, sec, frame='spin'):
        rotation = Rotation.from_euler('z', yaw, degrees=True)
        outs = link.send(quaternion_msg(rotation, sec=sec, frame=frame))
        assert_same_rotation(outs, rotation, degrees=True)
        assert vec(outs['euler'])[:2] == pytest.approx([0.0, 0.0], abs=1e-9)
        assert vec(outs['euler'])[2] == pytest.approx(vec(outs['rotation_vector'])[2], abs=1e-9)
        return vec(outs['euler'])[2]

    for i, yaw in enumerate(range(0, 400, 20)):
        assert yaw_after(yaw, sec=10 + i) == pytest.approx(yaw, abs=1e-9)
    assert yaw_after(400, sec=100, frame='other') == pytest.approx(40.0, abs=1e-9)  # reset
    for i, yaw in enumerate(range(60, 400, 20)):
        assert yaw_after(yaw, sec=101 + i, frame='other') == pytest.approx(yaw, abs=1e-9)
    assert yaw_after(400, sec=101 + i, frame='other') == pytest.approx(400.0, abs=1e-9)  # same
    assert yaw_after(400, sec=50, frame='other') == pytest.approx(40.0, abs=1e-9)  # back: reset
    assert yaw_after(200, sec=51, frame='other') == pytest.approx(200.0, abs=1e-9)


def test_two_frames_on_one_topic_are_two_series(ros, converter):
    # One series per (topic, frame_id, child_frame_id, field), as echo and the bag tool have:
    # two sources interleaved on one topic each stay continuous (hand-derived yaws).
    node = converter(continuous=True, output_degrees=True, outputs=['euler'])
    link = Link(ros, node, 'quaternion', ('euler',))
    link.warm_up(quaternion_msg(Rotation.identity(), sec=1, frame='warm'))
    for i, yaw in enumerate(range(0, 400, 40)):
        for frame, offset in (('left', 0), ('right', 100)):
            rotation = Rotation.from_euler('z', yaw + offset, degrees=True)
            outs = link.send(quaternion_msg(rotation, sec=10 + i, frame=frame))
            assert vec(outs['euler'])[2] == pytest.approx(yaw + offset, abs=1e-9), (frame, yaw)


def test_a_transform_input_keys_its_series_by_child_frame_id(ros, converter):
    node = converter(continuous=True, output_degrees=True, outputs=['euler'])
    link = Link(ros, node, 'transform', ('euler',))

    def transform(yaw, sec, child):
        msg = TransformStamped()
        msg.header.stamp.sec, msg.header.frame_id, msg.child_frame_id = sec, 'odom', child
        r = msg.transform.rotation
        r.x, r.y, r.z, r.w = map(float, Rotation.from_euler('z', yaw, degrees=True).as_quat())
        return msg

    link.warm_up(transform(0.0, 1, 'warm'))
    for i, yaw in enumerate(range(0, 400, 40)):
        assert vec(link.send(transform(yaw, 10 + i, 'wheel'))['euler'])[2] == pytest.approx(
            yaw, abs=1e-9)
    # Another child of the same parent: a new series, canonical; the first one goes on.
    assert vec(link.send(transform(400, 20, 'arm'))['euler'])[2] == pytest.approx(40.0, abs=1e-9)
    assert vec(link.send(transform(400, 21, 'wheel'))['euler'])[2] == pytest.approx(
        400.0, abs=1e-9)


def test_each_input_topic_has_its_own_state(ros, converter):
    node = converter(continuous=True, output_degrees=True, outputs=['euler'])
    received = {'euler': ros.collect(Vector3Stamped, f'{NODE}/out/euler', 100)}
    quaternion_link = Link(ros, node, 'quaternion', (), received)
    pose_link = Link(ros, node, 'pose', (), received)
    quaternion_link.warm_up(quaternion_msg(Rotation.identity(), sec=1))
    for i, yaw in enumerate(range(0, 300, 30)):
        rotation = Rotation.from_euler('z', yaw, degrees=True)
        assert vec(quaternion_link.send(quaternion_msg(rotation, sec=2 + i))['euler'])[2] == \
            pytest.approx(yaw, abs=1e-9)
    pose = PoseStamped()
    pose.header.frame_id, pose.header.stamp.sec = 'spin', 100  # same frame, other topic
    pose.pose.orientation.z, pose.pose.orientation.w = math.sin(math.radians(150)), \
        math.cos(math.radians(150))  # yaw 300 = -60: the pose stream has no history
    assert vec(pose_link.send(pose)['euler'])[2] == pytest.approx(-60.0, abs=1e-9)
    rotation = Rotation.from_euler('z', 300, degrees=True)
    assert vec(quaternion_link.send(quaternion_msg(rotation, sec=50))['euler'])[2] == \
        pytest.approx(300.0, abs=1e-9)


def test_pitch_goes_on_past_the_lock_instead_of_folding_back(ros, converter):
    node = converter(continuous=True, output_degrees=True, outputs=['euler'])
    link = Link(ros, node, 'quaternion', ('euler',))
    link.warm_up(quaternion_msg(Rotation.identity(), sec=1))
    for i in range(30):  # pitch 80.35 .. 100.65 degrees, never exactly at the lock
        angles = [10.0 + 0.3 * i, 80.35 + 0.7 * i, -20.0 + 0.2 * i]
        rotation = Rotation.from_euler('xyz', angles, degrees=True)
        outs = link.send(quaternion_msg(rotation, sec=2 + i))
        assert_same_rotation(outs, rotation, degrees=True)
        assert vec(outs['euler']) == pytest.approx(angles, abs=1e-7)  # near the lock: 1e-9 rad


def test_parameter_changes_start_afresh_and_false_gives_principal_values(ros, converter):
    node = converter(continuous=True, output_degrees=True, outputs=['euler'])
    link = Link(ros, node, 'quaternion', ('euler',))
    link.warm_up(quaternion_msg(Rotation.identity(), sec=1))
    sec = iter(range(2, 1000))

    def yaw_of(yaw):
        rotation = Rotation.from_euler('z', yaw, degrees=True)
        outs = link.send(quaternion_msg(rotation, sec=next(sec)))
        assert_same_rotation(outs, rotation, degrees=node.settings.output_degrees)
        return vec(outs['euler'])[2]

    def spin_to(yaw):
        for step in range(0, yaw + 1, 30):
            yaw_of(step)
        assert yaw_of(yaw) == pytest.approx(yaw, abs=1e-9)

    spin_to(270)
    assert node.set_parameters([Parameter('euler_convention', value='xyz')])[0].successful
    assert yaw_of(270) == pytest.approx(-90.0, abs=1e-9)  # same convention spelled otherwise
    spin_to(270)
    assert node.set_parameters([Parameter('output_degrees', value=False)])[0].successful
    assert yaw_of(270) == pytest.approx(-math.pi / 2, abs=1e-12)
    assert node.set_parameters([Parameter('output_degrees', value=True)])[0].successful
    spin_to(270)
    assert node.set_parameters([Parameter('continuous', value=False)])[0].successful
    assert not node.settings.continuous
    assert [yaw_of(y) for y in (170, 190, 270)] == pytest.approx([170, -170, -90], abs=1e-9)
    assert node.set_parameters([Parameter('continuous', value=True)])[0].successful
    assert [yaw_of(y) for y in (170, 190, 270)] == pytest.approx([170, 190, 270], abs=1e-9)
    refused = node.set_parameters([Parameter('continuous', value='yes')])[0]
    assert not refused.successful and 'BOOL' in refused.reason  # rclpy's type check
    assert node.settings.continuous
    status = {kv.key: kv.value for kv in node.diagnostics().status[0].values}
    assert status['continuous'] == 'true'


def test_an_output_the_state_cannot_continue_is_skipped_and_restarts(ros, converter, capfd):
    # Outputs beyond 2^40 (rad) are refused by ContinuityState: the output is skipped
    # for that message (with a reason), and the next message starts afresh.
    node = converter(continuous=True, outputs=['euler'])
    link = Link(ros, node, 'quaternion', ('euler',))
    link.warm_up(quaternion_msg(Rotation.identity(), sec=1))
    series = ('quaternion', 'spin', None, 'quaternion')  # (input, frame_id, child, field)
    state = node._plan.streams['quaternion'].series.state(series).states['euler']
    # As if yaw had been spun for 1.75e11 turns (no public way to get there in a test).
    state._previous = [0.0, 0.0, 2.0 ** 40]
    link.callback(quaternion_msg(Rotation.from_euler('z', -0.5), sec=2))  # beyond 2^40
    ros.spin_for(0.3)
    assert link.received['euler'] == []
    status = {kv.key: kv.value for kv in node.diagnostics().status[0].values}
    assert status['out/euler skipped'] == '1'
    assert 'cannot be continued' in status['out/euler last skip']
    assert 'skipped for a message from' in capfd.readouterr().err
    outs = link.send(quaternion_msg(Rotation.from_euler('z', -0.5), sec=3))
    assert vec(outs['euler']) == pytest.approx([0.0, 0.0, -0.5], abs=1e-12)


def test_pose_with_covariance_input_ignores_the_covariance(ros, converter):
    node = converter(outputs=['euler', 'pose'])
    assert 'pose_cov' in node.settings.inputs  # one of the defaults
    link = Link(ros, node, 'pose_cov', ('euler', 'pose'))
    rotation = Rotation.from_euler('xyz', [0.3, -0.5, 1.2])
    msg = PoseWithCovarianceStamped()
    msg.header.frame_id, msg.header.stamp.sec = 'map', 42
    o = msg.pose.pose.orientation
    o.x, o.y, o.z, o.w = map(float, -rotation.as_quat())
    p = msg.pose.pose.position
    p.x, p.y, p.z = 1.5, -2.0, 0.25
    msg.pose.covariance = [float(i) for i in range(36)]  # ignored
    link.warm_up(msg)
    outs = link.send(msg)
    assert vec(outs['euler']) == pytest.approx(rotation.as_euler('xyz'), abs=1e-12)
    pose = outs['pose']
    assert quat(pose.pose.orientation) == pytest.approx(rotation.as_quat(canonical=True),
                                                        abs=1e-12)
    assert (pose.pose.position.x, pose.pose.position.y, pose.pose.position.z) == (1.5, -2.0, 0.25)
    assert pose.header.frame_id == 'map' and pose.header.stamp.sec == 42
    msg.pose.pose.position.y = math.inf
    link.callback(msg)
    status = {kv.key: kv.value for kv in node.diagnostics().status[0].values}
    assert status['in/pose_cov rejected'] == '1'
    assert status['in/pose_cov last rejection'] == 'position is not finite: (1.5, inf, 0.25)'
