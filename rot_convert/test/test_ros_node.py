"""
In-process tests of a real ConverterNode: its callbacks, service handler and parameters.

rclpy is initialised in the test process (the session's ``rclpy_context``); the node is a real
ConverterNode whose callbacks and service handler the tests call directly with real message
objects. Outputs travel over real DDS to a test node in the same process. Expected values come
from scipy's Rotation or are written out by hand.
"""

import math
import time

from geometry_msgs.msg import PoseStamped, QuaternionStamped, Vector3Stamped
import pytest
from rclpy.parameter import Parameter
from rot_convert.ros.lifecycle import StartupError
from rot_convert.ros.throttle import Throttle
from rot_convert_interfaces.srv import ConvertRotation
from scipy.spatial.transform import Rotation

NS = '/inproc'
NODE = f'{NS}/rot_convert'
ROTATION = Rotation.from_euler('xyz', [0.3, -0.5, 1.2])


def _quaternion_msg(q, sec=7, frame='inproc_frame'):
    msg = QuaternionStamped()
    msg.quaternion.x, msg.quaternion.y, msg.quaternion.z, msg.quaternion.w = map(float, q)
    msg.header.stamp.sec, msg.header.frame_id = sec, frame
    return msg


def _deliver(ros, callback, msg, received, timeout=10.0):
    """Call `callback(msg)` until `received` has something (discovery may drop the first)."""
    deadline = time.monotonic() + timeout
    while not received and time.monotonic() < deadline:
        callback(msg)
        ros.spin_until(lambda: received, 0.2)
    return received


def _vec(msg):
    return [msg.vector.x, msg.vector.y, msg.vector.z]


def _diagnostics(node):
    (status,) = node.diagnostics().status
    return status, {kv.key: kv.value for kv in status.values}


def test_a_good_message_reaches_every_output_with_its_header(ros, converter):
    node = converter()
    outs = {name: ros.collect(t, f'{NODE}/out/{name}') for name, t in (
        ('quaternion', QuaternionStamped), ('euler', Vector3Stamped),
        ('rodrigues', Vector3Stamped), ('rotation_vector', Vector3Stamped),
        ('pose', PoseStamped))}
    callback = node.make_callback('quaternion')
    msg = _quaternion_msg(-ROTATION.as_quat())  # the other sign: outputs are canonical
    for received in outs.values():
        assert _deliver(ros, callback, msg, received)
    want_q = ROTATION.as_quat(canonical=True)
    q = outs['quaternion'][-1].quaternion
    assert [q.x, q.y, q.z, q.w] == pytest.approx(want_q, abs=1e-12)
    assert _vec(outs['euler'][-1]) == pytest.approx(ROTATION.as_euler('xyz'), abs=1e-12)
    assert _vec(outs['rotation_vector'][-1]) == pytest.approx(ROTATION.as_rotvec(), abs=1e-12)
    assert _vec(outs['rodrigues'][-1]) == pytest.approx(want_q[:3] / want_q[3], abs=1e-12)
    pose = outs['pose'][-1].pose
    assert (pose.position.x, pose.position.y, pose.position.z) == (0.0, 0.0, 0.0)
    assert all(r[-1].header.frame_id == 'inproc_frame' and r[-1].header.stamp.sec == 7
               for r in outs.values())
    status, values = _diagnostics(node)
    assert values['in/quaternion rejected'] == '0'
    assert int(values['in/quaternion converted']) == int(values['in/quaternion received']) >= 1
    assert values['out/euler published'] == values['in/quaternion converted']
    assert status.message == 'converting'


def test_euler_input_in_degrees_and_a_rotating_convention(ros, converter):
    node = converter(euler_convention='rzyx', input_degrees=True)
    quaternions = ros.collect(QuaternionStamped, f'{NODE}/out/quaternion')
    msg = Vector3Stamped()
    msg.vector.x, msg.vector.y, msg.vector.z = 90.0, 0.0, 0.0  # yaw 90 degrees
    assert _deliver(ros, node.make_callback('euler'), msg, quaternions)
    q = quaternions[-1].quaternion
    half = math.sqrt(0.5)
    assert [q.x, q.y, q.z, q.w] == pytest.approx([0.0, 0.0, half, half], abs=1e-15)


def test_a_rejected_message_publishes_nothing_and_diagnostics_say_why(ros, converter, capfd):
    node = converter(outputs=['euler'])
    euler = ros.collect(Vector3Stamped, f'{NODE}/out/euler')
    callback = node.make_callback('odom')
    from nav_msgs.msg import Odometry

    msg = Odometry()
    msg.pose.pose.orientation.w = 1.0
    msg.pose.pose.position.y = math.nan
    for _ in range(200):
        callback(msg)
    ros.spin_for(0.3)
    assert euler == []
    status, values = _diagnostics(node)
    assert values['in/odom rejected'] == '200' and values['in/odom converted'] == '0'
    assert values['in/odom last rejection'] == 'position is not finite: (0.0, nan, 0.0)'
    assert status.level == status.WARN
    assert status.message == ('200 message(s) rejected, 0 output(s) skipped in the last 1 s; '
                              f'latest: {NODE}/in/odom: position is not finite: (0.0, nan, 0.0)')
    assert _diagnostics(node)[0].message == 'converting'  # nothing new since the last report
    # 200 rejections, one warning line: the throttle let the first through.
    lines = [line for line in capfd.readouterr().err.splitlines() if 'rejected' in line]
    assert len(lines) == 1, lines
    assert f'{NODE}/in/odom: message rejected, nothing published: position is not finite' \
        in lines[0]


