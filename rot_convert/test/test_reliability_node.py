"""
Reliability of the converter node and its ~/convert service (issue 7): hostile input, faults, load.

Real processes and real DDS only: the node is `python -m rot_convert --ros-args ...`; publishers
and service clients are separate processes (rot_convert.testing.children) so they keep their
rate; the test process collects and checks outputs. Subscriptions are switched to reliable, deep
queues with the QoS overrides, so every loss is the node's, not the transport's. Every wait is
bounded.
"""

import math
import random
import signal
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, QuaternionStamped, Vector3Stamped
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters, SetParametersAtomically
from rclpy.qos import ReliabilityPolicy

from rot_convert import convert, parse_convention
from rot_convert.testing import ros_messages as rm
from rot_convert.testing.asserts import assert_in_range, same_quaternion
from rot_convert.testing.children import child_command
from rot_convert_interfaces.srv import ConvertRotation

pytestmark = pytest.mark.ros

#: Slack of the node's outputs: unit norms, and the closed norm bounds (pi, 1), relative.
UNIT_TOL = 1e-9
NORM_SLACK = 1e-12


def _start_reliable_node(start_node, *extra):
    node = start_node(*rm.node_args_reliable(), *extra)
    return node


def _collect_outputs(ros, names=rm.OUTPUT_NAMES):
    qos = rm.reliable_qos(10000)
    return {name: ros.collect(rm.output_class(name), f'{rm.NODE}/out/{name}', qos)
            for name in names}


def _wait_node_ready(ros, node, names=rm.OUTPUT_NAMES):
    for name in names:
        assert ros.wait_for_publishers(f'{rm.NODE}/out/{name}', timeout=20.0), node.output()
    ros.spin_for(0.5)


def _orientation(name, msg):
    if name == 'quaternion':
        q = msg.quaternion
    else:
        q = msg.pose.orientation
    return (q.x, q.y, q.z, q.w)


def _vector(msg):
    return (msg.vector.x, msg.vector.y, msg.vector.z)


def _check_output(name, msg, q_expected, convention, degrees, position):
    """One output message against the quaternion the oracle expects; AssertionError if bad."""
    floats = rm.msg_floats(msg)
    bad = [(path, v) for path, v in floats if not math.isfinite(v)]
    assert not bad, f'~/out/{name} published non-finite {bad}'
    if name in ('quaternion', 'pose'):
        q = _orientation(name, msg)
        assert_in_range('quaternion', q, unit_tol=UNIT_TOL)
        assert same_quaternion(q, q_expected, 1e-9), (name, q, q_expected)
        if name == 'pose':
            p = msg.pose.position
            want = position if position is not None else (0.0, 0.0, 0.0)
            assert (p.x, p.y, p.z) == tuple(want), ((p.x, p.y, p.z), want)
        return
    values = _vector(msg)
    rep = name
    proper = parse_convention(convention).proper
    assert_in_range(rep, values, degrees=degrees, proper=proper,
                    unit_tol=UNIT_TOL, norm_slack=NORM_SLACK)
    q = convert(list(values), rep, 'quaternion', from_convention=convention,
                degrees=degrees and rep in ('euler', 'rotation_vector'))
    assert same_quaternion(q, q_expected, 1e-6), (name, values, q, q_expected)


def _expectations(names, count, prefix, convention, degrees):
    """frame_id -> (input name, expected quaternion or None, position) for every message sent."""
    table = {}
    for name in names:
        for i in range(count):
            msg = rm.build_message(name, i, f'{prefix}.{name}')
            q = rm.expected_quaternion(name, msg, convention, degrees)
            _, position = rm.message_fields(name, msg)
            table[msg.header.frame_id] = (name, q, position, msg.header.stamp)
    return table


