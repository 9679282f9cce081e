"""
`rot-convert echo TOPIC` against real publisher processes (issue #14).

Each test starts one publisher process (this file run as a script: ``python test_echo.py SPEC``)
that publishes on arbitrary topic names, then runs several echo processes side by side, with the
shared process harness (rot_convert.testing.processes). Values are checked against scipy's
Rotation (rot_convert.testing.oracles), computed here from the quaternions the publisher was
told to send. Every wait is bounded.
"""

import itertools
import json
import math
import os
import signal
import sys
import time

import numpy as np
import pytest

from rot_convert.commands import echo
from rot_convert.testing import oracles, processes, samples

pytestmark = pytest.mark.ros

#: Seconds an echo process may take for a --once / --count run (start-up, discovery, a message).
RUN_TIMEOUT = 30.0
#: Stamps of published messages: sec = STAMP_SEC + topic index, nanosec fixed.
STAMP_SEC = 1700000000
STAMP_NANOSEC = 123456789

_RNG = np.random.default_rng(14)


def _random_quaternions(n):
    """Return n seeded random unit quaternions (x, y, z, w), both signs of w, away from lock."""
    found = []
    while len(found) < n:
        q = samples.random_quaternions(1, _RNG)[0] * _RNG.choice([-1.0, 1.0])
        if abs(abs(oracle_euler_degrees(q)[1]) - 90.0) > 5.0:
            found.append([float(v) for v in q])
    return found


def echo_command(*args):
    """Argv of ``rot-convert echo ARGS...`` from the source tree."""
    return processes.module_command('rot_convert.cli', 'echo', *args)


def publisher_command(topics, rate=20.0):
    """Argv of this file as a publisher of ``topics`` (list of dicts, see :func:`publish`)."""
    spec = {'topics': topics, 'rate': rate}
    return [sys.executable, os.path.abspath(__file__), json.dumps(spec)]


def start_publisher(start_process, topics, rate=20.0):
    """Start a publisher process and wait until its publishers exist (and latched ones sent)."""
    child = start_process(publisher_command(topics, rate))
    assert child.wait_output('READY', RUN_TIMEOUT), child.output()
    return child


def finish(child, timeout=RUN_TIMEOUT):
    """Wait for an echo process; return (exit code, stdout lines, stderr-style lines)."""
    code = child.wait(timeout)
    text = child.output()
    lines = text.splitlines()
    ours = [line for line in lines if not line.startswith(echo.PROG + ':')]
    notes = [line for line in lines if line.startswith(echo.PROG + ':')]
    assert 'Traceback' not in text, text
    return code, ours, notes


def oracle_euler_degrees(q):
    """Return sxyz (roll, pitch, yaw) in degrees of quaternion (x, y, z, w), by scipy."""
    return oracles.values_of('euler', oracles.rotation_of('quaternion', q), 'sxyz', degrees=True)


def stamp_text(index):
    return f'{STAMP_SEC + index}.{STAMP_NANOSEC:09d}'


# -- Every orientation-carrying type, values against scipy -------------------------------------

TYPE_CASES = [
    # topic, type, field paths as echo prints them, quaternions, QoS
    ('/arbitrary/ns/pose_x', 'geometry_msgs/msg/PoseStamped', ['pose.orientation'], 1, {}),
    ('/drv7/imu_raw', 'sensor_msgs/msg/Imu', ['orientation'], 1, {'best_effort': True}),
    ('/odom_wheels', 'nav_msgs/msg/Odometry', ['pose.pose.orientation'], 1, {}),
    ('/amcl_like_pose', 'geometry_msgs/msg/PoseWithCovarianceStamped',
     ['pose.pose.orientation'], 1, {}),
    ('/cloud/poses', 'geometry_msgs/msg/PoseArray',
     ['poses[0].orientation', 'poses[1].orientation', 'poses[2].orientation'], 3, {}),
    ('/tf_like/one', 'geometry_msgs/msg/TransformStamped', ['transform.rotation'], 1, {}),
    ('/latched/heading', 'geometry_msgs/msg/QuaternionStamped', ['quaternion'], 1,
     {'latched': True}),
]


