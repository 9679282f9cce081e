"""
Reliability of the converter node and its ~/convert service (issue 7): hostile input, faults, load.

Real processes and real DDS only: the node is `python -m rot_convert --ros-args ...`; publishers
and service clients are separate processes (reliability_util.py's child modes) so they keep their
rate; the test process collects and checks outputs. Subscriptions are switched to reliable, deep
queues with the QoS overrides, so every loss is the node's, not the transport's. Every wait is
bounded.
"""

import math
import signal
import time

from geometry_msgs.msg import PoseStamped, QuaternionStamped, Vector3Stamped
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.qos import ReliabilityPolicy
import reliability_util as ru

from rot_convert import convert, parse_convention
from rot_convert_interfaces.srv import ConvertRotation

pytestmark = pytest.mark.ros

OUT_TYPES = {'quaternion': QuaternionStamped, 'euler': Vector3Stamped,
             'rodrigues': Vector3Stamped, 'rotation_vector': Vector3Stamped,
             'pose': PoseStamped}


def _start_reliable_node(start_node, *extra):
    node = start_node(*ru.node_args_reliable(), *extra)
    return node


def _collect_outputs(ros, names=ru.OUTPUT_NAMES):
    qos = ru.reliable_qos(10000)
    return {name: ros.collect(OUT_TYPES[name], f'{ru.NODE}/out/{name}', qos) for name in names}


def _wait_node_ready(ros, node, names=ru.OUTPUT_NAMES):
    for name in names:
        assert ros.wait_for_publishers(f'{ru.NODE}/out/{name}', timeout=20.0), node.output()
    ros.spin_for(0.5)


def _start_child(start_process, mode, spec, ready_timeout=30.0):
    child = start_process(ru.child_command(mode, spec))
    return child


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
    floats = ru.msg_floats(msg)
    bad = [(path, v) for path, v in floats if not math.isfinite(v)]
    assert not bad, f'~/out/{name} published non-finite {bad}'
    if name in ('quaternion', 'pose'):
        q = _orientation(name, msg)
        ru.check_quaternion(q, f'~/out/{name}')
        assert ru.quaternions_close(q, q_expected, 1e-9), (name, q, q_expected)
        if name == 'pose':
            p = msg.pose.position
            want = position if position is not None else (0.0, 0.0, 0.0)
            assert (p.x, p.y, p.z) == tuple(want), ((p.x, p.y, p.z), want)
        return
    values = _vector(msg)
    rep = name
    proper = parse_convention(convention).proper
    ru.check_result(rep, values, proper=proper, degrees=degrees)
    q = convert(list(values), rep, 'quaternion', from_convention=convention,
                degrees=degrees and rep in ('euler', 'rotation_vector'))
    assert ru.quaternions_close(q, q_expected, 1e-6), (name, values, q, q_expected)


def _expectations(names, count, prefix, convention, degrees):
    """frame_id -> (input name, expected quaternion or None, position) for every message sent."""
    table = {}
    for name in names:
        for i in range(count):
            msg = ru.build_message(name, i, f'{prefix}.{name}')
            q = ru.expected_quaternion(name, msg, convention, degrees)
            _, position = ru.message_fields(name, msg)
            table[msg.header.frame_id] = (name, q, position, msg.header.stamp)
    return table


