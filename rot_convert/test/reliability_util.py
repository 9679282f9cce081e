"""
Helpers shared by the reliability tests: validity checks for results and bounded waiting.

No test logic of its own; the checks raise AssertionError with a message naming what is wrong.
"""

import math
import os

import numpy as np

#: Relative slack allowed on the closed upper bounds of norms (pi, 1) and on unit lengths.
NORM_SLACK = 1e-12
UNIT_TOL = 1e-9


def _flat(values):
    return [float(v) for v in values]


def check_quaternion(q, what='quaternion'):
    """Unit quaternion (x, y, z, w) with w >= 0, all finite."""
    q = _flat(q)
    assert len(q) == 4, '%s: %d values' % (what, len(q))
    assert all(math.isfinite(v) for v in q), '%s not finite: %r' % (what, q)
    n = math.sqrt(sum(v * v for v in q))
    assert abs(n - 1.0) < UNIT_TOL, '%s not unit (norm %r): %r' % (what, n, q)
    assert q[3] >= 0.0, '%s not canonical (w < 0): %r' % (what, q)


def check_matrix(m):
    m = np.asarray(_flat(m)).reshape(3, 3)
    assert np.isfinite(m).all(), 'matrix not finite: %r' % m
    err = np.abs(m @ m.T - np.eye(3)).max()
    assert err < UNIT_TOL, 'matrix not orthonormal (err %r): %r' % (err, m)
    det = np.linalg.det(m)
    assert abs(det - 1.0) < UNIT_TOL, 'matrix det %r' % det


def check_euler(angles, proper, degrees):
    a, b, c = _flat(angles)
    assert all(math.isfinite(v) for v in (a, b, c)), 'euler not finite: %r' % ((a, b, c),)
    half = 180.0 if degrees else math.pi
    assert -half < a <= half, 'first angle %r out of (-%r, %r]' % (a, half, half)
    assert -half < c <= half, 'third angle %r out of (-%r, %r]' % (c, half, half)
    if proper:
        assert 0.0 <= b <= half, 'proper middle angle %r out of [0, %r]' % (b, half)
    else:
        assert -half / 2 <= b <= half / 2, 'Tait-Bryan middle angle %r out of range' % b


def check_result(rep, values, proper=False, degrees=False):
    """Assert `values` is a finite, valid rotation in representation `rep`."""
    values = _flat(values)
    assert all(math.isfinite(v) for v in values), '%s not finite: %r' % (rep, values)
    half = 180.0 if degrees else math.pi
    if rep == 'quaternion':
        check_quaternion(values)
    elif rep == 'matrix':
        assert len(values) == 9, 'matrix: %d values' % len(values)
        check_matrix(values)
    elif rep == 'euler':
        assert len(values) == 3
        check_euler(values, proper, degrees)
    elif rep == 'rodrigues':
        assert len(values) == 3
    elif rep == 'rotation_vector':
        assert len(values) == 3
        n = math.hypot(*values)
        assert n <= half * (1 + NORM_SLACK), 'rotation vector norm %r > %r' % (n, half)
    elif rep == 'mrp':
        assert len(values) == 3
        n = math.hypot(*values)
        assert n <= 1.0 + NORM_SLACK, 'mrp norm %r > 1' % n
    elif rep == 'axis_angle':
        assert len(values) == 4
        n = math.hypot(*values[:3])
        assert abs(n - 1.0) < UNIT_TOL, 'axis not unit (norm %r)' % n
        assert 0.0 <= values[3] <= half, 'angle %r out of [0, %r]' % (values[3], half)
    else:
        raise AssertionError('unknown representation %r' % rep)


def quaternions_close(p, q, tol=1e-9):
    """Same rotation: q or -q."""
    p, q = _flat(p), _flat(q)
    d1 = max(abs(a - b) for a, b in zip(p, q, strict=True))
    d2 = max(abs(a + b) for a, b in zip(p, q, strict=True))
    return min(d1, d2) <= tol


def msg_floats(msg, prefix=''):
    """Every float field of a ROS message (recursively), as (path, value) pairs."""
    out = []
    for name in msg.get_fields_and_field_types():
        value = getattr(msg, name)
        path = prefix + name
        if isinstance(value, float):
            out.append((path, value))
        elif hasattr(value, 'get_fields_and_field_types'):
            out.extend(msg_floats(value, path + '.'))
        elif isinstance(value, (list, tuple, np.ndarray)) and len(value) and isinstance(
                value[0], (float, np.floating)):
            out.extend((f'{path}[{i}]', float(v)) for i, v in enumerate(value))
    return out