def _type_topics():
    topics = []
    for index, (topic, type_name, _, count, qos) in enumerate(TYPE_CASES):
        topics.append({'topic': topic, 'type': type_name, 'index': index,
                       'quaternions': _random_quaternions(count), **qos})
    return topics


def test_every_type_against_scipy(start_process):
    topics = _type_topics()
    start_publisher(start_process, topics)
    # The latched QuaternionStamped was published once, before any echo started.
    time.sleep(0.5)
    runs = [start_process(echo_command(t['topic'], '--once', '--json', '--degrees'))
            for t in topics]
    array_text = start_process(echo_command('/cloud/poses', '--once', '--degrees'))
    for spec, case, child in zip(topics, TYPE_CASES, runs, strict=True):
        code, lines, notes = finish(child)
        topic, type_name, fields = case[0], case[1], case[2]
        assert code == 0, f'{topic}: exit {code}\n{child.output()}'
        assert len(lines) == 1, f'{topic}: {lines}'
        record = json.loads(lines[0])
        assert record['topic'] == topic
        assert record['frame_id'] == f'frame_{spec["index"]}'
        assert record['stamp'] == pytest.approx(STAMP_SEC + spec['index'] + STAMP_NANOSEC * 1e-9,
                                                abs=1e-6)
        assert (record['to'], record['to_convention'], record['degrees']) == (
            'euler', 'sxyz', True)
        assert [o['field'] for o in record['orientations']] == fields
        for q, item in zip(spec['quaternions'], record['orientations'], strict=True):
            np.testing.assert_allclose(item['values'], oracle_euler_degrees(q), rtol=0,
                                       atol=1e-9, err_msg=topic)
            assert item['gimbal_lock'] is False
        assert type_name in notes[0]
        if spec.get('best_effort'):
            assert 'best effort' in notes[0], notes
        elif spec.get('latched'):
            assert 'reliable, transient local' in notes[0], notes
        else:
            assert 'reliable, volatile' in notes[0], notes

    code, lines, _ = finish(array_text)
    assert code == 0
    poses = next(t for t in topics if t['topic'] == '/cloud/poses')
    assert len(lines) == 3, lines
    for i, (line, q) in enumerate(zip(lines, poses['quaternions'], strict=True)):
        stamp, frame_id, field, *values = line.split()
        assert (stamp, frame_id, field) == (stamp_text(poses['index']),
                                            f'frame_{poses["index"]}', f'poses[{i}].orientation')
        np.testing.assert_allclose([float(v) for v in values], oracle_euler_degrees(q),
                                   rtol=0, atol=1e-6)


# -- Text output, reasons, options, errors -------------------------------------------------------

LOCK_Q = [0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5)]      # pitch +90 degrees: gimbal lock (sxyz)
ODOM_Q = [0.1, -0.2, 0.3, -0.9]                          # not unit, w < 0: echo normalises
VECTOR_DEG = [10.0, -20.0, 30.0]                         # sxyz degrees on a Vector3Stamped


def _text_topics():
    return [
        {'topic': '/t/locked', 'type': 'geometry_msgs/msg/PoseStamped', 'index': 0,
         'quaternions': [LOCK_Q]},
        {'topic': '/t/imu_no_orientation', 'type': 'sensor_msgs/msg/Imu', 'index': 1,
         'quaternions': [[0.0, 0.0, 0.0, 1.0]], 'no_orientation': True, 'best_effort': True},
        {'topic': '/t/nan', 'type': 'geometry_msgs/msg/QuaternionStamped', 'index': 2,
         'quaternions': [[math.nan, 0.0, 0.0, 1.0]]},
        {'topic': '/t/odom', 'type': 'nav_msgs/msg/Odometry', 'index': 3,
         'quaternions': [ODOM_Q]},
        {'topic': '/t/angles', 'type': 'geometry_msgs/msg/Vector3Stamped', 'index': 4,
         'vector': VECTOR_DEG},
        {'topic': '/t/chatter', 'type': 'std_msgs/msg/String', 'index': 5},
        {'topic': '/t/no_poses', 'type': 'geometry_msgs/msg/PoseArray', 'index': 6,
         'quaternions': []},
    ]