@pytest.mark.parametrize('convention,degrees', [('sxyz', False), ('rzxz', True)])
def test_hostile_messages_on_every_input_topic(ros, start_node, start_process, convention,
                                               degrees):
    """
    NaN, inf, 1e308, max-float, zero, -0.0 and subnormal fields, interleaved with good messages
    at 8 x 150 msg/s: the node stays up, publishes only finite, valid values, and converts every
    good message exactly once on every output (rodrigues: all but 180-degree rotations).
    """
    count, rate = 240, 150.0
    node = _start_reliable_node(start_node, '-p', f'euler_convention:={convention}',
                                '-p', f'degrees:={str(degrees).lower()}')
    outputs = _collect_outputs(ros)
    _wait_node_ready(ros, node)
    prefix = f'hostile.{convention}'
    table = _expectations(ru.INPUT_NAMES, count, prefix, convention, degrees)
    # Two publisher processes (four topics each) keep near their rate on two cores.
    pubs = [start_process(ru.child_command('publish', {
        'topics': list(group), 'kind': 'hostile', 'count': count, 'rate': rate,
        'prefix': prefix, 'linger': 3.0})) for group in (ru.INPUT_NAMES[:4], ru.INPUT_NAMES[4:])]
    good = {fid for fid, (_, q, _, _) in table.items() if q is not None}
    assert len(good) > count * 8 * 0.55, 'the mix is mostly good messages'
    # Every NaN or inf field in orientation or position is a rejected message.
    for fid, (name, q, _position, _) in table.items():
        i = int(fid.rsplit('/', 1)[1])
        msg = ru.build_message(name, i, fid.rsplit('/', 1)[0])
        if any(not math.isfinite(v) for _, v in ru.msg_floats(msg)):
            assert q is None, f'oracle thinks {fid} is good'

    def done():
        return all(len(outputs[n]) >= len(good) for n in ('quaternion', 'pose'))

    ros.spin_until(lambda: done() or all(p.proc.poll() is not None for p in pubs), 60.0)
    ros.spin_until(done, 20.0)
    ros.spin_for(1.0)  # anything extra (duplicates, outputs for bad messages) shows up now
    for p in pubs:
        assert p.wait(20.0) == 0, p.output()
        result = ru.child_result(p)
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
    print(f'\nhostile[{convention}, degrees={degrees}]: {len(table)} in '
          f'({len(good)} good), outputs ' + ', '.join(f'{n} {len(m)}'
                                                       for n, m in outputs.items()))


def test_qos_override_makes_the_subscription_reliable(ros, start_node):
    """The documented override syntax takes effect (the remote endpoint reports RELIABLE)."""
    node = start_node(*ru.node_args_reliable(inputs=('pose',), outputs=()))
    topic = f'{ru.NODE}/in/pose'
    assert ros.spin_until(lambda: ros.node.get_subscriptions_info_by_topic(topic), 20.0), \
        node.output()
    info = ros.node.get_subscriptions_info_by_topic(topic)
    assert [i.qos_profile.reliability for i in info] == [ReliabilityPolicy.RELIABLE]
    other = ros.node.get_subscriptions_info_by_topic(f'{ru.NODE}/in/quaternion')
    assert [i.qos_profile.reliability for i in other] == [ReliabilityPolicy.BEST_EFFORT]


