"""
The node in continuous mode, and its ~/in/pose_cov input, on the wire: one real node process.

Started as ``python -m rot_convert --ros-args -p continuous:=true -p input_degrees:=true -p
output_degrees:=true``; the test
publishes and subscribes over real DDS. Expected values are scipy's Rotation and hand-derived
angles.
"""

import time

from geometry_msgs.msg import (
    PoseStamped,
    PoseWithCovarianceStamped,
    QuaternionStamped,
    Vector3Stamped,
)
import pytest
from rot_convert.testing.ros_messages import quaternion_of as quat
from rot_convert.testing.ros_messages import quaternion_stamped as quaternion_msg
from rot_convert.testing.ros_messages import vector_of as vec
from scipy.spatial.transform import Rotation

pytestmark = pytest.mark.ros

NS = '/wire_continuous'
NODE = f'{NS}/rot_convert'
TIMEOUT = 20.0


@pytest.fixture(scope='module')
def wire(start_module_node, module_ros):
    """Start the node process; return it with the test side's publishers and collectors."""
    process = start_module_node('-r', f'__ns:={NS}', '-p', 'continuous:=true',
                                '-p', 'input_degrees:=true', '-p', 'output_degrees:=true')
    ros = module_ros
    publishers = {
        'quaternion': ros.node.create_publisher(QuaternionStamped, f'{NODE}/in/quaternion', 10),
        'pose_cov': ros.node.create_publisher(PoseWithCovarianceStamped, f'{NODE}/in/pose_cov',
                                              10)}
    received = {'euler': ros.collect(Vector3Stamped, f'{NODE}/out/euler', 100),
                'rotation_vector': ros.collect(Vector3Stamped, f'{NODE}/out/rotation_vector',
                                               100),
                'quaternion': ros.collect(QuaternionStamped, f'{NODE}/out/quaternion', 100),
                'pose': ros.collect(PoseStamped, f'{NODE}/out/pose', 100)}
    for publisher in publishers.values():
        assert ros.wait_for_subscribers(publisher, timeout=TIMEOUT), process.output()
    return ros, process, publishers, received


def exchange(wire, topic, msg):
    """Publish `msg` (again, until heard) and return {output: the message with its stamp}."""
    ros, process, publishers, received = wire
    key = (msg.header.stamp.sec, msg.header.frame_id)

    def answers():
        found = {}
        for name, messages in received.items():
            for m in reversed(messages):
                if (m.header.stamp.sec, m.header.frame_id) == key:
                    found[name] = m
                    break
        return found

    deadline = time.monotonic() + TIMEOUT
    while len(answers()) < len(received) and time.monotonic() < deadline:
        publishers[topic].publish(msg)  # best-effort input: the first ones may be lost
        ros.spin_until(lambda: len(answers()) == len(received), 0.5)
    found = answers()
    assert len(found) == len(received), process.output()
    return found


def check_rotation(outs, rotation):
    """Check that every output row is the input's rotation to 1e-12 (scipy reads the rows)."""
    got = {'euler': Rotation.from_euler('xyz', vec(outs['euler']), degrees=True),
           'rotation_vector': Rotation.from_rotvec(vec(outs['rotation_vector']), degrees=True),
           'quaternion': Rotation.from_quat(quat(outs['quaternion'].quaternion)),
           'pose': Rotation.from_quat(quat(outs['pose'].pose.orientation))}
    for name, r in got.items():
        assert (r.inv() * rotation).magnitude() < 1e-12, name


def test_yaw_past_180_grows_on_the_wire_then_a_new_frame_starts_afresh(wire):
    previous = None
    for i, yaw in enumerate(range(0, 541, 30)):  # 0 .. 540 degrees about z
        rotation = Rotation.from_euler('z', yaw, degrees=True)
        outs = exchange(wire, 'quaternion', quaternion_msg(rotation, 100 + i, 'spin'))
        check_rotation(outs, rotation)
        assert vec(outs['euler']) == pytest.approx([0.0, 0.0, yaw], abs=1e-9)
        assert vec(outs['rotation_vector']) == pytest.approx([0.0, 0.0, yaw], abs=1e-9)
        q = quat(outs['quaternion'].quaternion)
        assert previous is None or sum(a * b for a, b in zip(q, previous, strict=True)) >= 0.0
        previous = q
        assert outs['pose'].pose.orientation.w >= 0.0  # ~/out/pose stays canonical
    # 540 degrees: canonical would be (0, 0, 1, 0); the continuous quaternion went on to -z.
    assert previous == pytest.approx([0.0, 0.0, -1.0, 0.0], abs=1e-12)
    rotation = Rotation.from_euler('z', 570, degrees=True)
    outs = exchange(wire, 'quaternion', quaternion_msg(rotation, 200, 'other'))  # new frame
    check_rotation(outs, rotation)
    assert vec(outs['euler']) == pytest.approx([0.0, 0.0, -150.0], abs=1e-9)  # principal again
    assert vec(outs['rotation_vector']) == pytest.approx([0.0, 0.0, -150.0], abs=1e-9)
    assert outs['quaternion'].quaternion.w > 0.0


def test_pose_with_covariance_on_the_wire(wire):
    rotation = Rotation.from_euler('xyz', [20.0, -35.0, 120.0], degrees=True)
    msg = PoseWithCovarianceStamped()
    msg.header.stamp.sec, msg.header.frame_id = 300, 'map'
    o = msg.pose.pose.orientation
    o.x, o.y, o.z, o.w = map(float, rotation.as_quat())
    p = msg.pose.pose.position
    p.x, p.y, p.z = 3.0, -4.5, 0.125
    msg.pose.covariance = [0.01 * i for i in range(36)]
    outs = exchange(wire, 'pose_cov', msg)
    check_rotation(outs, rotation)
    assert vec(outs['euler']) == pytest.approx([20.0, -35.0, 120.0], abs=1e-9)
    position = outs['pose'].pose.position
    assert (position.x, position.y, position.z) == (3.0, -4.5, 0.125)