def test_text_lines_reasons_and_errors(start_process, tmp_path):
    start_publisher(start_process, _text_topics())
    # As if the workspace that builds nav_msgs were not sourced: a nav_msgs that fails to import.
    (tmp_path / 'nav_msgs').mkdir()
    (tmp_path / 'nav_msgs' / '__init__.py').write_text(
        "raise ImportError('nav_msgs is not built in this test')\n")
    unsourced = start_process([
        sys.executable, '-c',
        f'import sys; sys.path.insert(0, {str(tmp_path)!r}); from rot_convert.cli import main; '
        "sys.exit(main(['echo', '/t/odom', '--timeout', '10']))"])
    runs = {
        'locked': ('/t/locked', '--once', '--degrees'),
        'imu': ('/t/imu_no_orientation', '--once'),
        'nan': ('/t/nan', '--once', '--json'),
        'odom_q': ('/t/odom', '--once', '--to', 'quaternion', '--precision', '9',
                   '--field', 'pose.pose.orientation'),
        'odom_rzyx': ('/t/odom', '--once', '--to-convention', 'rzyx'),
        'vector': ('/t/angles', '--once', '--from', 'euler', '--degrees', '--to',
                   'rotation_vector'),
        'vector_no_from': ('/t/angles', '--timeout', '10'),
        'string': ('/t/chatter', '--timeout', '10'),
        'bad_field': ('/t/odom', '--field', 'pose.orientation', '--timeout', '10'),
        'no_poses': ('/t/no_poses', '--once'),
        'absent': ('/t/not_there', '--timeout', '4'),  # time to discover the others
    }
    children = {name: start_process(echo_command(*args)) for name, args in runs.items()}
    results = {name: finish(child) for name, child in children.items()}

    code, lines, _ = results['locked']
    assert code == 0 and len(lines) == 1, results['locked']
    assert lines[0].startswith(f'{stamp_text(0)} frame_0 pose.orientation ')
    assert lines[0].endswith('GIMBAL-LOCK')
    assert float(lines[0].split()[4]) == pytest.approx(90.0, abs=1e-6)

    code, lines, _ = results['imu']
    assert code == 0 and lines == [
        f'{stamp_text(1)} frame_1 orientation '
        '-- no orientation (orientation_covariance[0] = -1, REP 145)'], results['imu']

    code, lines, _ = results['no_poses']
    assert code == 0 and lines == [
        f'{stamp_text(6)} frame_6 poses[].orientation -- empty in this message'], lines

    code, lines, _ = results['nan']
    assert code == 0
    item = json.loads(lines[0])['orientations'][0]
    assert item['values'] is None and 'non-finite' in item['problem']

    code, lines, _ = results['odom_q']
    assert code == 0 and len(lines) == 1, results['odom_q']
    expected = oracles.rotation_of('quaternion', ODOM_Q).as_quat(canonical=True)
    np.testing.assert_allclose([float(v) for v in lines[0].split()[3:]], expected, atol=2e-9)

    code, lines, _ = results['odom_rzyx']
    assert code == 0
    expected = oracles.values_of('euler', oracles.rotation_of('quaternion', ODOM_Q), 'rzyx')
    np.testing.assert_allclose([float(v) for v in lines[0].split()[3:]], expected, atol=2e-6)

    code, lines, _ = results['vector']
    assert code == 0 and lines[0].startswith(f'{stamp_text(4)} frame_4 vector ')
    expected = oracles.values_of(
        'rotation_vector', oracles.rotation_of('euler', VECTOR_DEG, 'sxyz', degrees=True),
        degrees=True)
    np.testing.assert_allclose([float(v) for v in lines[0].split()[3:]], expected, atol=2e-6)

    code, _, notes = results['vector_no_from']
    assert code == 2 and '--from euler|rodrigues|rotation_vector' in notes[-1], notes
    code, _, notes = results['string']
    assert code == 2, results['string']
    assert 'std_msgs/msg/String, which has no orientation' in notes[-1]
    code, _, notes = results['bad_field']
    assert code == 2 and "no field 'pose.orientation'" in notes[-1]
    assert 'pose.pose.orientation' in notes[-1]
    code, _, notes = finish(unsourced)
    assert code == 2, unsourced.output()
    assert 'nav_msgs/msg/Odometry, whose message package cannot be imported' in notes[-1]
    assert "source the workspace that builds 'nav_msgs'" in notes[-1]
    code, lines, notes = results['absent']
    assert code == 2
    assert 'topic /t/not_there did not appear within 4 s' in notes[-1]
    listed = '\n'.join(lines)  # the topic list follows the message, one topic per line
    for topic in ('/t/locked', '/t/odom', '/t/nan', '/t/imu_no_orientation'):
        assert topic in listed, (topic, listed)
    assert '/t/chatter' not in listed