@pytest.mark.parametrize('convention,degrees', [('sxyz', False), ('rzxz', True)])
def test_hostile_messages_on_every_input_topic(ros, start_node, start_process, convention,
                                               degrees):
    """
    Send hostile and good messages interleaved on all eight inputs at 8 x 150 msg/s.

    NaN, inf, 1e308, max-float, zero, -0.0 and subnormal fields: the node stays up, publishes
    only finite, valid values, and converts every good message exactly once on every output
    (rodrigues: all but 180-degree rotations).
    """
    count, rate = 240, 150.0
    node = _start_reliable_node(start_node, '-p', f'euler_convention:={convention}',
                                '-p', f'input_degrees:={str(degrees).lower()}',
                                '-p', f'output_degrees:={str(degrees).lower()}')
    outputs = _collect_outputs(ros)
    diagnostics = ros.collect(DiagnosticArray, '/diagnostics')
    _wait_node_ready(ros, node)
    prefix = f'hostile.{convention}'
    table = _expectations(rm.INPUT_NAMES, count, prefix, convention, degrees)
    # Two publisher processes (four topics each) keep near their rate on two cores.
    pubs = [start_process(child_command('publish', {
        'topics': list(group), 'kind': 'hostile', 'count': count, 'rate': rate,
        'prefix': prefix, 'linger': 3.0})) for group in (rm.INPUT_NAMES[:4], rm.INPUT_NAMES[4:])]
    good = {fid for fid, (_, q, _, _) in table.items() if q is not None}
    assert len(good) > count * 8 * 0.55, 'the mix is mostly good messages'
    # Every NaN or inf field in orientation or position is a rejected message.
    for fid, (name, q, _position, _) in table.items():
        i = int(fid.rsplit('/', 1)[1])
        msg = rm.build_message(name, i, fid.rsplit('/', 1)[0])
        if any(not math.isfinite(v) for _, v in rm.msg_floats(msg)):
            assert q is None, f'oracle thinks {fid} is good'

    def done():  # rodrigues may skip 180-degree rotations: not waited for
        return all(len(outputs[n]) >= len(good) for n in outputs if n != 'rodrigues')

    ros.spin_until(lambda: done() or all(p.proc.poll() is not None for p in pubs), 60.0)
    ros.spin_until(done, 20.0)
    ros.spin_for(1.0)  # anything extra (duplicates, outputs for bad messages) shows up now
    for p in pubs:
        assert p.wait(20.0) == 0, p.output()
        result = p.result()
        assert result and result['matched'], p.output()
    assert node.proc.poll() is None, 'node died:\n' + node.output()

    for out_name, received in outputs.items():
        seen = {}
        for msg in received:
            fid = msg.header.frame_id
            assert fid in table, f'~/out/{out_name}: unknown frame_id {fid!r}'
            assert fid not in seen, f'~/out/{out_name}: {fid} published twice'
            seen[fid] = msg
            name, q, position, stamp = table[fid]
            assert q is not None, f'~/out/{out_name} published for rejected message {fid}'
            assert msg.header.stamp == stamp, (fid, msg.header.stamp, stamp)
            _check_output(out_name, msg, q, convention, degrees,
                          position if out_name == 'pose' else None)
        missing = good - set(seen)
        if out_name == 'rodrigues':
            # Only a 180-degree rotation may skip the Gibbs vector.
            missing = {f for f in missing if abs(table[f][1][3]) >= 1e-12}
        assert not missing, f'~/out/{out_name}: {len(missing)} good messages lost, e.g. ' \
                            f'{sorted(missing)[:5]}'
    text = node.output()
    assert 'Traceback' not in text, text[-3000:]
    # The node's own counters agree: received, converted and rejected per input.
    want = {}
    for name, q, _, _ in table.values():
        r = want.setdefault(name, [0, 0, 0])
        r[0] += 1
        r[1 if q is not None else 2] += 1

    def counters():
        for array in reversed(diagnostics):
            for status in array.status:
                if status.name.startswith('rot_convert'):
                    kv = {v.key: v.value for v in status.values}
                    return {n: [int(kv.get(f'in/{n} {k}', -1))
                                for k in ('received', 'converted', 'rejected')] for n in want}
        return None

    assert ros.spin_until(lambda: counters() == want, 5.0), (counters(), want)
    # Warnings are throttled: at most about one per second per topic and kind.
    elapsed = max(p.result()['elapsed'] for p in pubs) + 5.0
    for name in rm.INPUT_NAMES:
        topic = f'{rm.NODE}/in/{name}:'
        lines = [line for line in text.splitlines() if topic in line and 'rejected' in line]
        assert 0 < len(lines) <= 2 * (elapsed + 1), (name, len(lines), lines[:3])
    counts = ', '.join(f'{n} {len(m)}' for n, m in outputs.items())
    print(f'\nhostile[{convention}, degrees={degrees}]: {len(table)} in '
          f'({len(good)} good), outputs {counts}')