def test_publisher_killed_and_restarted_conversion_resumes(ros, start_node, start_process):
    node = _start_reliable_node(start_node)
    received = ros.collect(PoseStamped, f'{ru.NODE}/out/pose', ru.reliable_qos(10000))
    _wait_node_ready(ros, node, ('pose',))
    for round_ in range(3):
        prefix = f'restart{round_}'
        pub = start_process(ru.child_command('publish', {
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
    client = ros.node.create_client(ConvertRotation, f'{ru.NODE}/convert')
    req, expected = ru.good_request(1)
    res = ros.call(client, req)
    assert res is not None and res.success and ru.quaternions_close(res.values, expected)


SETTINGS_CYCLE = (('sxyz', False), ('rzyx', False), ('rzyx', True), ('sxyz', True))


def _param(name, value):
    if isinstance(value, bool):
        pv = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=value)
    else:
        pv = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=value)
    return Parameter(name=name, value=pv)


def _setting_of_euler_output(values):
    """Index into SETTINGS_CYCLE of the one setting that explains ~/out/euler, or a list."""
    q = convert(list(ru.PARAM_QUATERNION_ANGLES), 'euler', 'quaternion')
    matches = []
    for k, (conv, deg) in enumerate(SETTINGS_CYCLE):
        want = convert(q, 'quaternion', 'euler', to_convention=conv, degrees=deg)
        if max(abs(a - b) for a, b in zip(values, want, strict=True)) < 1e-9:
            matches.append(k)
    return matches


def _setting_of_quaternion_output(q):
    matches = []
    for k, (conv, deg) in enumerate(SETTINGS_CYCLE):
        want = convert(list(ru.PARAM_EULER_VALUES), 'euler', 'quaternion', from_convention=conv,
                       degrees=deg)
        if ru.quaternions_close(q, want, 1e-9):
            matches.append(k)
    return matches


def test_parameters_changed_100_times_while_messages_flow(ros, start_node, start_process):
    """
    100 SetParameters calls (euler_convention and degrees in turn, through the four settings of
    SETTINGS_CYCLE) while ~/in/quaternion and ~/in/euler flow at 250 Hz each.

    ~/in/quaternion carries one fixed rotation and ~/in/euler fixed numbers; each setting gives a
    different ~/out/euler for the first and a different ~/out/quaternion for the second, so every
    output names the one setting it was converted with. The euler numbers sent on ~/in/euler
    must come back unchanged on ~/out/euler: input side and output side of one setting. No
    message is lost, and settings are never seen going backwards.
    """
    node = _start_reliable_node(start_node)
    euler_out = ros.collect(Vector3Stamped, f'{ru.NODE}/out/euler', ru.reliable_qos(10000))
    quat_out = ros.collect(QuaternionStamped, f'{ru.NODE}/out/quaternion',
                           ru.reliable_qos(10000))
    _wait_node_ready(ros, node, ('euler', 'quaternion'))
    client = ros.node.create_client(SetParameters, f'{ru.NODE}/set_parameters')
    assert ros.spin_until(client.service_is_ready, 20.0)
    rate, count = 250.0, 2500
    pub = start_process(ru.child_command('publish', {
        'topics': ['quaternion', 'euler'], 'kind': 'params', 'count': count, 'rate': rate,
        'prefix': 'params', 'linger': 2.0}))
    assert ros.spin_until(lambda: len(euler_out) >= 20, 30.0), pub.output()
    state = 0
    started = time.monotonic()
    for k in range(100):
        nxt = (state + 1) % 4
        conv, deg = SETTINGS_CYCLE[nxt]
        param = _param('euler_convention', conv) if k % 2 == 0 else _param('degrees', deg)
        res = ros.call(client, SetParameters.Request(parameters=[param]))
        assert res is not None and res.results[0].successful, res
        state = nxt
        ros.spin_for(0.03)  # a few messages per setting
    change_seconds = time.monotonic() - started
    assert pub.proc.poll() is None, 'the publisher ended before the changes did'
    assert ros.spin_until(lambda: pub.proc.poll() is not None, 30.0)
    result = ru.child_result(pub)
    assert result and result['per_topic'] == {'quaternion': count, 'euler': count}, pub.output()

    def complete():
        return len(euler_out) >= 2 * count and len(quat_out) >= 2 * count

    ros.spin_until(complete, 20.0)
    ros.spin_for(0.5)
    assert node.proc.poll() is None and 'Traceback' not in node.output(), node.output()
    q_fixed = convert(list(ru.PARAM_QUATERNION_ANGLES), 'euler', 'quaternion')
    checks = {
        # (output, input) -> the setting an output names, as a list of candidates
        ('euler', 'quaternion'): lambda m: _setting_of_euler_output(_vector(m)),
        ('quaternion', 'euler'):
            lambda m: _setting_of_quaternion_output(_orientation('quaternion', m)),
        ('euler', 'euler'): lambda m: (
            [None] if max(abs(a - b) for a, b in zip(_vector(m), ru.PARAM_EULER_VALUES,
                                                     strict=True)) < 1e-9 else []),
        ('quaternion', 'quaternion'): lambda m: (
            [None] if ru.quaternions_close(_orientation('quaternion', m), q_fixed) else []),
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
            assert len(sequence) >= 60, f'~/out/{out_name}: only {len(sequence)} settings seen'
            assert sequence[-1] == state, (sequence[-1], state)
            print(f'\n~/out/{out_name} from ~/in/{in_name}: {len(rows)} outputs, '
                  f'{len(sequence) - 1} setting changes seen of 100 applied in '
                  f'{change_seconds:.1f} s')
    assert not problems, f'{len(problems)} outputs match no single setting: {problems[:3]}'
