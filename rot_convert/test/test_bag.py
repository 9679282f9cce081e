"""
rot-convert bag: rosbag2 bags written here with rosbags' writer, in both storages.

Values are checked against scipy's Rotation (an independent oracle); --write round-trips are
read back with rosbags; plots are checked as files. No ROS process is started. Every run goes
through rot_convert.testing.bag_runs, which asserts that the input bag is unchanged.
"""

import csv
import io
import json
import math
from pathlib import Path
import struct
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_types_from_msg, get_typestore, Stores
from rot_convert import is_gimbal_lock
from rot_convert.bag import command
from rot_convert.bag.blocks import gimbal_lock_mask
from rot_convert.testing import asserts, oracles
from rot_convert.testing.bag_runs import InputGuard, run
from rot_convert.testing.samples import random_quaternions, rng_of

REPO = Path(__file__).resolve().parents[2]
STORAGES = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}
ARM_DEFINITION = """\
std_msgs/Header header
geometry_msgs/Quaternion wrist
float64 gripper
"""
ARM_TYPE = 'rc_test_msgs/msg/Arm'
START_NS = 1_700_000_000_000_000_000
STEP_NS = 10_000_000


def _store():
    store = get_typestore(Stores.ROS2_JAZZY)
    store.register(get_types_from_msg(ARM_DEFINITION, ARM_TYPE))
    return store


def _random_quaternions(count, seed):
    """Return (count, 4) random quaternions (x, y, z, w), both signs, off unit length a bit."""
    rng = rng_of(seed)
    q = random_quaternions(count, rng)
    return q * rng.choice([-1.0, 1.0], size=(count, 1)) * rng.uniform(0.999, 1.001, (count, 1))


class _Builder:
    """Message constructors from a rosbags typestore."""

    def __init__(self, store):
        self.store = store
        self.t = store.types

    def time(self, i):
        return self.t['builtin_interfaces/msg/Time'](sec=1000 + i, nanosec=123456789)

    def header(self, i, frame='base'):
        return self.t['std_msgs/msg/Header'](stamp=self.time(i), frame_id=frame)

    def quaternion(self, q):
        return self.t['geometry_msgs/msg/Quaternion'](
            x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))

    def vector(self):
        return self.t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0)

    def pose(self, q):
        return self.t['geometry_msgs/msg/Pose'](
            position=self.t['geometry_msgs/msg/Point'](x=1.0, y=2.0, z=3.0),
            orientation=self.quaternion(q))

    def imu(self, i, q, covariance0=0.0):
        covariance = np.zeros(9)
        covariance[0] = covariance0
        return self.t['sensor_msgs/msg/Imu'](
            header=self.header(i, 'imu_link'), orientation=self.quaternion(q),
            orientation_covariance=covariance, angular_velocity=self.vector(),
            angular_velocity_covariance=np.zeros(9), linear_acceleration=self.vector(),
            linear_acceleration_covariance=np.zeros(9))

    def odometry(self, i, q):
        t = self.t
        return t['nav_msgs/msg/Odometry'](
            header=self.header(i, 'odom'), child_frame_id='base_link',
            pose=t['geometry_msgs/msg/PoseWithCovariance'](
                pose=self.pose(q), covariance=np.zeros(36)),
            twist=t['geometry_msgs/msg/TwistWithCovariance'](
                twist=t['geometry_msgs/msg/Twist'](linear=self.vector(),
                                                   angular=self.vector()),
                covariance=np.zeros(36)))

    def pose_array(self, i, quaternions):
        return self.t['geometry_msgs/msg/PoseArray'](
            header=self.header(i, 'map'), poses=[self.pose(q) for q in quaternions])

    def transform(self, i, q, frame='world'):
        t = self.t
        return t['geometry_msgs/msg/TransformStamped'](
            header=self.header(i, frame), child_frame_id='tool',
            transform=t['geometry_msgs/msg/Transform'](translation=self.vector(),
                                                       rotation=self.quaternion(q)))

    def tf(self, i, quaternions):
        return self.t['tf2_msgs/msg/TFMessage'](
            transforms=[self.transform(i, q, f'frame{k}') for k, q in enumerate(quaternions)])

    def arm(self, i, q):
        return self.t[ARM_TYPE](header=self.header(i, 'arm'), wrist=self.quaternion(q),
                                gripper=0.5)

    def string(self, text):
        return self.t['std_msgs/msg/String'](data=text)


def write_bag(path, storage, topics):
    """
    Write a bag: ``topics`` maps name -> (type, [message, ...]); messages interleave in time.

    Message i of every topic is received at START_NS + i * STEP_NS (+ the topic's index in ns).
    """
    store = _store()
    with Writer(path, version=9, storage_plugin=STORAGES[storage]) as writer:
        connections = {name: writer.add_connection(name, msgtype, typestore=store)
                       for name, (msgtype, _) in topics.items()}
        longest = max(len(messages) for _, messages in topics.values())
        for i in range(longest):
            for k, (name, (msgtype, messages)) in enumerate(topics.items()):
                if i < len(messages):
                    writer.write(connections[name], START_NS + i * STEP_NS + k,
                                 store.serialize_cdr(messages[i], msgtype))
    return path