def test_qos_override_makes_the_subscription_reliable(ros, start_node):
    """The documented override syntax takes effect (the remote endpoint reports RELIABLE)."""
    node = start_node(*rm.node_args_reliable(inputs=('pose',), outputs=()))
    pose = ros.endpoint_qos(f'{rm.NODE}/in/pose', 'subscription', process=node, timeout=20.0)
    assert [q.reliability for q in pose] == [ReliabilityPolicy.RELIABLE]
    other = ros.endpoint_qos(f'{rm.NODE}/in/quaternion', 'subscription', process=node,
                             timeout=20.0)
    assert [q.reliability for q in other] == [ReliabilityPolicy.BEST_EFFORT]


def test_publisher_killed_and_restarted_conversion_resumes(ros, start_node, start_process):
    node = _start_reliable_node(start_node)
    received = ros.collect(PoseStamped, f'{rm.NODE}/out/pose', rm.reliable_qos(10000))
    _wait_node_ready(ros, node, ('pose',))
    for round_ in range(3):
        prefix = f'restart{round_}'
        pub = start_process(child_command('publish', {
            'topics': ['pose'], 'kind': 'good', 'count': None, 'rate': 200.0,
            'duration': 30.0, 'prefix': prefix}))

        def got(n, prefix=prefix):
            return sum(m.header.frame_id.startswith(prefix + '.pose/') for m in received) >= n

        assert ros.spin_until(lambda: got(100), 30.0), (pub.output(), node.output())
        code, _ = pub.stop(signal.SIGKILL)
        assert code == -signal.SIGKILL
        assert node.proc.poll() is None, node.output()
    ros.spin_for(0.5)
    assert 'Traceback' not in node.output()
    # The node is still fully alive: its service answers.
    client = ros.node.create_client(ConvertRotation, f'{rm.NODE}/convert')
    req, expected = rm.good_request(1)
    res = ros.call(client, req)
    assert res is not None and res.success and same_quaternion(res.values, expected)


SETTINGS_CYCLE = (('sxyz', False), ('rzyx', False), ('rzyx', True), ('sxyz', True))


def _param(name, value):
    if isinstance(value, bool):
        pv = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=value)
    else:
        pv = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value)
    return Parameter(name=name, value=pv)


def _setting_of_euler_output(values):
    """Index into SETTINGS_CYCLE of the one setting that explains ~/out/euler, or a list."""
    q = convert(list(rm.PARAM_QUATERNION_ANGLES), 'euler', 'quaternion')
    matches = []
    for k, (conv, deg) in enumerate(SETTINGS_CYCLE):
        want = convert(q, 'quaternion', 'euler', to_convention=conv, degrees=deg)
        if max(abs(a - b) for a, b in zip(values, want, strict=True)) < 1e-9:
            matches.append(k)
    return matches