def test_absent_topic_exits_2_within_the_timeout_plus_a_second(start_process):
    # The fixed cost (interpreter, rclpy, the first graph query) is measured with --timeout 0.
    elapsed = {}
    for timeout in (0.0, 3.0):
        start = time.monotonic()
        child = start_process(echo_command('/nobody/publishes/this', '--timeout', str(timeout)))
        code, _, notes = finish(child)
        elapsed[timeout] = time.monotonic() - start
        assert code == 2 and 'did not appear' in notes[-1], child.output()
    assert 3.0 <= elapsed[3.0] <= elapsed[0.0] + 3.0 + 1.0, elapsed


def test_executor_is_chosen_as_for_the_node(start_process, capsys, monkeypatch):
    # ROT_CONVERT_EXECUTOR, read by rot_convert.ros.executors for the node and echo alike:
    # case and spaces do not matter ('single' once meant the EventsExecutor for echo), and an
    # unknown name is refused with exit 2 before anything touches ROS.
    start_publisher(start_process, [
        {'topic': '/executor/pose', 'type': 'geometry_msgs/msg/PoseStamped', 'index': 0,
         'quaternions': [[0.0, 0.0, 0.0, 1.0]]}])
    for name in (' Single ', 'events'):
        child = start_process(echo_command('/executor/pose', '--count', '2'),
                              env=processes.process_env(ROT_CONVERT_EXECUTOR=name))
        code, lines, _ = finish(child)
        assert code == 0 and len(lines) == 2, (name, child.output())
    monkeypatch.setenv('ROT_CONVERT_EXECUTOR', 'nope')
    assert echo.main(['/executor/pose']) == 2
    assert "unknown executor 'nope'" in capsys.readouterr().err


# -- Signals, --count at 1 kHz, --rate -----------------------------------------------------------

def test_signals_stop_with_exit_0(start_process):
    start_publisher(start_process, [
        {'topic': '/sig/pose', 'type': 'geometry_msgs/msg/PoseStamped', 'index': 0,
         'quaternions': [[0.0, 0.0, 0.0, 1.0]]}])
    plans = {
        'sigint': [signal.SIGINT],
        'sigterm': [signal.SIGTERM],
        'sigint_twice': [signal.SIGINT, signal.SIGINT],
        'sigint_sigterm_sigint': [signal.SIGINT, signal.SIGTERM, signal.SIGINT],
    }
    children = {name: start_process(echo_command('/sig/pose')) for name in plans}
    waiting = start_process(echo_command('/sig/absent', '--timeout', '60'))  # still waiting
    for name, child in children.items():
        assert child.wait_output('pose.orientation', RUN_TIMEOUT), (name, child.output())
    time.sleep(1.0)  # rclpy imported and waiting on the graph
    for name, child in [*children.items(), ('while_waiting', waiting)]:
        sigs = plans.get(name, [signal.SIGINT])
        for sig in sigs:
            child.proc.send_signal(sig)
            time.sleep(0.02)
    for name, child in [*children.items(), ('while_waiting', waiting)]:
        code = child.wait(10.0)
        assert code == 0, (name, code, child.output())
        assert 'Traceback' not in child.output(), (name, child.output())