def read_csv(text):
    return list(csv.DictReader(io.StringIO(text)))


def oracle_euler(quaternions, seq='xyz'):
    """Return the oracle's Euler angles in degrees (``xyz`` extrinsic = sxyz, ``ZYX`` = rzyx)."""
    return oracles.values_of('euler', oracles.rotation_of('quaternion', quaternions), seq,
                             degrees=True)


def same_rotation_euler(a, b, seq, tol=1e-9):
    """Assert two Euler triples (degrees) describe one rotation (compares matrices)."""
    asserts.assert_same_rotation('euler', a, oracles.matrix_of('euler', b, seq, degrees=True),
                                 seq, degrees=True, tol=tol)


@pytest.fixture(scope='module')
def builder():
    return _Builder(_store())


@pytest.fixture(scope='module')
def samples():
    return _random_quaternions(60, seed=16)


def _mixed_topics(b, q):
    return {
        '/imu/data': ('sensor_msgs/msg/Imu', [b.imu(i, q[i]) for i in range(20)]),
        '/odom': ('nav_msgs/msg/Odometry', [b.odometry(i, q[20 + i]) for i in range(10)]),
        '/tool': ('geometry_msgs/msg/TransformStamped',
                  [b.transform(i, q[30 + i]) for i in range(5)]),
        '/targets': ('geometry_msgs/msg/PoseArray',
                     [b.pose_array(i, q[35 + 3 * i:35 + 3 * i + i % 4]) for i in range(5)]),
        '/arm': (ARM_TYPE, [b.arm(i, q[50 + i]) for i in range(5)]),
        '/chatter': ('std_msgs/msg/String', [b.string('hello') for _ in range(3)]),
    }


@pytest.fixture(scope='module', params=sorted(STORAGES))
def mixed_bag(request, tmp_path_factory, builder, samples):
    path = tmp_path_factory.mktemp(f'mixed_{request.param}') / 'bag'
    return write_bag(path, request.param, _mixed_topics(builder, samples)), request.param


def test_every_orientation_topic_matches_scipy(mixed_bag, samples, capsys):
    path, _ = mixed_bag
    code, out, err = run([path, '--degrees'], capsys)
    assert code == 0, err
    assert err == ''
    rows = read_csv(out)
    assert list(rows[0]) == ['topic', 'receive_time_ns', 'stamp_ns', 'frame_id', 'child_frame_id',
                             'field', 'roll_deg', 'pitch_deg', 'yaw_deg', 'gimbal_lock',
                             'problem']
    by_topic = {}
    for row in rows:
        by_topic.setdefault(row['topic'], []).append(row)
    assert sorted(by_topic) == ['/arm', '/imu/data', '/odom', '/targets', '/tool']
    expected = {
        '/imu/data': (samples[0:20], 'orientation', 'imu_link'),
        '/odom': (samples[20:30], 'pose.pose.orientation', 'odom'),
        '/tool': (samples[30:35], 'transform.rotation', 'world'),
        '/arm': (samples[50:55], 'wrist', 'arm'),
    }
    for topic, (quaternions, field, frame) in expected.items():
        got = by_topic[topic]
        assert [r['field'] for r in got] == [field] * len(quaternions)
        assert {r['frame_id'] for r in got} == {frame}
        assert {r['problem'] for r in got} == {''}
        values = np.array([[float(r[k]) for k in ('roll_deg', 'pitch_deg', 'yaw_deg')]
                           for r in got])
        assert np.allclose(values, oracle_euler(quaternions), atol=1e-9)
        assert [r['stamp_ns'] for r in got] == [f'{1000 + i}123456789'
                                                for i in range(len(quaternions))]
    # PoseArray: one row per pose, indices in the field path; message i holds i % 4 poses.
    targets = by_topic['/targets']
    expected_fields = [f'poses[{k}].orientation' for i in range(5) for k in range(i % 4)]
    assert [r['field'] for r in targets] == expected_fields
    quaternions = np.concatenate([samples[35 + 3 * i:35 + 3 * i + i % 4] for i in range(5)])
    values = np.array([[float(r[k]) for k in ('roll_deg', 'pitch_deg', 'yaw_deg')]
                       for r in targets])
    assert np.allclose(values, oracle_euler(quaternions), atol=1e-9)


def test_receive_times_are_exact_and_ordered(mixed_bag, capsys):
    path, _ = mixed_bag
    code, out, _ = run([path, '--topic', '/imu/data'], capsys)
    assert code == 0
    times = [r['receive_time_ns'] for r in read_csv(out)]
    assert times == [str(START_NS + i * STEP_NS) for i in range(20)]


@pytest.mark.parametrize('convention, seq', [('rzyx', 'ZYX'), ('szxz', 'zxz')])
def test_other_conventions_and_radians(mixed_bag, samples, capsys, convention, seq):
    path, _ = mixed_bag
    code, out, err = run([path, '--topic', '/imu/data', '--to-convention', convention], capsys)
    assert code == 0, err
    rows = read_csv(out)
    names = [k for k in rows[0] if k.endswith('_rad')]
    assert len(names) == 3
    if convention == 'rzyx':
        assert names == ['yaw_rad', 'pitch_rad', 'roll_rad']
    values = np.degrees([[float(r[k]) for k in names] for r in rows])
    for got, want in zip(values, oracle_euler(samples[:20], seq), strict=True):
        same_rotation_euler(got, want, seq)