def _setting_of_quaternion_output(q):
    matches = []
    for k, (conv, deg) in enumerate(SETTINGS_CYCLE):
        want = convert(list(rm.PARAM_EULER_VALUES), 'euler', 'quaternion', from_convention=conv,
                       degrees=deg)
        if same_quaternion(q, want, 1e-9):
            matches.append(k)
    return matches


def test_parameters_changed_100_times_while_messages_flow(ros, start_node, start_process):
    """
    Change parameters 100 times while ~/in/quaternion and ~/in/euler flow at 250 Hz each.

    SetParameters calls set euler_convention, and SetParametersAtomically calls input_degrees
    and output_degrees together, in turn, through the four settings of SETTINGS_CYCLE.

    ~/in/quaternion carries one fixed rotation and ~/in/euler fixed numbers; each setting gives a
    different ~/out/euler for the first and a different ~/out/quaternion for the second, so every
    output names the one setting it was converted with. The euler numbers sent on ~/in/euler
    must come back unchanged on ~/out/euler: input side and output side of one setting. No
    message is lost, and settings are never seen going backwards.
    """
    node = _start_reliable_node(start_node)
    euler_out = ros.collect(Vector3Stamped, f'{rm.NODE}/out/euler', rm.reliable_qos(10000))
    quat_out = ros.collect(QuaternionStamped, f'{rm.NODE}/out/quaternion',
                           rm.reliable_qos(10000))
    _wait_node_ready(ros, node, ('euler', 'quaternion'))
    client = ros.node.create_client(SetParameters, f'{rm.NODE}/set_parameters')
    atomic = ros.node.create_client(SetParametersAtomically,
                                    f'{rm.NODE}/set_parameters_atomically')
    assert ros.spin_until(client.service_is_ready, 20.0)
    assert ros.spin_until(atomic.service_is_ready, 20.0)
    rate, count = 250.0, 2500
    pub = start_process(child_command('publish', {
        'topics': ['quaternion', 'euler'], 'kind': 'params', 'count': count, 'rate': rate,
        'prefix': 'params', 'linger': 2.0}))
    assert ros.spin_until(lambda: len(euler_out) >= 20, 30.0), pub.output()
    state = 0
    started = time.monotonic()
    for k in range(100):
        nxt = (state + 1) % 4
        conv, deg = SETTINGS_CYCLE[nxt]
        if k % 2 == 0:
            res = ros.call(client, SetParameters.Request(
                parameters=[_param('euler_convention', conv)]))
            assert res is not None and res.results[0].successful, res
        else:
            res = ros.call(atomic, SetParametersAtomically.Request(parameters=[
                _param('input_degrees', deg), _param('output_degrees', deg)]))
            assert res is not None and res.result.successful, res
        state = nxt
        ros.spin_for(0.03)  # a few messages per setting
    change_seconds = time.monotonic() - started
    assert pub.proc.poll() is None, 'the publisher ended before the changes did'
    assert ros.spin_until(lambda: pub.proc.poll() is not None, 30.0)
    result = pub.result()
    assert result and result['per_topic'] == {'quaternion': count, 'euler': count}, pub.output()

    def complete():
        return len(euler_out) >= 2 * count and len(quat_out) >= 2 * count

    ros.spin_until(complete, 20.0)
    ros.spin_for(0.5)
    assert node.proc.poll() is None and 'Traceback' not in node.output(), node.output()
    q_fixed = convert(list(rm.PARAM_QUATERNION_ANGLES), 'euler', 'quaternion')
    checks = {
        # (output, input) -> the setting an output names, as a list of candidates
        ('euler', 'quaternion'): lambda m: _setting_of_euler_output(_vector(m)),
        ('quaternion', 'euler'):
            lambda m: _setting_of_quaternion_output(_orientation('quaternion', m)),
        ('euler', 'euler'): lambda m: (
            [None] if max(abs(a - b) for a, b in zip(_vector(m), rm.PARAM_EULER_VALUES,
                                                     strict=True)) < 1e-9 else []),
        ('quaternion', 'quaternion'): lambda m: (
            [None] if same_quaternion(_orientation('quaternion', m), q_fixed) else []),
    }
    problems = []
    for (out_name, in_name), classify in checks.items():
        received = euler_out if out_name == 'euler' else quat_out
        rows = sorted((int(m.header.frame_id.rsplit('/', 1)[1]), m) for m in received
                      if m.header.frame_id.startswith(f'params.{in_name}/'))
        ids = [i for i, _ in rows]
        assert ids == list(range(count)), (
            f'~/out/{out_name} from ~/in/{in_name}: {count - len(set(ids))} lost, '
            f'{len(ids) - len(set(ids))} duplicated')
        sequence = []
        for i, m in rows:
            match = classify(m)
            if len(match) != 1:
                problems.append((out_name, in_name, i, match, m))
            elif match[0] is not None and (not sequence or sequence[-1] != match[0]):
                sequence.append(match[0])
        if sequence:
            steps = [(b - a) % 4 for a, b in zip(sequence, sequence[1:], strict=False)]
            assert 3 not in steps, f'a setting went backwards on ~/out/{out_name}: {sequence}'
            assert len(sequence) >= 25, f'~/out/{out_name}: only {len(sequence)} settings seen'
            assert sequence[-1] == state, (sequence[-1], state)
            print(f'\n~/out/{out_name} from ~/in/{in_name}: {len(rows)} outputs, '
                  f'{len(sequence) - 1} setting changes seen of 100 applied in '
                  f'{change_seconds:.1f} s')
    assert not problems, f'{len(problems)} outputs match no single setting: {problems[:3]}'


