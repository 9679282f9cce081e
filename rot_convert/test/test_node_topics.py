"""
The converter node's topics, against one real node process (default parameters) per module.

Expected values come from scipy's Rotation (test-only oracle), never from rot_convert's core.
"""

import math
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, QuaternionStamped, Vector3Stamped
import numpy as np
import pytest
from rot_convert.ros.topics import INPUTS, OUTPUTS
from rot_convert.testing import oracles
from rot_convert.testing.asserts import canonical
from rot_convert.testing.ros_messages import latest_diagnostics, stamp, with_stamp
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import Imu


pytestmark = pytest.mark.ros

NS = '/rot_convert'
ROTATION = Rotation.from_euler('xyz', [0.3, -0.4, 0.5])
# The node's topic table (its names and types are checked against the docs in
# test_docs_reference.py); which field holds what is this test's own reading below.
OUTPUT_TYPES = {topic.name: topic.msg_type for topic in OUTPUTS}
INPUT_TYPES = {topic.name: topic.msg_type for topic in INPUTS}


def gibbs(rotation):
    return oracles.values_of('rodrigues', rotation)


def expected(rotation):
    return {'quaternion': canonical(rotation.as_quat()), 'euler': rotation.as_euler('xyz'),
            'rodrigues': gibbs(rotation), 'rotation_vector': rotation.as_rotvec()}


def set_quaternion(field, q):
    field.x, field.y, field.z, field.w = (float(v) for v in q)


def set_vector(field, v):
    field.x, field.y, field.z = (float(c) for c in v)


def make_input(name, rotation, position=(0.0, 0.0, 0.0), quaternion=None):
    """Return an input message of topic `name` holding `rotation` (or a raw quaternion)."""
    q = rotation.as_quat() if quaternion is None else quaternion
    msg = INPUT_TYPES[name]()
    if name == 'pose':
        set_quaternion(msg.pose.orientation, q)
        set_vector(msg.pose.position, position)
    elif name == 'quaternion':
        set_quaternion(msg.quaternion, q)
    elif name == 'euler':
        set_vector(msg.vector, rotation.as_euler('xyz'))
    elif name == 'rodrigues':
        set_vector(msg.vector, gibbs(rotation))
    elif name == 'rotation_vector':
        set_vector(msg.vector, rotation.as_rotvec())
    elif name == 'imu':
        set_quaternion(msg.orientation, q)
    elif name == 'odom':
        set_quaternion(msg.pose.pose.orientation, q)
        set_vector(msg.pose.pose.position, position)
    elif name == 'transform':
        set_quaternion(msg.transform.rotation, q)
        set_vector(msg.transform.translation, position)
    elif name == 'pose_cov':
        set_quaternion(msg.pose.pose.orientation, q)
        set_vector(msg.pose.pose.position, position)
        msg.pose.covariance = [float(i) for i in range(36)]  # ignored by the node
    else:
        raise AssertionError(f'make_input does not know input {name!r}')
    return msg


def vector(msg):
    return np.array([msg.vector.x, msg.vector.y, msg.vector.z])


def quaternion(q):
    return np.array([q.x, q.y, q.z, q.w])


@pytest.fixture(scope='module')
def node(start_module_node):
    return start_module_node()


@pytest.fixture(scope='module')
def outputs(module_ros, node):
    collected = {name: module_ros.collect(t, f'{NS}/out/{name}')
                 for name, t in OUTPUT_TYPES.items()}
    for name in OUTPUT_TYPES:
        assert module_ros.wait_for_publishers(f'{NS}/out/{name}', timeout=20.0), node.output()
    return collected


@pytest.fixture(scope='module')
def publishers(module_ros, node):
    return {name: module_ros.node.create_publisher(t, f'{NS}/in/{name}', 10)
            for name, t in INPUT_TYPES.items()}


@pytest.fixture(scope='module')
def diagnostics(module_ros, node):
    return module_ros.collect(DiagnosticArray, '/diagnostics')