def test_quaternion_output_is_canonical_unit(mixed_bag, samples, capsys):
    path, _ = mixed_bag
    code, out, _ = run([path, '--topic', '/odom', '--to', 'quaternion'], capsys)
    assert code == 0
    rows = read_csv(out)
    got = np.array([[float(r[k]) for k in 'xyzw'] for r in rows])
    want = samples[20:30] / np.linalg.norm(samples[20:30], axis=1)[:, None]
    want *= np.where(want[:, 3:] < 0, -1.0, 1.0)
    assert np.allclose(got, want, atol=1e-12)
    assert 'gimbal_lock' not in rows[0]


def test_json_lines_same_content(mixed_bag, samples, capsys):
    path, _ = mixed_bag
    code, out, _ = run([path, '--topic', '/imu/data', '--json', '--degrees'], capsys)
    assert code == 0
    records = [json.loads(line) for line in out.splitlines()]
    assert len(records) == 20
    assert records[0]['topic'] == '/imu/data'
    assert [r['stamp_ns'] for r in records] == [(1000 + i) * 10**9 + 123456789
                                                for i in range(20)]
    assert [r['receive_time_ns'] for r in records] == [START_NS + i * STEP_NS
                                                       for i in range(20)]
    values = np.array([[r['roll_deg'], r['pitch_deg'], r['yaw_deg']] for r in records])
    assert np.allclose(values, oracle_euler(samples[:20]), atol=1e-9)
    assert {r['gimbal_lock'] for r in records} == {False}
    assert {r['problem'] for r in records} == {None}


def test_field_option_picks_one_path(mixed_bag, capsys):
    path, _ = mixed_bag
    code, out, _ = run([path, '--topic', '/targets', '--field', 'poses[].orientation'], capsys)
    assert code == 0
    assert len(read_csv(out)) == sum(i % 4 for i in range(5))
    code, _, err = run([path, '--topic', '/odom', '--field', 'orientation'], capsys)
    assert code == 2
    assert 'has no field orientation' in err and 'pose.pose.orientation' in err


def test_tf_message_rows_carry_each_transforms_header(tmp_path, builder, samples, capsys):
    bag = write_bag(tmp_path / 'tf', 'mcap', {
        '/tf': ('tf2_msgs/msg/TFMessage', [builder.tf(i, samples[2 * i:2 * i + 2])
                                           for i in range(3)])})
    code, out, _ = run([bag, '--degrees'], capsys)
    assert code == 0
    rows = read_csv(out)
    assert [r['field'] for r in rows] == ['transforms[0].transform.rotation',
                                          'transforms[1].transform.rotation'] * 3
    assert [r['frame_id'] for r in rows] == ['frame0', 'frame1'] * 3
    values = np.array([[float(r[k]) for k in ('roll_deg', 'pitch_deg', 'yaw_deg')]
                       for r in rows])
    assert np.allclose(values, oracle_euler(samples[:6]), atol=1e-9)


@pytest.mark.parametrize('storage', sorted(STORAGES))
def test_invalid_orientations_are_marked_and_counted(tmp_path, builder, storage, capsys):
    good = [0.0, 0.0, math.sin(0.25), math.cos(0.25)]
    quaternions = [good, [math.nan, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0],
                   [math.inf, 0.0, 0.0, 1.0], good]
    messages = [builder.imu(i, q) for i, q in enumerate(quaternions)]
    messages.append(builder.imu(5, good, covariance0=-1.0))  # REP 145: no orientation
    bag = write_bag(tmp_path / 'bad', storage, {'/imu': ('sensor_msgs/msg/Imu', messages)})
    code, out, err = run([bag, '--degrees'], capsys)
    assert code == 0
    rows = read_csv(out)
    assert len(rows) == 6
    assert [r['problem'] for r in rows] == [
        '', 'non-finite quaternion component', 'zero quaternion',
        'non-finite quaternion component', '',
        'no orientation (orientation_covariance[0] = -1, REP 145)']
    for row in rows:
        if row['problem']:
            assert row['roll_deg'] == row['pitch_deg'] == row['yaw_deg'] == ''
            assert row['gimbal_lock'] == ''
        else:
            assert float(row['yaw_deg']) == pytest.approx(28.64788975654116, abs=1e-9)
    assert 'rot-convert bag: 4 of 6 orientations invalid' in err
    assert '2 non-finite quaternion component' in err and '1 zero quaternion' in err
    assert 'Traceback' not in err