def test_count_5_against_1_khz_and_rate(start_process):
    start_publisher(start_process, [
        {'topic': '/fast/imu', 'type': 'sensor_msgs/msg/Imu', 'index': 0, 'stamp_now': True,
         'quaternions': [[0.0, 0.0, 0.0, 1.0]], 'best_effort': True}], rate=1000.0)
    count = start_process(echo_command('/fast/imu', '--count', '5', '--json'))
    rated = start_process(echo_command('/fast/imu', '--count', '6', '--rate', '10'))
    code, lines, _ = finish(count)
    assert code == 0 and len(lines) == 5, count.output()
    assert [len(json.loads(line)['orientations']) for line in lines] == [1] * 5
    code, lines, _ = finish(rated)
    assert code == 0 and len(lines) == 6, rated.output()
    # The publisher stamps each message with its wall-clock time: 6 lines at most 10 per second
    # span at least 0.5 s of receive time (less the stamps' jitter).
    stamps = [float(line.split()[0]) for line in lines]
    assert stamps[-1] - stamps[0] >= 0.4, stamps


# -- --continuous --------------------------------------------------------------------------------

YAW_STEP = 25.0     # degrees per message: every run of one frame_id crosses +-180 at least once
FRAME_EVERY = 20    # messages per frame_id before the publisher switches to the other one


def test_continuous_yaw_past_180_one_series_per_frame(start_process):
    start_publisher(start_process, [
        {'topic': '/spin/pose', 'type': 'geometry_msgs/msg/PoseStamped', 'index': 0,
         'quaternions': [[0.0, 0.0, 0.0, 1.0]], 'spin': [10.0, 20.0, YAW_STEP],
         'frame_every': FRAME_EVERY}], rate=50.0)
    child = start_process(echo_command('/spin/pose', '--continuous', '--degrees', '--json',
                                       '--count', str(3 * FRAME_EVERY)))
    # At 6 lines per second of 50 messages (25 degrees each), about 208 degrees pass between two
    # printed lines: continuous only if the skipped messages went through the state too.
    rated = start_process(echo_command('/spin/pose', '--continuous', '--degrees', '--json',
                                       '--count', '12', '--rate', '6'))
    code, lines, _ = finish(child)
    assert code == 0 and len(lines) == 3 * FRAME_EVERY, child.output()
    previous = None
    last = {}  # frame_id -> (message number, values) of that series' previous line
    fresh = returns = crossings = 0
    for line in lines:
        record = json.loads(line)
        assert record['continuous'] is True
        i = round(record['stamp']) - STAMP_SEC  # the publisher's message number
        values = np.array(record['orientations'][0]['values'])
        oracle = oracles.rotation_of('euler', [10.0, 20.0, YAW_STEP * i], 'sxyz', degrees=True)
        # The same rotation as the oracle's, compared as matrices (angles may leave +-180).
        np.testing.assert_allclose(
            oracles.matrix_of('euler', values, 'sxyz', degrees=True), oracle.as_matrix(),
            atol=1e-12)
        frame_id = record['frame_id']
        if frame_id not in last:
            fresh += 1
            # A new series (a frame not seen before): the principal values.
            np.testing.assert_allclose(
                values, oracles.values_of('euler', oracle, 'sxyz', degrees=True), atol=1e-9)
        elif previous[0] != frame_id:
            # The frame's series again, after the other frame's run: it continues from its own
            # previous output, to the nearest turn (500 degrees later: 140 degrees further).
            j, before = last[frame_id]
            returns += 1
            step = (YAW_STEP * (i - j) + 180.0) % 360.0 - 180.0
            np.testing.assert_allclose(values - before, [0.0, 0.0, step], atol=1e-9)
        else:
            j, before = last[frame_id]
            assert 0 < i - j < 180 / YAW_STEP, (i, j)  # nothing lost that makes it ambiguous
            np.testing.assert_allclose(values - before, [0.0, 0.0, YAW_STEP * (i - j)],
                                       atol=1e-9)
            crossings += abs(values[2]) > 180.0 >= abs(before[2])
        previous = (frame_id, i, values)
        last[frame_id] = (i, values)
    assert fresh == 2 and returns >= 1 and crossings >= 1, (fresh, returns, crossings)

    code, lines, _ = finish(rated)
    assert code == 0 and len(lines) == 12, rated.output()
    printed = [(round(r['stamp']) - STAMP_SEC, np.array(r['orientations'][0]['values']))
               for r in map(json.loads, lines)]
    wide = 0
    for (j, before), (i, values) in itertools.pairwise(printed):
        if i // FRAME_EVERY == j // FRAME_EVERY:  # one frame_id run, no restart between
            np.testing.assert_allclose(values - before, [0.0, 0.0, YAW_STEP * (i - j)],
                                       atol=1e-9)
            wide += YAW_STEP * (i - j) > 180.0
    assert wide >= 1, [i for i, _ in printed]