def exchange(ros, publishers, outputs, name, msg, frame_id='test_frame', wanted=None):
    """Publish (stamped) until every wanted output has it; return {output: first message}."""
    sec = stamp(msg, frame_id)
    wanted = tuple(OUTPUT_TYPES) if wanted is None else wanted

    def done():
        return all(with_stamp(outputs[o], sec) for o in wanted)

    assert ros.publish_until(publishers[name], msg, done), f'no answer on {wanted} to {name}'
    return {o: with_stamp(outputs[o], sec)[0] for o in OUTPUT_TYPES if with_stamp(outputs[o], sec)}


def send_once(ros, publishers, outputs, name, msg, wanted=('quaternion',), timeout=5.0):
    """Publish exactly once (the topic must already be matched); return the key stamp."""
    sec = stamp(msg)
    publishers[name].publish(msg)
    if wanted:
        assert ros.spin_until(lambda: all(with_stamp(outputs[o], sec) for o in wanted), timeout)
    return sec


def check_outputs(got, rotation, position=(0.0, 0.0, 0.0)):
    want = expected(rotation)
    np.testing.assert_allclose(quaternion(got['quaternion'].quaternion), want['quaternion'],
                               atol=1e-9)
    for name in ('euler', 'rodrigues', 'rotation_vector'):
        np.testing.assert_allclose(vector(got[name]), want[name], atol=1e-9, err_msg=name)
    pose = got['pose'].pose
    np.testing.assert_allclose(quaternion(pose.orientation), want['quaternion'], atol=1e-9)
    np.testing.assert_allclose([pose.position.x, pose.position.y, pose.position.z], position)


POSITIONS = {'pose': (1.0, 2.0, 3.0), 'odom': (4.0, -5.0, 6.5), 'transform': (-7.0, 8.0, 0.25),
             'pose_cov': (0.5, 1.5, -2.5)}


@pytest.mark.parametrize('name', list(INPUT_TYPES))
def test_each_input_gives_every_output_with_the_header_copied(module_ros, publishers, outputs,
                                                              name):
    position = POSITIONS.get(name, (0.0, 0.0, 0.0))
    msg = make_input(name, ROTATION, position)
    got = exchange(module_ros, publishers, outputs, name, msg, frame_id=f'frame_of_{name}')
    check_outputs(got, ROTATION, position)
    for out in got.values():
        assert out.header.frame_id == f'frame_of_{name}'
        assert out.header.stamp.sec == msg.header.stamp.sec
        assert out.header.stamp.nanosec == 987654321


def test_angle_inputs_publish_a_zero_position(module_ros, publishers, outputs):
    msg = make_input('rotation_vector', ROTATION)
    got = exchange(module_ros, publishers, outputs, 'rotation_vector', msg)
    p = got['pose'].pose.position
    assert (p.x, p.y, p.z) == (0.0, 0.0, 0.0)


def test_every_output_is_published_once_per_message(module_ros, publishers, outputs):
    exchange(module_ros, publishers, outputs, 'quaternion', make_input('quaternion', ROTATION))
    sec = send_once(module_ros, publishers, outputs, 'quaternion',
                    make_input('quaternion', ROTATION), wanted=tuple(OUTPUT_TYPES))
    module_ros.spin_for(0.5)
    assert {o: len(with_stamp(outputs[o], sec)) for o in OUTPUT_TYPES} == dict.fromkeys(
        OUTPUT_TYPES, 1)


def test_non_canonical_non_unit_quaternion_is_normalised_with_a_warning(
        module_ros, publishers, outputs, node):
    q = -2.0 * ROTATION.as_quat()  # w < 0 and norm 2: the same rotation
    got = exchange(module_ros, publishers, outputs, 'imu', make_input('imu', ROTATION,
                                                                      quaternion=q))
    check_outputs(got, ROTATION)
    assert module_ros.spin_until(lambda: 'quaternion norm 2 is not 1' in node.output(), 5.0), \
        node.output()