def test_gimbal_lock_marked(tmp_path, builder, capsys):
    half = math.sqrt(0.5)
    # sxyz pitch +90 degrees exactly (about y), and one far from it.
    quaternions = [[0.0, half, 0.0, half], [0.0, 0.0, 0.0, 1.0]]
    bag = write_bag(tmp_path / 'lock', 'mcap', {
        '/imu': ('sensor_msgs/msg/Imu', [builder.imu(i, q) for i, q in enumerate(quaternions)])})
    code, out, _ = run([bag, '--degrees'], capsys)
    assert code == 0
    rows = read_csv(out)
    assert [r['gimbal_lock'] for r in rows] == ['true', 'false']
    assert float(rows[0]['pitch_deg']) == pytest.approx(90.0, abs=1e-9)


def test_gimbal_lock_mask_agrees_with_is_gimbal_lock():
    grid = np.radians(np.array([[a, b, c] for a in (0, 30) for b in
                                (-180, -90, -90 + 1e-8, -45, 0, 1e-12, 45, 90, 90 - 1e-10,
                                 180, 270, 450) for c in (0, -60)], dtype=float))
    for convention in ('sxyz', 'rzyx', 'szxz', 'ryxy'):
        mask = gimbal_lock_mask(grid, convention)
        assert mask.tolist() == [is_gimbal_lock(row, convention) for row in grid.tolist()]
        degrees = gimbal_lock_mask(np.degrees(grid), convention, degrees=True)
        assert degrees.tolist() == mask.tolist()


def test_write_round_trip(mixed_bag, samples, tmp_path, capsys):
    path, storage = mixed_bag
    out_bag = tmp_path / 'converted'
    code, out, err = run([path, '--write', out_bag, '--degrees'], capsys)
    assert code == 0, err
    assert out == ''  # --write alone writes no table
    assert (out_bag / 'metadata.yaml').is_file()
    suffix = '.mcap' if storage == 'mcap' else '.db3'
    assert list(out_bag.glob('*' + suffix))
    with AnyReader([path]) as reader:
        originals = [(c.topic, t, bytes(raw)) for c, t, raw in reader.messages()]
    with AnyReader([out_bag]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        copied = [(c.topic, t, bytes(raw)) for c, t, raw in reader.messages()
                  if c.topic in {x[0] for x in originals}]
        euler = [(t, reader.deserialize(raw, c.msgtype)) for c, t, raw in reader.messages(
            [c for c in reader.connections if c.topic == '/imu/data/euler'])]
        quats = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages(
            [c for c in reader.connections if c.topic == '/odom/quaternion'])]
        rotvec = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages(
            [c for c in reader.connections if c.topic == '/arm/rotation_vector'])]
        types = {c.topic: c.msgtype for c in reader.connections}
    assert copied == originals  # every input message, byte for byte, same receive times
    assert counts['/imu/data/euler'] == counts['/imu/data/rodrigues'] == 20
    assert counts['/targets/poses_1/orientation/euler'] == 2  # messages 2, 3: a 2nd pose
    assert counts['/targets/poses_2/orientation/euler'] == 1  # message 3: a 3rd pose
    assert types['/imu/data/euler'] == 'geometry_msgs/msg/Vector3Stamped'
    assert types['/odom/quaternion'] == 'geometry_msgs/msg/QuaternionStamped'
    assert '/chatter/euler' not in counts
    got = np.array([[m.vector.x, m.vector.y, m.vector.z] for _, m in euler])
    assert np.allclose(got, oracle_euler(samples[:20]), atol=1e-9)
    assert [t for t, _ in euler] == [START_NS + i * STEP_NS for i in range(20)]
    assert [(m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id)
            for _, m in euler] == [(1000 + i, 123456789, 'imu_link') for i in range(20)]
    q = np.array([[m.quaternion.x, m.quaternion.y, m.quaternion.z, m.quaternion.w]
                  for m in quats])
    want = samples[20:30] / np.linalg.norm(samples[20:30], axis=1)[:, None]
    want *= np.where(want[:, 3:] < 0, -1.0, 1.0)
    assert np.allclose(q, want, atol=1e-12)
    v = np.array([[m.vector.x, m.vector.y, m.vector.z] for m in rotvec])
    want = oracles.values_of('rotation_vector', oracles.rotation_of('quaternion', samples[50:55]),
                             degrees=True)
    assert np.allclose(v, want, atol=1e-9)
    # The written bag is itself a bag the tool reads: its quaternions give the same angles.
    code, out, _ = run([out_bag, '--topic', '/imu/data/quaternion', '--degrees'], capsys)
    assert code == 0
    again = np.array([[float(r[k]) for k in ('roll_deg', 'pitch_deg', 'yaw_deg')]
                      for r in read_csv(out)])
    assert np.allclose(again, got, atol=1e-9)