# -- the service -------------------------------------------------------------------------------

REPR_NAMES = ('quaternion', 'matrix', 'euler', 'rodrigues', 'rotation_vector', 'mrp',
              'axis_angle')
COUNTS = {'quaternion': 4, 'matrix': 9, 'euler': 3, 'rodrigues': 3, 'rotation_vector': 3,
          'mrp': 3, 'axis_angle': 4}
BAD_NAMES = ('', ' ', 'Quaternion', 'euler ', 'EULER', 'quat', 'gibbs', '\u00e9uler', '\U0001f600',
             'x' * 1000, 'rotation vector', 'matrix3')
CONVENTION_SPELLINGS = ('', 'sxyz', 'rzyx', 'xyz', 'ZYX', 'rpy', 'ypr', 'szxz', 'ZXZ', 'rzyz')
BAD_CONVENTIONS = (' ', 'xyZ', 'sxyzz', 'abc', 'SXYZ', '\u00e9', 'x' * 500)
EDGE_VALUES = (0.0, -0.0, 1.0, -1.0, 0.5, math.pi, 1e308, -1e308, 5e-324, math.nan, math.inf,
               -math.inf, 1e-300, 180.0)


def _random_request(rng):
    req = ConvertRotation.Request()
    pick = rng.random()
    req.from_representation = rng.choice(REPR_NAMES) if pick < 0.8 else rng.choice(BAD_NAMES)
    req.to_representation = rng.choice(REPR_NAMES) if rng.random() < 0.85 else rng.choice(
        BAD_NAMES)
    req.from_convention = rng.choice(CONVENTION_SPELLINGS) if rng.random() < 0.85 else \
        rng.choice(BAD_CONVENTIONS)
    req.to_convention = rng.choice(CONVENTION_SPELLINGS) if rng.random() < 0.85 else \
        rng.choice(BAD_CONVENTIONS)
    # A convention for a representation that is not euler is refused (issue 24): most such
    # requests leave it empty, so that they still test the conversion.
    if req.from_representation != 'euler' and rng.random() < 0.7:
        req.from_convention = ''
    if req.to_representation != 'euler' and rng.random() < 0.7:
        req.to_convention = ''
    req.degrees = rng.random() < 0.5
    count = COUNTS.get(req.from_representation, 4)
    shape = rng.random()
    if shape < 0.6:
        n = count
    elif shape < 0.9:
        n = rng.randrange(0, 13)
    else:
        n = rng.choice((10000, 100, 1))
    if rng.random() < 0.5:
        values = [rng.uniform(-4.0, 4.0) for _ in range(n)]
    else:
        values = [rng.choice(EDGE_VALUES) if rng.random() < 0.5 else rng.uniform(-4, 4)
                  for _ in range(n)]
    if req.from_representation == 'matrix' and n == 9 and rng.random() < 0.5:
        values = convert([rng.uniform(-3, 3) for _ in range(3)], 'euler', 'matrix')
    req.values = [float(v) for v in values]
    return req