def test_180_degree_rotation_skips_only_rodrigues(module_ros, publishers, outputs, node):
    half_turn = Rotation.from_rotvec([0.0, 0.0, math.pi])
    others = ('quaternion', 'euler', 'rotation_vector', 'pose')
    exchange(module_ros, publishers, outputs, 'transform', make_input('transform', ROTATION))
    msg = make_input('transform', half_turn, quaternion=(0.0, 0.0, 1.0, 0.0))
    sec = send_once(module_ros, publishers, outputs, 'transform', msg, wanted=others)
    got = {o: with_stamp(outputs[o], sec)[0] for o in others}
    np.testing.assert_allclose(quaternion(got['quaternion'].quaternion), [0, 0, 1, 0])
    np.testing.assert_allclose(vector(got['rotation_vector']), [0, 0, math.pi], atol=1e-12)
    np.testing.assert_allclose(Rotation.from_euler('xyz', vector(got['euler'])).as_matrix(),
                               half_turn.as_matrix(), atol=1e-12)
    # The next message is converted completely, rodrigues included.
    after = exchange(module_ros, publishers, outputs, 'transform',
                     make_input('transform', ROTATION))
    check_outputs(after, ROTATION)
    assert not with_stamp(outputs['rodrigues'], sec)
    assert module_ros.spin_until(lambda: f'{NS}/out/rodrigues skipped' in node.output(), 5.0)
    assert 'not representable' in node.output()


def _nan_quaternion(name):
    return make_input(name, ROTATION, quaternion=(0.1, math.nan, 0.2, 0.9))


def _bad_vector(value):
    def build(name):
        msg = Vector3Stamped()
        msg.vector.x, msg.vector.y, msg.vector.z = 0.1, value, 0.2
        return msg
    return build


def _imu_without_orientation(name):
    msg = Imu()
    msg.orientation_covariance[0] = -1.0
    return msg


BAD_MESSAGES = {
    # topic: (builder, text the warning must contain)
    # the quaternion inputs in the words echo and the bag tool use (orientations.reader)
    'quaternion': (_nan_quaternion, 'non-finite quaternion component: (0.1, nan, 0.2, 0.9)'),
    'pose': (lambda n: make_input(n, ROTATION, quaternion=(math.inf, 0.0, 0.0, 1.0)),
             'non-finite quaternion component: (inf, 0.0, 0.0, 1.0)'),
    'transform': (lambda n: make_input(n, ROTATION, quaternion=(0.0, 0.0, 0.0, 0.0)),
                  'zero quaternion: (0.0, 0.0, 0.0, 0.0)'),
    'euler': (_bad_vector(math.nan), 'not finite'),
    'rodrigues': (_bad_vector(math.inf), 'not finite'),
    'rotation_vector': (_bad_vector(-math.inf), 'not finite'),
    'imu': (_imu_without_orientation, 'no orientation (orientation_covariance[0] = -1, REP 145)'),
    'odom': (lambda n: make_input(n, ROTATION, position=(0.0, math.nan, 0.0)),
             'position is not finite'),
}


@pytest.mark.parametrize('name', list(BAD_MESSAGES))
def test_bad_message_publishes_nothing_and_the_next_good_one_converts(
        module_ros, publishers, outputs, diagnostics, node, name):
    build, problem = BAD_MESSAGES[name]
    exchange(module_ros, publishers, outputs, name, make_input(name, ROTATION))  # matched now
    bad_sec = send_once(module_ros, publishers, outputs, name, build(name), wanted=())
    got = exchange(module_ros, publishers, outputs, name, make_input(name, ROTATION))
    check_outputs(got, ROTATION)
    assert not any(with_stamp(outputs[o], bad_sec) for o in OUTPUT_TYPES)
    warning = f'{NS}/in/{name}: message rejected, nothing published'

    def warned():
        return any(warning in line and problem in line for line in node.output().splitlines())

    assert module_ros.spin_until(warned, 5.0), node.output()
    assert module_ros.spin_until(
        lambda: int((latest_diagnostics(diagnostics, 'rot_convert') or {}).get(
            f'in/{name} rejected', 0)) >= 1, 5.0)
    assert node.proc.poll() is None