def test_an_output_that_cannot_represent_the_rotation_is_skipped_alone(ros, converter, capfd):
    node = converter(outputs=['rodrigues', 'quaternion'])
    quaternions = ros.collect(QuaternionStamped, f'{NODE}/out/quaternion')
    rodrigues = ros.collect(Vector3Stamped, f'{NODE}/out/rodrigues')
    half_turn = _quaternion_msg((1.0, 0.0, 0.0, 0.0))  # 180 degrees: no Gibbs vector
    assert _deliver(ros, node.make_callback('quaternion'), half_turn, quaternions)
    ros.spin_for(0.2)
    assert rodrigues == []
    _, values = _diagnostics(node)
    assert int(values['out/rodrigues skipped']) >= 1
    assert values['out/rodrigues published'] == '0'
    assert 'not representable' in values['out/rodrigues last skip']
    assert values['out/quaternion skipped'] == '0'
    err = capfd.readouterr().err
    assert f'{NODE}/out/rodrigues skipped for a message from {NODE}/in/quaternion' in err


def test_a_non_unit_quaternion_is_converted_with_a_throttled_norm_warning(ros, converter, capfd):
    node = converter(outputs=['quaternion'])
    quaternions = ros.collect(QuaternionStamped, f'{NODE}/out/quaternion')
    callback = node.make_callback('quaternion')
    assert _deliver(ros, callback, _quaternion_msg(2.0 * ROTATION.as_quat()), quaternions)
    for _ in range(50):
        callback(_quaternion_msg(2.0 * ROTATION.as_quat()))
    q = quaternions[-1].quaternion
    assert [q.x, q.y, q.z, q.w] == pytest.approx(ROTATION.as_quat(canonical=True), abs=1e-12)
    lines = [line for line in capfd.readouterr().err.splitlines() if 'norm' in line]
    assert len(lines) == 1 and 'quaternion norm 2 is not 1 (tolerance 0.001); normalised' in \
        lines[0], lines


def test_the_service_handler_wraps_the_core(converter):
    node = converter(euler_convention='rzyx')

    def call(**fields):
        return node._on_convert(ConvertRotation.Request(**fields), ConvertRotation.Response())

    r = call(from_representation='euler', values=[90.0, 0.0, 0.0],
             to_representation='quaternion', degrees=True)  # empty convention: the node's rzyx
    half = math.sqrt(0.5)
    assert r.success and list(r.values) == pytest.approx([0.0, 0.0, half, half], abs=1e-15)
    assert (r.quaternion.z, r.quaternion.w) == pytest.approx((half, half), abs=1e-15)
    assert r.message == '' and r.gimbal_lock is False
    r = call(from_representation='euler', values=[0.2, 90.0, 0.1], to_representation='euler',
             from_convention='sxyz', to_convention='sxyz', degrees=True)
    assert r.success and r.gimbal_lock and r.message.startswith('gimbal lock: ')
    r = call(from_representation='quaternion', values=[0.0, 0.0, 0.0, 0.0],
             to_representation='euler')
    assert not r.success and 'zero' in r.message and list(r.values) == []
    r = call(from_representation='spinor', values=[1.0], to_representation='euler')
    assert not r.success and 'spinor' in r.message


def test_parameter_changes_swap_the_plan_or_are_refused_with_a_reason(converter):
    node = converter()
    results = node.set_parameters([Parameter('euler_convention', value='ZYX')])
    assert results[0].successful and node.settings.euler_convention == 'rzyx'
    results = node.set_parameters([Parameter('euler_convention', value='bogus')])
    assert not results[0].successful and 'bogus' in results[0].reason
    results = node.set_parameters([Parameter('output_degrees', value=True)])
    assert results[0].successful and node.settings.output_degrees is True
    assert node.settings.input_degrees is False
    results = node.set_parameters([Parameter('degrees', value=True)])  # retired (issue 24)
    assert not results[0].successful and 'input_degrees and output_degrees' in results[0].reason
    assert node.settings.output_degrees is True
    assert node.settings.euler_convention == 'rzyx'
    results = node.set_parameters([Parameter('inputs', value=['pose'])])
    assert not results[0].successful


def test_a_bad_start_up_value_is_a_startup_error_naming_it(converter):
    with pytest.raises(StartupError, match=r"'inputs': unknown name\(s\) 'gyro'; accepted: "):
        converter(inputs=['gyro'])
    with pytest.raises(StartupError, match=r"parameter 'input_degrees' .*accepted: true or "):
        converter(input_degrees='yes')
    with pytest.raises(StartupError, match=r"parameter 'degrees': no longer exists"):
        converter(degrees=True)


def test_remap_rules_that_match_nothing_are_named(converter, capfd):
    node = converter()
    found = node.warn_unmatched_remaps([
        'prog', '--ros-args', '-r', '~/in/imu:=/imu/data', '-r', '/nowhere/in/imu:=/x',
        '-r', '__ns:=/elsewhere', '--', '-r', 'not/a/ros/arg:=/y'])
    assert [rule.text for rule, _ in found] == ['/nowhere/in/imu:=/x']
    assert "remap rule '/nowhere/in/imu:=/x' does nothing: /nowhere/in/imu is not a topic" \
        in capfd.readouterr().err
    assert node.warn_unmatched_remaps(['p', '--ros-args', '--remap', f'{NODE}/convert:=/c']) == []


def test_throttle_builds_the_text_only_when_it_prints():
    lines = []

    class Recorder:

        def warning(self, text):
            lines.append(text)

    class Loud:

        def __str__(self):
            raise AssertionError('formatted while suppressed')

    throttle = Throttle(Recorder(), 0.2)
    assert throttle.warning('first %s', 1)
    assert not any(throttle.warning('never %s', Loud()) for _ in range(100))
    time.sleep(0.25)
    assert throttle.warning('again %s', 2)
    assert lines == ['first 1', 'again 2 (100 more since the last shown)']