def _oracle(req, node_convention='sxyz'):
    """Return the core's answer for a request: (True, values) or (False, None)."""
    for representation, convention in ((req.from_representation, req.from_convention),
                                       (req.to_representation, req.to_convention)):
        if convention and representation != 'euler':
            return False, None  # refused, as rot-convert refuses --to-convention with it
    try:
        out = convert(list(req.values), req.from_representation, req.to_representation,
                      from_convention=req.from_convention or node_convention,
                      to_convention=req.to_convention or node_convention, degrees=req.degrees)
    except Exception:  # noqa: BLE001 - whatever the core refuses, the service must refuse
        return False, None
    return True, out


def _check_response(req, res):
    ok, want = _oracle(req)
    what = (f'{req.from_representation[:20]!r}->{req.to_representation[:20]!r} '
            f'{req.from_convention[:10]!r}/{req.to_convention[:10]!r} deg={req.degrees} '
            f'{len(req.values)} values {list(req.values)[:9]}')
    assert res is not None, 'no answer within 10 s: ' + what
    assert res.success == ok, f'success {res.success} ({res.message[:200]}): {what}'
    q = (res.quaternion.x, res.quaternion.y, res.quaternion.z, res.quaternion.w)
    if not ok:
        assert res.message, 'failure without a message: ' + what
        assert q == (0.0, 0.0, 0.0, 1.0), f'quaternion {q} not identity on failure: {what}'
        return
    assert all(math.isfinite(v) for v in list(res.values) + list(q)), what
    assert_in_range('quaternion', q, unit_tol=UNIT_TOL)
    to_conv = req.to_convention or 'sxyz'
    proper = parse_convention(to_conv).proper
    assert_in_range(req.to_representation, list(res.values), degrees=req.degrees, proper=proper,
                    unit_tol=UNIT_TOL, norm_slack=NORM_SLACK)
    assert max(abs(a - b) for a, b in zip(res.values, want, strict=True)) <= 1e-9 * max(
        1.0, max(abs(v) for v in want)), (list(res.values), want, what)


MALFORMED = [
    # (from, from_conv, values, to, to_conv, degrees)
    ('quaternion', '', [0.0, 0.0, 0.0, 1.0], 'nonsense', '', False),
    ('nonsense', '', [0.0, 0.0, 0.0, 1.0], 'euler', '', False),
    ('', '', [0.0, 0.0, 0.0, 1.0], 'euler', '', False),
    ('quaternion', '', [0.0, 0.0, 0.0, 1.0], '', '', False),
    ('euler', 'sxyzz', [0.1, 0.2, 0.3], 'quaternion', '', False),
    ('quaternion', '', [0.0, 0.0, 0.0, 1.0], 'euler', 'XyZ', False),
    ('quaternion', '', [0.5] * 10000, 'euler', '', False),
    ('matrix', '', [0.5] * 10000, 'euler', '', True),
    ('quaternion', '', [], 'euler', '', False),
    ('quaternion', '', [0.0, 0.0, 1.0], 'euler', '', False),
    ('euler', '', [0.1, 0.2, 0.3, 0.4], 'quaternion', '', False),
    ('matrix', '', [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], 'quaternion', '', False),
    ('quaternion', '', [math.nan, 0.0, 0.0, 1.0], 'euler', '', False),
    ('euler', '', [math.inf, 0.0, 0.0], 'quaternion', '', False),
    ('quaternion', '', [0.0, 0.0, 0.0, 0.0], 'euler', '', False),
    ('quaternion', '', [1.0, 0.0, 0.0, 0.0], 'rodrigues', '', False),
    ('matrix', '', [1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0], 'quaternion', '', False),
    ('matrix', '', [-1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0], 'quaternion', '', False),
    ('axis_angle', '', [0.0, 0.0, 0.0, 1.0], 'quaternion', '', False),
]