def test_diagnostics_count_received_converted_rejected_and_skipped(
        module_ros, publishers, outputs, diagnostics, node):
    name = 'euler'
    exchange(module_ros, publishers, outputs, name, make_input(name, ROTATION))  # matched now
    module_ros.spin_for(1.5)  # the report after the warm-up
    before = latest_diagnostics(diagnostics, 'rot_convert')
    assert before is not None, node.output()
    for _ in range(3):
        send_once(module_ros, publishers, outputs, name, make_input(name, ROTATION))
    for _ in range(2):
        send_once(module_ros, publishers, outputs, name, _bad_vector(math.nan)(name), wanted=())
    send_once(module_ros, publishers, outputs, name, make_input(name, ROTATION))

    def delta(values, key):
        return int(values[key]) - int(before[key])

    want = {f'in/{name} received': 6, f'in/{name} converted': 4, f'in/{name} rejected': 2,
            'out/euler published': 4, 'out/rodrigues skipped': 0, 'in/pose received': 0}

    def counted():
        now = latest_diagnostics(diagnostics, 'rot_convert')
        return now is not None and {k: delta(now, k) for k in want} == want

    assert module_ros.spin_until(counted, 5.0), (before, latest_diagnostics(diagnostics, 'rot'))
    status = [s for a in diagnostics for s in a.status if s.name.startswith('rot_convert')][-1]
    assert status.name == 'rot_convert: converter'
    assert status.hardware_id == '/rot_convert'
    assert latest_diagnostics(diagnostics, 'rot_convert')['euler_convention'] == 'sxyz'


def test_diagnostics_arrive_about_once_a_second(module_ros, diagnostics, node):
    start = len(diagnostics)
    began = time.monotonic()
    module_ros.spin_until(lambda: len(diagnostics) >= start + 3, 8.0)
    assert len(diagnostics) >= start + 3
    assert 1.5 <= time.monotonic() - began <= 6.0


def test_random_hostile_contents_never_stop_the_node(module_ros, publishers, outputs, node):
    rng = np.random.default_rng(7)
    specials = [math.nan, math.inf, -math.inf, 0.0, -0.0, 1e308, -1e308, 5e-324, 1e-160, 1.0]

    def number():
        return float(rng.choice(specials)) if rng.random() < 0.5 else float(rng.normal() * 10)

    for name in INPUT_TYPES:
        exchange(module_ros, publishers, outputs, name, make_input(name, ROTATION))  # matched
    for i in range(240):
        name = list(INPUT_TYPES)[i % len(INPUT_TYPES)]
        q = [number() for _ in range(4)]
        msg = make_input(name, ROTATION, position=[number() for _ in range(3)], quaternion=q)
        if isinstance(msg, Vector3Stamped):
            set_vector(msg.vector, q[:3])
        stamp(msg)
        publishers[name].publish(msg)
        if i % 20 == 0:
            module_ros.spin_for(0.01)
    for name in INPUT_TYPES:
        got = exchange(module_ros, publishers, outputs, name, make_input(name, ROTATION))
        check_outputs(got, ROTATION)
    assert node.proc.poll() is None
    assert 'Traceback' not in node.output()
    for received in outputs.values():
        for m in received[-50:]:
            fields = ([m.pose.orientation.x, m.pose.position.y] if isinstance(m, PoseStamped)
                      else [m.quaternion.w] if isinstance(m, QuaternionStamped)
                      else [m.vector.x, m.vector.y, m.vector.z])
            assert all(math.isfinite(v) for v in fields)