# -- Without ROS: options and formatting ---------------------------------------------------------

def test_field_selection():
    paths = ('pose.orientation', 'poses[].orientation')
    assert echo.select_paths(paths, None) == (paths, None)
    assert echo.select_paths(paths, 'poses[].orientation') == (('poses[].orientation',), None)
    assert echo.select_paths(paths, 'poses.orientation') == (('poses[].orientation',), None)
    assert echo.select_paths(paths, 'poses[3].orientation') == (
        ('poses[].orientation',), 'poses[3].orientation')
    with pytest.raises(echo.EchoError, match='fields: pose.orientation, poses'):
        echo.select_paths(paths, 'orientation')


def test_text_format_has_no_negative_zero_and_marks_reasons():
    args = echo._parser().parse_args(['/x', '--precision', '3'])
    formatter = echo.Formatter(args, '/x')
    rows = formatter.convert_items([('a', (0.0, 0.0, 0.0, 1.0), None, None),
                                    ('b', (0.0, 0.0, 0.0, 0.0), 'zero quaternion', None)],
                                   'quaternion')
    assert formatter.text((5_000_000_001, ''), rows) == (
        "5.000000001 '' a 0.000 0.000 0.000\n5.000000001 '' b -- zero quaternion\n")


def test_option_errors_exit_2_before_ros(capsys):
    assert echo.main(['/x', '--to', 'quaternion', '--to-convention', 'rzyx']) == 2
    assert ('to_convention (--to-convention) applies only when the output representation is '
            'euler, not quaternion') in capsys.readouterr().err
    assert echo.main(['/x', '--to-convention', 'nope']) == 2
    assert 'sxyz' in capsys.readouterr().err  # the accepted spellings are listed
    with pytest.raises(SystemExit) as exit_info:
        echo.main(['/x', '--count', '0'])
    assert exit_info.value.code == 2


# -- The publisher process ---------------------------------------------------------------------

def _set(q_msg, q):
    q_msg.x, q_msg.y, q_msg.z, q_msg.w = (float(v) for v in q)


def build_message(spec):
    """Build the message a topic spec describes, filling each type's fields by hand."""
    from geometry_msgs.msg import (
        Pose,
        PoseArray,
        PoseStamped,
        PoseWithCovarianceStamped,
        QuaternionStamped,
        TransformStamped,
        Vector3Stamped,
    )
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import Imu
    from std_msgs.msg import String

    kind = spec['type']
    qs = spec.get('quaternions', [])
    if kind == 'std_msgs/msg/String':
        return String(data='no orientation here')
    msg = {'geometry_msgs/msg/PoseStamped': PoseStamped,
           'sensor_msgs/msg/Imu': Imu,
           'nav_msgs/msg/Odometry': Odometry,
           'geometry_msgs/msg/PoseWithCovarianceStamped': PoseWithCovarianceStamped,
           'geometry_msgs/msg/PoseArray': PoseArray,
           'geometry_msgs/msg/TransformStamped': TransformStamped,
           'geometry_msgs/msg/QuaternionStamped': QuaternionStamped,
           'geometry_msgs/msg/Vector3Stamped': Vector3Stamped}[kind]()
    msg.header.stamp.sec = STAMP_SEC + spec['index']
    msg.header.stamp.nanosec = STAMP_NANOSEC
    msg.header.frame_id = f'frame_{spec["index"]}'
    if isinstance(msg, PoseStamped):
        _set(msg.pose.orientation, qs[0])
    elif isinstance(msg, Imu):
        _set(msg.orientation, qs[0])
        if spec.get('no_orientation'):
            msg.orientation_covariance[0] = -1.0
    elif isinstance(msg, (Odometry, PoseWithCovarianceStamped)):
        _set(msg.pose.pose.orientation, qs[0])
    elif isinstance(msg, PoseArray):
        msg.poses = [Pose() for _ in qs]
        for pose, q in zip(msg.poses, qs, strict=True):
            _set(pose.orientation, q)
    elif isinstance(msg, TransformStamped):
        _set(msg.transform.rotation, qs[0])
    elif isinstance(msg, QuaternionStamped):
        _set(msg.quaternion, qs[0])
    else:
        msg.vector.x, msg.vector.y, msg.vector.z = (float(v) for v in spec['vector'])
    return msg