def _request(from_repr, from_conv, values, to_repr, to_conv, degrees):
    return ConvertRotation.Request(from_representation=from_repr, from_convention=from_conv,
                                   values=[float(v) for v in values],
                                   to_representation=to_repr, to_convention=to_conv,
                                   degrees=degrees)


def test_service_malformed_and_random_requests(ros, start_node):
    """Each bad request: success false, a message; a good one after it is answered right."""
    node = start_node()
    client = ros.node.create_client(ConvertRotation, f'{rm.NODE}/convert')
    assert ros.spin_until(client.service_is_ready, 20.0), node.output()
    good, expected = rm.good_request(3)
    failures = []
    for spec in MALFORMED:
        req = _request(*spec)
        res = ros.call(client, req)
        if res is None or res.success or not res.message:
            failures.append((spec[0], spec[3], len(spec[2]), res))
        elif res.message.startswith('internal error'):
            print(f'\n{spec[:2]} {spec[2][:4]}: {res.message[:200]} (a core error, not the '
                  'ConversionError; see test_reliability_core)')
        after = ros.call(client, good)
        assert after is not None and after.success, (spec, after)
        assert same_quaternion(after.values, expected)
    # Huge but finite angles are valid input: converted, not refused.
    huge = ros.call(client, _request('euler', 'szxz', [1e308, 0.0, 1e308], 'quaternion', '',
                                     False))
    assert huge is not None and huge.success, huge
    assert abs(math.fsum(v * v for v in huge.values) - 1.0) < 1e-12, huge
    rng = random.Random(20260713)
    answered = succeeded = 0
    for i in range(400):
        req = _random_request(rng)
        res = ros.call(client, req)
        _check_response(req, res)
        answered += 1
        succeeded += res.success
        if i % 25 == 0:
            after = ros.call(client, good)
            assert after is not None and after.success
    assert node.proc.poll() is None, node.output()
    assert 'Traceback' not in node.output()
    print(f'\nservice: {len(MALFORMED)} malformed + 400 random requests answered '
          f'({succeeded} succeeded, {answered - succeeded} refused)')
    assert not failures, failures


def _run_clients(ros, start_process, n_clients, calls, offset=0):
    clients = [start_process(child_command('client', {'calls': calls, 'offset': offset + 100 * k}))
               for k in range(n_clients)]
    assert ros.spin_until(lambda: all(c.proc.poll() is not None for c in clients), 150.0), \
        [c.output()[-500:] for c in clients]
    results = [c.result() for c in clients]
    assert all(r is not None for r in results), [c.output()[-500:] for c in clients]
    for r in results:  # the answers the clients got, against the values their requests must get
        r['ok'] = sum(1 for index, success, values in r['answers']
                      if success and same_quaternion(values, rm.good_request(index)[1]))
    return results


def _abandon_calls(ros, start_process, clients=3, calls=300):
    for k in range(clients):
        quitter = start_process(child_command('client', {
            'mode': 'abandon', 'calls': calls, 'big': k == 1}))
        assert ros.spin_until(lambda q=quitter: 'SENT' in q.output(), 30.0), quitter.output()
        quitter.stop(signal.SIGKILL)