# ---------------------------------------------------------------------------------------------
# Messages: deterministic hostile and good inputs, shared by the publisher process and the test
# (which rebuilds the same messages to know what to expect).

NODE = '/rot_convert'
INPUT_NAMES = ('pose', 'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'imu', 'odom',
               'transform')
OUTPUT_NAMES = ('quaternion', 'euler', 'rodrigues', 'rotation_vector', 'pose')
QUATERNION_INPUTS = ('pose', 'quaternion', 'imu', 'odom', 'transform')
POSITION_INPUTS = ('pose', 'odom', 'transform')
INPUT_REPRESENTATION = {'pose': 'quaternion', 'quaternion': 'quaternion', 'euler': 'euler',
                        'rodrigues': 'rodrigues', 'rotation_vector': 'rotation_vector',
                        'imu': 'quaternion', 'odom': 'quaternion', 'transform': 'quaternion'}

NAN, INF = math.nan, math.inf
MAX = 1.7976931348623157e308
TINY = 5e-324
#: Field values of the bad (or merely strange) kinds, for 4-value (quaternion) and 3-value inputs.
HOSTILE_KINDS = {
    'nan': ((NAN, NAN, NAN, NAN), (NAN, NAN, NAN)),
    'nan_w': ((0.1, 0.2, 0.3, NAN), (0.1, NAN, 0.3)),
    'inf': ((INF, 0.0, 0.0, 1.0), (INF, 0.0, 0.0)),
    'minus_inf': ((0.0, 0.0, 0.0, -INF), (0.0, 0.0, -INF)),
    'huge': ((1e308, 1e308, 1e308, 1e308), (1e308, -1e308, 1e308)),
    'max': ((MAX, 0.0, 0.0, -MAX), (MAX, MAX, -MAX)),
    'zero': ((0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
    'negative_zero': ((-0.0, -0.0, -0.0, -0.0), (-0.0, -0.0, -0.0)),
    'subnormal': ((TINY, 0.0, 0.0, TINY), (TINY, -TINY, TINY)),
    'subnormal_min': ((2.2250738585072014e-308, 0.0, -TINY, 0.0), (0.0, TINY, 0.0)),
    'nan_position': ((0.0, 0.0, 0.0, 1.0), (NAN, 0.0, 0.0)),
    'inf_position': ((0.0, 0.0, 0.0, 1.0), (0.0, INF, 0.0)),
    'huge_position': ((0.0, 0.0, 0.6, 0.8), (1e300, 0.0, 0.0)),
    'imu_no_orientation': ((0.0, 0.0, 0.0, 1.0), (0.1, 0.2, 0.3)),
}
HOSTILE_ORDER = tuple(HOSTILE_KINDS)


def good_angles(i):
    """A deterministic, well spread rotation for message i, as Tait-Bryan-safe angles."""
    return (3.0 * math.sin(1.1 * i + 0.3), 1.4 * math.sin(0.7 * i + 0.1),
            3.0 * math.cos(1.3 * i))


def good_values(name, i):
    """Field values of a good message i on input `name` (4 for quaternion inputs, else 3)."""
    from rot_convert import convert
    a = good_angles(i)
    rep = INPUT_REPRESENTATION[name]
    if rep == 'euler':
        return a
    return tuple(convert(list(a), 'euler', rep))


def message_kind(i):
    """'good' for even i; odd i cycles through the hostile kinds."""
    return 'good' if i % 2 == 0 else HOSTILE_ORDER[(i // 2) % len(HOSTILE_ORDER)]


def build_message(name, i, prefix, kind=None):
    """The message i of input `name`; frame_id '<prefix>/<i>', stamp.sec = i."""
    from geometry_msgs.msg import (
        PoseStamped,
        QuaternionStamped,
        TransformStamped,
        Vector3Stamped,  # noqa: I001
    )
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import Imu

    if kind == 'params':
        return _params_message(name, i, prefix)
    kind = kind or message_kind(i)
    position = (1.0 + i, -2.0, 0.5)
    if kind == 'good':
        values = good_values(name, i)
    else:
        q4, v3 = HOSTILE_KINDS[kind]
        values = q4 if name in QUATERNION_INPUTS else v3
        if kind in ('nan_position', 'inf_position', 'huge_position'):
            position = v3
            values = q4 if name in QUATERNION_INPUTS else (0.1, 0.2, 0.3)
    cls = {'pose': PoseStamped, 'quaternion': QuaternionStamped, 'euler': Vector3Stamped,
           'rodrigues': Vector3Stamped, 'rotation_vector': Vector3Stamped, 'imu': Imu,
           'odom': Odometry, 'transform': TransformStamped}[name]
    msg = cls()
    msg.header.frame_id = f'{prefix}/{i}'
    msg.header.stamp.sec = i
    msg.header.stamp.nanosec = 1000 * (i % 1000)
    if name in QUATERNION_INPUTS:
        q = {'pose': lambda: msg.pose.orientation, 'quaternion': lambda: msg.quaternion,
             'imu': lambda: msg.orientation, 'odom': lambda: msg.pose.pose.orientation,
             'transform': lambda: msg.transform.rotation}[name]()
        q.x, q.y, q.z, q.w = (float(v) for v in values)
    else:
        v = msg.vector
        v.x, v.y, v.z = (float(x) for x in values)
    if name in POSITION_INPUTS:
        p = {'pose': lambda: msg.pose.position, 'odom': lambda: msg.pose.pose.position,
             'transform': lambda: msg.transform.translation}[name]()
        p.x, p.y, p.z = (float(x) for x in position)
    if name == 'imu' and kind == 'imu_no_orientation':
        msg.orientation_covariance[0] = -1.0
    return msg


def message_fields(name, msg):
    """(values, position or None) read from a message, the test's own reading of the spec."""
    if name in ('pose', 'odom'):
        pose = msg.pose if name == 'pose' else msg.pose.pose
        o, p = pose.orientation, pose.position
        return (o.x, o.y, o.z, o.w), (p.x, p.y, p.z)
    if name == 'transform':
        o, p = msg.transform.rotation, msg.transform.translation
        return (o.x, o.y, o.z, o.w), (p.x, p.y, p.z)
    if name in ('quaternion', 'imu'):
        o = msg.quaternion if name == 'quaternion' else msg.orientation
        return (o.x, o.y, o.z, o.w), None
    v = msg.vector
    return (v.x, v.y, v.z), None


def expected_quaternion(name, msg, convention='sxyz', degrees=False):
    """The canonical quaternion the node must publish for `msg`, or None if it must reject it."""
    from rot_convert import to_quaternion
    values, position = message_fields(name, msg)
    if name == 'imu' and msg.orientation_covariance[0] == -1.0:
        return None
    if position is not None and not all(math.isfinite(v) for v in position):
        return None
    rep = INPUT_REPRESENTATION[name]
    try:
        return tuple(to_quaternion(list(values), rep, convention=convention,
                                   degrees=degrees and rep in ('euler', 'rotation_vector')))
    except Exception:  # noqa: BLE001 - anything the core refuses, the node must refuse
        return None


# ---------------------------------------------------------------------------------------------
# Child processes: publisher, service client, counter. Run as `python reliability_util.py MODE
# JSON`; they print one JSON line prefixed 'RESULT ' at the end (and 'READY' when matched).

def reliable_qos(depth=1000, reliable=True):
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(depth=depth, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.RELIABLE if reliable
                      else ReliabilityPolicy.BEST_EFFORT)


def node_args_reliable(inputs=INPUT_NAMES, outputs=OUTPUT_NAMES, depth=10000, node=NODE):
    """--ros-args for a node whose subscriptions and publishers are reliable and deep."""
    args = []
    for name in inputs:
        over = f'qos_overrides.{node}/in/{name}.subscription.'
        args += ['-p', over + 'reliability:=reliable', '-p', over + f'depth:={depth}']
    for name in outputs:
        args += ['-p', f'qos_overrides.{node}/out/{name}.publisher.depth:={depth}']
    return args


def _spin_for(executor, seconds):
    import time
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.01)


def _wait(executor, predicate, timeout):
    import time
    deadline = time.monotonic() + timeout
    while not predicate() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.02)
    return predicate()


def _result(data):
    import json
    print('RESULT ' + json.dumps(data), flush=True)


def run_publisher(spec):
    """
    Publish on NODE/in/<name> for each name in spec['topics'].

    spec: topics, kind ('hostile' | 'good' | 'params'), count (per topic, or None), rate (per
    topic, Hz), duration (max s), prefix, reliable, depth, linger (s after the last message).
    """
    import time

    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    rclpy.init()
    node = rclpy.create_node(f'reliability_publisher_{os.getpid()}')
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    qos = reliable_qos(spec.get('depth', 1000), spec.get('reliable', True))
    names = spec['topics']
    prefix = spec.get('prefix', 'p')
    kind = spec.get('kind', 'hostile')
    pubs = {}
    for name in names:
        msg_type = type(build_message(name, 0, prefix, 'good'))
        pubs[name] = node.create_publisher(msg_type, f'{NODE}/in/{name}', qos)
    matched = _wait(executor, lambda: all(p.get_subscription_count() >= 1
                                          for p in pubs.values()), 20.0)
    _spin_for(executor, spec.get('settle', 0.5))
    print('READY' if matched else 'NOT MATCHED', flush=True)
    count = spec.get('count')
    period = 1.0 / spec['rate']
    duration = spec.get('duration', 60.0)
    per_topic = {name: 0 for name in names}
    start = time.perf_counter()
    i = 0
    built = {}
    while (count is None or i < count) and time.perf_counter() - start < duration:
        target = start + i * period
        now = time.perf_counter()
        if target > now:
            time.sleep(target - now)
        for name in names:
            topic_prefix = f'{prefix}.{name}'
            if kind == 'hostile':
                msg = build_message(name, i, topic_prefix)
            else:  # the same few hundred rotations over and over, renumbered
                key = (name, i % 500)
                if key not in built:
                    built[key] = build_message(name, key[1], topic_prefix,
                                               'good' if kind == 'good' else kind)
                msg = built[key]
                msg.header.frame_id = f'{topic_prefix}/{i}'
                msg.header.stamp.sec = i
            pubs[name].publish(msg)
            per_topic[name] += 1
        i += 1
        if i % 200 == 0:
            executor.spin_once(timeout_sec=0)
            print(f'PUBLISHED {i}', flush=True)
    elapsed = time.perf_counter() - start
    _spin_for(executor, spec.get('linger', 2.0))
    _result({'published': sum(per_topic.values()), 'per_topic': per_topic,
             'elapsed': elapsed, 'rate': i / elapsed if elapsed else 0.0, 'matched': matched})
    node.destroy_node()
    rclpy.try_shutdown()


PARAM_QUATERNION_ANGLES = (0.1, 0.2, 0.3)  # sxyz radians, published on ~/in/quaternion
PARAM_EULER_VALUES = (0.1, 0.2, 0.3)       # published on ~/in/euler, read in the node's units


def _params_message(name, i, prefix):
    from rot_convert import convert
    msg = build_message(name, i, prefix, 'good')
    if name == 'quaternion':
        q = convert(list(PARAM_QUATERNION_ANGLES), 'euler', 'quaternion')
        msg.quaternion.x, msg.quaternion.y, msg.quaternion.z, msg.quaternion.w = q
    else:
        msg.vector.x, msg.vector.y, msg.vector.z = PARAM_EULER_VALUES
    return msg


def good_request(i):
    """A valid ConvertRotation request i and the values the answer must have."""
    from rot_convert import convert
    from rot_convert_interfaces.srv import ConvertRotation
    a = good_angles(i)
    req = ConvertRotation.Request()
    req.from_representation = 'euler'
    req.from_convention = 'sxyz'
    req.values = [float(v) for v in a]
    req.to_representation = 'quaternion'
    return req, convert(list(a), 'euler', 'quaternion')


def run_client(spec):
    """
    Call NODE/convert spec['calls'] times (spec['mode'] 'serial'), or fire spec['calls'] requests
    without waiting and then sleep until killed (spec['mode'] 'abandon').
    """
    import time

    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from rot_convert_interfaces.srv import ConvertRotation

    rclpy.init()
    node = rclpy.create_node(f'reliability_client_{os.getpid()}')
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    client = node.create_client(ConvertRotation, f'{NODE}/convert')
    ready = _wait(executor, client.service_is_ready, 20.0)
    print('READY' if ready else 'NOT READY', flush=True)
    calls = spec['calls']
    if spec.get('mode') == 'abandon':
        futures = []
        for i in range(calls):
            req, _ = good_request(i)
            if spec.get('big'):
                req.values = [0.5] * 10000
            futures.append(client.call_async(req))
        print('SENT', flush=True)
        _spin_for(executor, 0.001)
        time.sleep(spec.get('sleep', 60.0))
        return
    ok = wrong = timeouts = 0
    latencies = []
    lost = []
    for i in range(calls):
        req, expected = good_request(spec.get('offset', 0) + i)
        # A call whose answer does not come within `timeout` is sent again, up to `attempts`
        # times: ROS services over the default services QoS do not promise delivery.
        for _attempt in range(spec.get('attempts', 3)):
            t0 = time.perf_counter()
            future = client.call_async(req)
            if _wait(executor, future.done, spec.get('timeout', 3.0)):
                break
            lost.append(i)
            client.remove_pending_request(future)
        else:
            timeouts += 1
            continue
        latencies.append(time.perf_counter() - t0)
        res = future.result()
        if res.success and quaternions_close(res.values, expected, 1e-9):
            ok += 1
        else:
            wrong += 1
    _result({'ok': ok, 'wrong': wrong, 'timeouts': timeouts, 'lost': lost,
             'max_latency': max(latencies) if latencies else None})
    node.destroy_node()
    rclpy.try_shutdown()


def run_counter(spec):
    """
    Count messages on spec['topic'] (PoseStamped): unique frame ids, non-finite fields, until
    spec['expect'] unique ids arrive, or spec['idle'] s pass without one, or spec['timeout'].
    """
    import time

    from geometry_msgs.msg import PoseStamped
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    rclpy.init()
    node = rclpy.create_node(f'reliability_counter_{os.getpid()}')
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    seen = set()
    stats = {'received': 0, 'nonfinite': 0, 'nonunit': 0, 'last': time.monotonic()}

    def on_msg(msg):
        stats['received'] += 1
        stats['last'] = time.monotonic()
        seen.add(msg.header.frame_id)
        o = msg.pose.orientation
        vals = (o.x, o.y, o.z, o.w, msg.pose.position.x, msg.pose.position.y,
                msg.pose.position.z)
        if not all(math.isfinite(v) for v in vals):
            stats['nonfinite'] += 1
        elif abs(math.sqrt(o.x * o.x + o.y * o.y + o.z * o.z + o.w * o.w) - 1.0) > UNIT_TOL:
            stats['nonunit'] += 1

    node.create_subscription(PoseStamped, spec['topic'], on_msg,
                             reliable_qos(spec.get('depth', 10000)))
    ready = _wait(executor, lambda: node.count_publishers(spec['topic']) >= 1, 20.0)
    _spin_for(executor, 0.5)
    print('READY' if ready else 'NOT READY', flush=True)
    start = time.monotonic()
    expect = spec.get('expect')
    while time.monotonic() - start < spec.get('timeout', 120.0):
        executor.spin_once(timeout_sec=0.05)
        if expect is not None and len(seen) >= expect:
            break
        if stats['received'] and time.monotonic() - stats['last'] > spec.get('idle', 5.0):
            break
    _result({'received': stats['received'], 'unique': len(seen),
             'nonfinite': stats['nonfinite'], 'nonunit': stats['nonunit'],
             'duplicates': stats['received'] - len(seen)})
    node.destroy_node()
    rclpy.try_shutdown()


def child_command(mode, spec):
    """Argv that runs one of the child modes above with the spec (a dict)."""
    import json
    import sys
    return [sys.executable, os.path.abspath(__file__), mode, json.dumps(spec)]


def child_result(child):
    """The RESULT dict a child printed, or None."""
    import json
    for line in child.output().splitlines():
        if line.startswith('RESULT '):
            return json.loads(line[len('RESULT '):])
    return None


def wait_output(child, text, timeout):
    """Wait until `text` appears in the child's output (or it exits); return whether it did."""
    import time
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if text in child.output():
            return True
        if child.proc.poll() is not None:
            return text in child.output()
        time.sleep(0.05)
    return False


if __name__ == '__main__':
    import json
    import sys
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    {'publish': run_publisher, 'client': run_client, 'count': run_counter}[sys.argv[1]](
        json.loads(sys.argv[2]))