def publish(spec):
    """
    Publish each topic of ``spec['topics']`` at ``spec['rate']`` Hz until killed.

    A topic dict has: topic, type, index (stamp and frame), quaternions or vector, and the
    options best_effort, latched (transient local, published once before READY), stamp_now
    (each message stamped with the wall clock), no_orientation (Imu covariance[0] = -1), spin
    (sxyz roll, pitch, yaw step in degrees: message i has yaw i * step and stamp.sec
    STAMP_SEC + i) with frame_every (frame_id toggles between spin_a and spin_b).
    """
    import rclpy
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    rclpy.init()
    node = rclpy.create_node(f'echo_test_publisher_{os.getpid()}')
    live = []
    for topic in spec['topics']:
        msg = build_message(topic)
        qos = QoSProfile(depth=10)
        if topic.get('best_effort'):
            qos.reliability = ReliabilityPolicy.BEST_EFFORT
        if topic.get('latched'):
            qos.depth = 1
            qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
        publisher = node.create_publisher(type(msg), topic['topic'], qos)
        if topic.get('latched'):
            publisher.publish(msg)
        else:
            live.append((publisher, msg, topic))
    print('READY', flush=True)
    period = 1.0 / spec['rate']
    start = time.perf_counter()
    i = 0
    while True:
        i += 1
        delay = start + i * period - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        for publisher, msg, topic in live:
            if topic.get('stamp_now'):
                msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(time.time_ns(), 10**9)
            if 'spin' in topic:
                roll, pitch, step = topic['spin']
                q = oracles.values_of('quaternion', oracles.rotation_of(
                    'euler', [roll, pitch, step * i], 'sxyz', degrees=True))
                _set(msg.pose.orientation, q)
                msg.header.stamp.sec = STAMP_SEC + i
                msg.header.frame_id = ('spin_a', 'spin_b')[(i // topic['frame_every']) % 2]
            publisher.publish(msg)


if __name__ == '__main__':
    publish(json.loads(sys.argv[1]))


@pytest.mark.parametrize('options, vector, expected', [
    # Issue 24: a REP 103 Euler vector in radians printed in degrees; hand-derived yaw 90.
    (['--from', 'euler', '--output-degrees'], (0.0, 0.0, math.pi / 2), [0.0, 0.0, 90.0]),
    (['--from', 'euler', '--input-degrees'], (0.0, 0.0, 90.0), [0.0, 0.0, math.pi / 2]),
    (['--from', 'euler', '--degrees'], (0.0, 0.0, 90.0), [0.0, 0.0, 90.0]),  # both, as before
    (['--from', 'rotation_vector', '--output-degrees', '--to', 'axis_angle'],
     (0.0, 0.0, math.pi / 2), [0.0, 0.0, 1.0, 90.0]),
])
def test_input_and_output_units_are_separate(options, vector, expected):
    args = echo._parser().parse_args(['/x', *options])
    echo._check_options(args)
    formatter = echo.Formatter(args, '/x')
    [(_, values, problem, _)] = formatter.convert_items([('', vector, None, None)], args.from_repr)
    assert problem is None and values == pytest.approx(expected, abs=1e-12)


def test_input_degrees_needs_a_vector_with_angles(capsys):
    assert echo.main(['/x', '--input-degrees']) == 2
    assert '--input-degrees applies only with --from euler' in capsys.readouterr().err
    assert echo.main(['/x', '--from', 'rodrigues', '--input-degrees']) == 2