# Only concurrent clients (no abandoned calls first) is the same run minus the quitters: slow.
@pytest.mark.parametrize('abandon', [pytest.param(False, marks=pytest.mark.slow), True],
                         ids=['concurrent', 'after_abandoned'])
def test_concurrent_clients_while_topics_flow(ros, start_node, start_process, abandon):
    """
    Serve 8 client processes x 50 calls at once while ~/in/pose flows at 200 Hz.

    after_abandoned: first, three clients fire 300 calls each and are SIGKILLed with the calls
    pending. Every call is answered correctly, no pose message is lost, and a fresh client is
    served after.
    """
    node = _start_reliable_node(start_node)
    received = ros.collect(PoseStamped, f'{rm.NODE}/out/pose', rm.reliable_qos(10000))
    _wait_node_ready(ros, node, ('pose',))
    count = 2400
    pub = start_process(child_command('publish', {
        'topics': ['pose'], 'kind': 'good', 'count': count, 'rate': 200.0, 'prefix': 'svc',
        'linger': 2.0}))
    assert ros.spin_until(lambda: len(received) >= 50, 30.0), pub.output()
    if abandon:
        _abandon_calls(ros, start_process)
    results = _run_clients(ros, start_process, 8, 50)
    assert ros.spin_until(lambda: pub.proc.poll() is not None, 60.0)
    ros.spin_until(lambda: len(received) >= count, 20.0)
    ros.spin_for(0.5)
    ids = sorted(int(m.header.frame_id.rsplit('/', 1)[1]) for m in received)
    client = ros.node.create_client(ConvertRotation, f'{rm.NODE}/convert')
    req, expected = rm.good_request(5)
    res = ros.call(client, req)
    assert node.proc.poll() is None and 'Traceback' not in node.output()
    ok = sum(r['ok'] for r in results)
    unanswered = sum(len(r['lost']) for r in results)
    latencies = [r['max_latency'] for r in results if r['max_latency'] is not None]
    print(f'\nservice load (abandon={abandon}): {ok}/400 calls answered right; {unanswered} '
          f'attempts unanswered in 3 s and sent again; max latency '
          f'{max(latencies) * 1000:.0f} ms; {len(set(ids))}/{count} pose outputs')
    assert ids == list(range(count)), f'{count - len(set(ids))} pose messages lost'
    assert res is not None and res.success and same_quaternion(res.values, expected)
    assert ok == 8 * 50, results
    # Every client kept being served: none lost more than a few answers.
    assert all(len(r['lost']) <= 5 for r in results), [r['lost'] for r in results]


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_clean_exit_under_load(ros, start_node, start_process, sig):
    """Eight topics with hostile input at 8 x 100 Hz and a busy service client: exit 0 in 2 s."""
    node = _start_reliable_node(start_node)
    received = ros.collect(PoseStamped, f'{rm.NODE}/out/pose', rm.reliable_qos(10000))
    _wait_node_ready(ros, node, ('pose',))
    pub = start_process(child_command('publish', {
        'topics': list(rm.INPUT_NAMES), 'kind': 'hostile', 'count': 3000, 'rate': 100.0,
        'prefix': 'load'}))
    client = start_process(child_command('client', {'calls': 100000, 'timeout': 1.0}))
    assert ros.spin_until(lambda: len(received) >= 200, 30.0), pub.output()
    assert ros.spin_until(lambda: 'READY' in client.output(), 20.0), client.output()
    ros.spin_for(0.5)
    code, elapsed = node.stop(sig)
    text = node.output()
    assert code == 0, f'exit code {code}:\n{text[-3000:]}'
    assert elapsed < 2.0, f'took {elapsed:.2f} s to exit'
    assert 'Traceback' not in text, text[-3000:]
    print(f'\n{signal.Signals(sig).name} under load: exit {code} in {elapsed:.2f} s')