def test_write_skips_rodrigues_at_180_degrees(tmp_path, builder, capsys):
    quaternions = [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
    bag = write_bag(tmp_path / 'half_turn', 'mcap', {
        '/imu': ('sensor_msgs/msg/Imu', [builder.imu(i, q) for i, q in enumerate(quaternions)])})
    out_bag = tmp_path / 'out'
    code, _, err = run([bag, '--write', out_bag], capsys)
    assert code == 0, err
    with AnyReader([out_bag]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert counts['/imu/euler'] == 2
    assert counts['/imu/rodrigues'] == 1


def test_write_refuses_existing_target_and_leaves_input_alone(mixed_bag, tmp_path, capsys):
    path, _ = mixed_bag
    guard = InputGuard(path)  # run() checks each run; this checks the whole test
    target = tmp_path / 'exists'
    target.mkdir()
    code, _, err = run([path, '--write', target], capsys)
    assert code == 2
    assert 'exists already' in err
    code, _, err = run([path, '--write', tmp_path / 'fresh', '--csv', tmp_path / 'x.csv',
                        '--plot', tmp_path / 'x.png'], capsys)
    assert code == 0, err
    guard.check()


def _png_size(path):
    data = Path(path).read_bytes()
    assert data[:8] == b'\x89PNG\r\n\x1a\n'
    assert data[12:16] == b'IHDR'
    return struct.unpack('>II', data[16:24])


def test_plot_png_and_svg(mixed_bag, tmp_path, capsys):
    path, _ = mixed_bag
    png = tmp_path / 'angles.png'
    code, out, err = run([path, '--degrees', '--plot', png], capsys)
    assert code == 0, err
    assert out == ''
    # (10 + 2.5) x (5 topics * 2.5 + 1) inches at 100 dpi: one panel per orientation topic
    assert _png_size(png) == (1250, 1350)
    svg = tmp_path / 'angles.svg'
    code, _, err = run([path, '--to', 'quaternion', '--plot', svg], capsys)
    assert code == 0, err
    root = ElementTree.parse(svg).getroot()
    assert root.tag.endswith('svg')
    assert (root.get('width'), root.get('height')) == ('900pt', '972pt')  # 72 pt per inch
    code, _, err = run([path, '--plot', tmp_path / 'angles.jpg'], capsys)
    assert code == 2 and '.png or .svg' in err
    code, _, err = run([path, '--plot', tmp_path / 'missing' / 'angles.png'], capsys)
    assert code == 2 and 'no such folder' in err and 'Traceback' not in err


def test_bare_mcap_file(tmp_path, builder, samples, capsys):
    bag = write_bag(tmp_path / 'bare', 'mcap', {
        '/pose': ('geometry_msgs/msg/PoseStamped', [
            builder.t['geometry_msgs/msg/PoseStamped'](header=builder.header(i),
                                                       pose=builder.pose(samples[i]))
            for i in range(4)])})
    mcap = next(bag.glob('*.mcap'))
    code, out, err = run([mcap, '--degrees'], capsys)
    assert code == 0, err
    values = np.array([[float(r[k]) for k in ('roll_deg', 'pitch_deg', 'yaw_deg')]
                       for r in read_csv(out)])
    assert np.allclose(values, oracle_euler(samples[:4]), atol=1e-9)


def test_quaternion_stamped_and_pose_with_covariance(tmp_path, builder, samples, capsys):
    t = builder.t
    bag = write_bag(tmp_path / 'more', 'sqlite3', {
        '/q': ('geometry_msgs/msg/QuaternionStamped', [
            t['geometry_msgs/msg/QuaternionStamped'](header=builder.header(i),
                                                     quaternion=builder.quaternion(samples[i]))
            for i in range(3)]),
        '/amcl_pose': ('geometry_msgs/msg/PoseWithCovarianceStamped', [
            t['geometry_msgs/msg/PoseWithCovarianceStamped'](
                header=builder.header(i), pose=t['geometry_msgs/msg/PoseWithCovariance'](
                    pose=builder.pose(samples[3 + i]), covariance=np.zeros(36)))
            for i in range(3)])})
    code, out, _ = run([bag, '--degrees'], capsys)
    assert code == 0
    rows = read_csv(out)
    fields = {r['topic']: r['field'] for r in rows}
    assert fields == {'/q': 'quaternion', '/amcl_pose': 'pose.pose.orientation'}
    for topic, quaternions in (('/q', samples[:3]), ('/amcl_pose', samples[3:6])):
        values = np.array([[float(r[k]) for k in ('roll_deg', 'pitch_deg', 'yaw_deg')]
                           for r in rows if r['topic'] == topic])
        assert np.allclose(values, oracle_euler(quaternions), atol=1e-9)


def test_absent_topic_and_topic_without_orientation(mixed_bag, capsys):
    path, _ = mixed_bag
    code, out, err = run([path, '--topic', '/nope'], capsys)
    assert code == 2 and out == ''
    assert 'topic /nope is not in' in err and '/imu/data (sensor_msgs/msg/Imu)' in err
    code, out, err = run([path, '--topic', '/chatter'], capsys)
    assert code == 2 and out == ''
    assert 'topic /chatter (std_msgs/msg/String) has no orientation' in err


def test_bag_without_orientation_topics(tmp_path, builder, capsys):
    bag = write_bag(tmp_path / 'strings', 'mcap', {
        '/chatter': ('std_msgs/msg/String', [builder.string('x')])})
    code, _, err = run([bag], capsys)
    assert code == 2
    assert 'no topic in' in err and '/chatter (std_msgs/msg/String)' in err


def test_not_a_bag(tmp_path, capsys):
    empty_dir = tmp_path / 'empty'
    empty_dir.mkdir()
    text = tmp_path / 'notes.txt'
    text.write_text('hello\n')
    fake = tmp_path / 'fake.mcap'
    fake.write_bytes(b'this is not an mcap file at all' * 10)
    fake_db = tmp_path / 'fake.db3'
    fake_db.write_bytes(b'this is not sqlite either' * 40)
    for path, words in ((tmp_path / 'missing', 'no such file'),
                        (empty_dir, 'no metadata.yaml'),
                        (text, 'not a rosbag2 recording'),
                        (fake, 'cannot read the bag'),
                        (fake_db, 'cannot read the bag')):
        code, out, err = run([path], capsys)
        assert code == 2, (path, err)
        assert words in err, err
        assert out == '' and 'Traceback' not in err


def _long_imu_bag(path, storage, builder, count):
    q = _random_quaternions(count, seed=7)
    return write_bag(path, storage, {
        '/imu': ('sensor_msgs/msg/Imu', [builder.imu(i, q[i]) for i in range(count)])})


@pytest.mark.parametrize('storage', sorted(STORAGES))
def test_truncated_file(tmp_path, builder, storage, capsys):
    """Cut in half: what is readable before the cut is converted and written, exit 3."""
    bag = _long_imu_bag(tmp_path / 'long', storage, builder, 20000)
    code, intact, _ = run([bag], capsys)
    assert code == 0
    data_file = next(p for p in bag.iterdir() if p.suffix in ('.mcap', '.db3'))
    data = data_file.read_bytes()
    data_file.write_bytes(data[:len(data) // 2])
    out_bag = tmp_path / 'out'
    table = tmp_path / 'x.csv'
    code, _, err = run([bag, '--csv', table, '--write', out_bag], capsys)
    assert 'Traceback' not in err
    if storage == 'sqlite3':  # SQLite refuses to open a database cut in half: nothing written
        assert code == 2, err
        assert 'truncated or corrupt' in err and '.recover' in err
        assert list(tmp_path.iterdir()) == [bag]
        return
    assert code == 3, err
    assert ' is damaged' in err and 'Reading stopped there' in err
    rows = read_csv(table.read_text())
    expected = read_csv(intact)
    assert 0 < len(rows) < len(expected)
    assert rows == expected[:len(rows)]  # a complete prefix, every row whole
    if storage == 'mcap':
        assert 'mcap recover' in err and 'ros2 bag reindex' in err
    with AnyReader([out_bag]) as reader:  # the --write bag holds what was readable
        assert sum(c.msgcount for c in reader.connections if c.topic == '/imu') == len(rows)
    assert sorted(p.name for p in tmp_path.iterdir()) == ['long', 'out', 'x.csv']


def test_blocks_span_many_messages(tmp_path, builder, capsys, monkeypatch):
    monkeypatch.setattr(command, 'BLOCK_MESSAGES', 7)
    bag = _long_imu_bag(tmp_path / 'blocks', 'mcap', builder, 100)
    code, out, _ = run([bag, '--degrees'], capsys)
    assert code == 0
    values = np.array([[float(r[k]) for k in ('roll_deg', 'pitch_deg', 'yaw_deg')]
                       for r in read_csv(out)])
    assert np.allclose(values, oracle_euler(_random_quaternions(100, seed=7)), atol=1e-9)


def test_usage_errors(mixed_bag, capsys):
    path, _ = mixed_bag
    code, _, err = run([path, '--to', 'matrix', '--to-convention', 'rzyx'], capsys)
    assert code == 2 and 'applies only when the output representation is euler, not matrix' in err
    code, _, err = run([path, '--to-convention', 'xyzzy'], capsys)
    assert code == 2 and 'xyzzy' in err
    code, _, err = run([path, '--write', path.parent / 'w', '--outputs', 'pose'], capsys)
    assert code == 2 and 'accepted: quaternion, euler, rodrigues, rotation_vector' in err


def test_command_line_entry_point(mixed_bag):
    """``rot-convert bag`` dispatches to the bag tool; a bad bag is exit 2 with no traceback."""
    path, _ = mixed_bag
    env_python = sys.executable
    cwd = REPO / 'rot_convert'
    guard = InputGuard(path)
    done = subprocess.run([env_python, '-m', 'rot_convert.cli', 'bag', str(path), '--topic',
                           '/arm', '--degrees'], capture_output=True, text=True, timeout=120,
                          cwd=cwd, check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith('topic,receive_time_ns,stamp_ns,')
    assert done.stderr == ''  # not a terminal: no progress
    done = subprocess.run([env_python, '-m', 'rot_convert.cli', 'bag', str(path / 'nope')],
                          capture_output=True, text=True, timeout=120, cwd=cwd, check=False)
    assert done.returncode == 2
    assert done.stderr.startswith('rot-convert bag: ') and 'Traceback' not in done.stderr
    guard.check()


@pytest.mark.parametrize('storage', sorted(STORAGES))
def test_damaged_middle_of_file(tmp_path, builder, storage, capsys):
    bag = _long_imu_bag(tmp_path / 'damaged', storage, builder, 20000)
    code, intact, _ = run([bag], capsys)
    data_file = next(p for p in bag.iterdir() if p.suffix in ('.mcap', '.db3'))
    data = bytearray(data_file.read_bytes())
    middle = len(data) // 2
    data[middle:middle + 4000] = b'\xff' * 4000
    data_file.write_bytes(bytes(data))
    code, out, err = run([bag], capsys)
    assert 'Traceback' not in err
    if storage == 'mcap':  # what could be read before the damage is written, each row whole
        assert code == 3, err
        assert ' is damaged' in err and 'mcap recover' in err
        rows = read_csv(out)
        assert 0 < len(rows) < 20000
        assert rows == read_csv(intact)[:len(rows)]
    else:  # SQLite finds its database malformed on opening it
        assert code == 2, err
        assert 'truncated or corrupt' in err and out == ''


def test_csv_quotes_awkward_frame_ids(tmp_path, builder, capsys):
    frames = ['plain', 'with,comma', 'with "quotes"', 'new\nline', '']
    bag = write_bag(tmp_path / 'frames', 'mcap', {
        '/imu': ('sensor_msgs/msg/Imu', [
            builder.t['sensor_msgs/msg/Imu'](**{**builder.imu(i, [0.0, 0.0, 0.0, 1.0]).__dict__,
                                                'header': builder.header(i, frame)})
            for i, frame in enumerate(frames)])})
    code, out, _ = run([bag], capsys)
    assert code == 0
    rows = read_csv(out)
    assert [r['frame_id'] for r in rows] == frames
    assert [r['yaw_rad'] for r in rows] == ['0.0'] * len(frames)


def test_precision_option(mixed_bag, samples, capsys):
    path, _ = mixed_bag
    code, out, _ = run([path, '--topic', '/imu/data', '--degrees', '--precision', '3'], capsys)
    assert code == 0
    rows = read_csv(out)
    want = oracle_euler(samples[:20])
    for row, expected in zip(rows, want, strict=True):
        for name, value in zip(('roll_deg', 'pitch_deg', 'yaw_deg'), expected, strict=True):
            assert len(row[name].split('.')[1]) == 3
            assert abs(float(row[name]) - value) <= 0.0005 + 1e-9
    code, out, _ = run([path, '--topic', '/imu/data', '--json', '--precision', '2'], capsys)
    record = json.loads(out.splitlines()[0])
    assert record['roll_rad'] == round(record['roll_rad'], 2)
    with pytest.raises(SystemExit):
        command.main([str(path), '--precision', '18'])


def _spin_bag(path, builder, frames=None, count=3601):
    """Imu bag of ten turns about z at one-degree steps (frames: per message, default 'imu')."""
    messages = []
    for i in range(count):
        half = math.radians(i) / 2.0
        msg = builder.imu(i, [0.0, 0.0, math.sin(half), math.cos(half)])
        if frames is not None:
            msg.header.frame_id = frames[i]
        messages.append(msg)
    return write_bag(path, 'mcap', {'/imu': ('sensor_msgs/msg/Imu', messages)})


def test_continuous_yaw_over_ten_turns_and_across_blocks(tmp_path, builder, capsys,
                                                         monkeypatch):
    monkeypatch.setattr(command, 'BLOCK_MESSAGES', 500)  # continuity must cross blocks
    bag = _spin_bag(tmp_path / 'spin', builder)
    code, out, err = run([bag, '--degrees', '--continuous'], capsys)
    assert code == 0, err
    rows = read_csv(out)
    yaw = np.array([float(r['yaw_deg']) for r in rows])
    assert np.allclose(yaw, np.arange(3601.0), atol=1e-9)
    for row, i in zip(rows[::97], range(0, 3601, 97), strict=True):  # same rotation as oracle
        got = [float(row[k]) for k in ('roll_deg', 'pitch_deg', 'yaw_deg')]
        same_rotation_euler(got, [0.0, 0.0, float(i)], 'xyz')
    code, out, _ = run([bag, '--degrees'], capsys)  # without: the principal range
    plain = np.array([float(r['yaw_deg']) for r in read_csv(out)])
    assert plain.max() <= 180.0 and plain.min() > -180.0


def test_continuous_restarts_on_frame_change(tmp_path, builder, capsys):
    frames = ['imu_a'] * 400 + ['imu_b'] * 400
    bag = _spin_bag(tmp_path / 'two_frames', builder, frames=frames, count=800)
    code, out, _ = run([bag, '--degrees', '--continuous'], capsys)
    assert code == 0
    yaw = np.array([float(r['yaw_deg']) for r in read_csv(out)])
    assert np.allclose(yaw[:400], np.arange(400.0), atol=1e-9)
    # Message 400 is at 400 degrees = 40 degrees: the new frame starts afresh there.
    assert np.allclose(yaw[400:], np.arange(400.0, 800.0) - 360.0, atol=1e-9)


def test_continuous_write_and_plot(tmp_path, builder, capsys):
    bag = _spin_bag(tmp_path / 'spin', builder, count=721)
    out_bag = tmp_path / 'out'
    png = tmp_path / 'spin.png'
    code, _, err = run([bag, '--degrees', '--continuous', '--write', out_bag, '--plot', png],
                       capsys)
    assert code == 0, err
    assert _png_size(png) == (1250, 350)  # one topic
    with AnyReader([out_bag]) as reader:
        def series(topic):
            return [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages(
                [c for c in reader.connections if c.topic == topic])]
        yaw = np.array([m.vector.z for m in series('/imu/euler')])
        rotvec = np.array([m.vector.z for m in series('/imu/rotation_vector')])
        w = np.array([m.quaternion.w for m in series('/imu/quaternion')])
    assert np.allclose(yaw, np.arange(721.0), atol=1e-9)
    assert np.allclose(rotvec, np.arange(721.0), atol=1e-9)
    assert np.allclose(w, np.cos(np.radians(np.arange(721.0)) / 2), atol=1e-12)  # no flips


def test_demo_recording(tmp_path, capsys):
    """The README's demo bag: the tool gives back the angles it was made from (oracle: scipy)."""
    from rot_convert.bag import demo

    bag = demo.write_demo(tmp_path / 'demo', 'sqlite3')
    code, out, err = run([bag, '--degrees', '--continuous', '--topic', '/imu/data'], capsys)
    assert code == 0, err
    rows = read_csv(out)
    assert [r['stamp_ns'] for r in rows[:2]] == ['1700000000000000000', '1700000000010000000']
    times = np.arange(len(rows)) / 100.0  # 100 Hz, as the stamps say
    got = np.array([[float(r[k]) for k in ('roll_deg', 'pitch_deg', 'yaw_deg')] for r in rows])
    want = demo.imu_angles(times)
    oracle = oracles.matrix_of('euler', want, 'sxyz', degrees=True)
    assert np.allclose(oracles.matrix_of('euler', got, 'sxyz', degrees=True), oracle, atol=1e-9)
    locked = [r['gimbal_lock'] == 'true' for r in rows]
    assert [round(t, 2) for t, lock in zip(times, locked, strict=True) if lock] == [10.0, 30.0]
    away = ~np.isin(np.round(times, 2), [10.0, 30.0])
    assert np.allclose(got[away], want[away], atol=1e-6)  # smooth: the angles it was made from


def test_progress_only_when_enabled(monkeypatch):
    monkeypatch.setattr(command, 'PROGRESS_PERIOD', 0.0)
    shown = io.StringIO()
    progress = command._Progress(1000, shown, enabled=True)
    progress.update(250)
    progress.finish()
    text = shown.getvalue()
    assert text.startswith('\rrot-convert bag:  25.0% 250/1000 messages, ')
    assert 'msg/s' in text and text.endswith('\n')
    silent = io.StringIO()
    progress = command._Progress(1000, silent, enabled=False)
    progress.update(250)
    progress.finish()
    assert silent.getvalue() == ''


def test_imports_neither_rclpy_nor_matplotlib_without_plot(mixed_bag, tmp_path):
    path, _ = mixed_bag
    guard = InputGuard(path)
    code = ('import sys\n'
            'from rot_convert.bag import command\n'
            f'assert command.main([{str(path)!r}, "--csv", {str(tmp_path / "x.csv")!r}]) == 0\n'
            'print(sorted(m for m in ("rclpy", "matplotlib") if m in sys.modules))\n')
    done = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                          timeout=120, cwd=REPO / 'rot_convert', check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == '[]'
    guard.check()


def test_written_mcap_passes_the_mcap_projects_reader(tmp_path, builder, samples, capsys):
    """The MCAP library rosbag2 uses (here its Python twin) reads --write's file, CRCs checked."""
    make_reader = pytest.importorskip('mcap.reader').make_reader  # no rosdep key: skips if absent
    import yaml

    path = write_bag(tmp_path / 'in', 'mcap', _mixed_topics(builder, samples))
    out_bag = tmp_path / 'converted'
    code, _, err = run([path, '--write', out_bag], capsys)
    assert code == 0, err
    metadata = yaml.safe_load((out_bag / 'metadata.yaml').read_text())
    info = metadata['rosbag2_bagfile_information']
    assert info['version'] == 9 and info['storage_identifier'] == 'mcap'
    (data_file,) = info['relative_file_paths']
    with open(out_bag / data_file, 'rb') as stream:
        reader = make_reader(stream, validate_crcs=True)
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        channels = {c.topic: c for c in summary.channels.values()}
        schemas = {s.id: s for s in summary.schemas.values()}
        count = sum(1 for _ in reader.iter_messages())
    assert count == summary.statistics.message_count == info['message_count']
    euler = channels['/imu/data/euler']
    assert euler.message_encoding == 'cdr'
    assert schemas[euler.schema_id].name == 'geometry_msgs/msg/Vector3Stamped'
    assert schemas[euler.schema_id].encoding == 'ros2msg'
    assert b'Vector3 vector' in schemas[euler.schema_id].data
    by_topic = {t['topic_metadata']['name']: t['message_count']
                for t in info['topics_with_message_count']}
    assert by_topic['/imu/data/euler'] == 20 and by_topic['/chatter'] == 3
