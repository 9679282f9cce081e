"""
Start-up and shut-down of the converter node: parameters, params files, QoS overrides, names.

Each test starts its own node process with its own --ros-args.
"""

import math
import signal
import textwrap

from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rot_convert.testing.processes import package_file, process_env
from rot_convert.testing.ros_messages import stamp, with_stamp
from rot_convert_interfaces.srv import ConvertRotation
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import Imu

pytestmark = pytest.mark.ros

CONFIG = package_file('config', 'converter.yaml')


def convert_one(ros, in_topic, out_topic, msg_type=QuaternionStamped, timeout=15.0):
    """Publish an identity rotation on in_topic until out_topic (Vector3Stamped) answers."""
    received = ros.collect(Vector3Stamped, out_topic)
    publisher = ros.node.create_publisher(msg_type, in_topic, 10)
    msg = msg_type()
    if msg_type is Imu:
        msg.orientation.w = 1.0
    else:
        msg.quaternion.w = 1.0
    sec = stamp(msg)
    return ros.publish_until(publisher, msg, lambda: with_stamp(received, sec), timeout)


@pytest.mark.parametrize('args,words', [
    (('-p', 'euler_convention:=xyzzy'), ("'euler_convention'", "'xyzzy'", 'accepted', 'rzyx')),
    (('-p', 'input_degrees:=maybe'), ("'input_degrees'", 'true or false')),
    (('-p', 'degrees:=true'), ("'degrees'", 'no longer exists',
                               'set input_degrees and output_degrees instead')),
    (('-p', 'degrees:=false'), ("'degrees'", 'no longer exists')),
    (('-p', 'inputs:=[pose, gyro]'), ("'inputs'", "'gyro'", 'accepted', 'transform')),
    (('-p', 'outputs:=[euler, matrix]'), ("'outputs'", "'matrix'", 'rotation_vector')),
    (('-p', 'inputs:=imu'), ("'inputs'", 'a list of names from')),
    (('-p', 'qos_overrides./rot_convert/in/imu.subscription.reliability:=sometimes'),
     ('/rot_convert/in/imu', 'reliability', 'best_effort')),
])
def test_bad_start_up_parameter_exits_non_zero_naming_it_and_the_accepted_values(
        start_node, args, words):
    node = start_node(*args)
    code = node.wait(20.0)
    output = node.output()
    assert code not in (None, 0), output
    for word in words:
        assert word in output, output
    assert 'Traceback' not in output
    assert 'converting' not in output  # logged only once the subscriptions exist


def test_bad_value_in_a_params_file_exits_non_zero(start_node, tmp_path):
    params = tmp_path / 'bad.yaml'
    params.write_text('/**:\n  ros__parameters:\n    euler_convention: zyz_please\n')
    node = start_node('--params-file', str(params))
    assert node.wait(20.0) not in (None, 0), node.output()
    assert "'euler_convention'" in node.output() and 'szyz' in node.output()


def test_unknown_executor_exits_non_zero(start_node):
    node = start_node(env=process_env(ROT_CONVERT_EXECUTOR='threads'))
    assert node.wait(20.0) not in (None, 0), node.output()
    assert 'single, events' in node.output()


def test_shipped_params_file_starts_the_node_with_its_values(ros, start_node):
    from rcl_interfaces.srv import GetParameters

    node = start_node('--params-file', str(CONFIG), '-p', 'euler_convention:=rzyx')
    client = ros.node.create_client(GetParameters, '/rot_convert/get_parameters')
    ros.wait_for_service(client, node)
    names = ['euler_convention', 'input_degrees', 'inputs', 'outputs']
    response = ros.call(client, GetParameters.Request(names=names))
    assert response.values[0].string_value == 'rzyx'  # -p after the file wins
    assert response.values[1].bool_value is False
    assert list(response.values[2].string_array_value) == [
        'pose', 'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'imu', 'odom',
        'transform', 'pose_cov']
    assert list(response.values[3].string_array_value) == [
        'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'pose']
    assert convert_one(ros, '/rot_convert/in/quaternion', '/rot_convert/out/euler'), node.output()


def _endpoint_qos(ros, topic, kind):
    return ros.endpoint_qos(topic, kind, node_name='rot_convert')[0]


QOS_FILE = textwrap.dedent("""\
    /**:
      ros__parameters:
        qos_overrides:
          /rot_convert/in/pose:
            subscription:
              reliability: reliable
          /rot_convert/out/quaternion:
            publisher:
              reliability: best_effort
          /rot_convert/in/imu:
            subscription:
              reliability: reliable
              depth: 50
          /rot_convert/out/euler:
            publisher:
              durability: transient_local
        # The flat spelling of the same kind of key works too.
        qos_overrides./rot_convert/in/euler.subscription.reliability: reliable
    """)


def test_qos_defaults_and_overrides_from_a_params_file(ros, start_node, tmp_path):
    params = tmp_path / 'qos.yaml'
    params.write_text(QOS_FILE)
    node = start_node('--params-file', str(params))
    # Defaults where nothing is overridden (topics created before and after overridden ones):
    # subscriptions best effort, publishers reliable.
    for topic in ('quaternion', 'rodrigues', 'rotation_vector', 'odom', 'transform'):
        default_sub = _endpoint_qos(ros, f'/rot_convert/in/{topic}', 'subscription')
        assert default_sub.reliability == ReliabilityPolicy.BEST_EFFORT, topic
        assert default_sub.durability == DurabilityPolicy.VOLATILE, topic
    for topic in ('rodrigues', 'rotation_vector', 'pose'):
        default_pub = _endpoint_qos(ros, f'/rot_convert/out/{topic}', 'publisher')
        assert default_pub.reliability == ReliabilityPolicy.RELIABLE, topic
        assert default_pub.durability == DurabilityPolicy.VOLATILE, topic
    assert _endpoint_qos(ros, '/rot_convert/in/pose', 'subscription').reliability == \
        ReliabilityPolicy.RELIABLE
    assert _endpoint_qos(ros, '/rot_convert/out/quaternion', 'publisher').reliability == \
        ReliabilityPolicy.BEST_EFFORT
    # The overrides, as DDS discovery reports them.
    imu = _endpoint_qos(ros, '/rot_convert/in/imu', 'subscription')
    assert imu.reliability == ReliabilityPolicy.RELIABLE, node.output()
    assert _endpoint_qos(ros, '/rot_convert/in/euler', 'subscription').reliability == \
        ReliabilityPolicy.RELIABLE
    euler = _endpoint_qos(ros, '/rot_convert/out/euler', 'publisher')
    assert euler.durability == DurabilityPolicy.TRANSIENT_LOCAL
    # And in behaviour: a transient-local subscriber that joins late still gets the last euler.
    assert convert_one(ros, '/rot_convert/in/imu', '/rot_convert/out/euler', Imu), node.output()
    late = ros.collect(Vector3Stamped, '/rot_convert/out/euler',
                       QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                  durability=DurabilityPolicy.TRANSIENT_LOCAL))
    assert ros.spin_until(lambda: late, 10.0), node.output()
    from rcl_interfaces.srv import GetParameters

    client = ros.node.create_client(GetParameters, '/rot_convert/get_parameters')
    response = ros.call(client, GetParameters.Request(
        names=['qos_overrides./rot_convert/in/imu.subscription.depth']))
    assert response.values[0].integer_value == 50


def test_namespace_node_name_and_remap(ros, start_node):
    node = start_node('-r', '__ns:=/robot1', '-r', '__node:=converter1',
                      '-r', '~/in/imu:=/imu/data', '-p', 'outputs:=[euler]')
    assert convert_one(ros, '/imu/data', '/robot1/converter1/out/euler', Imu), node.output()
    client = ros.node.create_client(ConvertRotation, '/robot1/converter1/convert')
    response = ros.call(client, ConvertRotation.Request(
        from_representation='euler', values=[0.0, 0.0, 90.0], to_representation='quaternion',
        degrees=True), timeout=15.0)
    assert response is not None and response.success, node.output()
    assert ros.node.count_publishers('/robot1/converter1/out/quaternion') == 0


@pytest.mark.parametrize('executor', ['single', 'events'])
@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_clean_exit_on_signal(ros, start_node, sig, executor):
    node = start_node(env=process_env(ROT_CONVERT_EXECUTOR=executor))
    assert convert_one(ros, '/rot_convert/in/quaternion', '/rot_convert/out/euler'), node.output()
    client = ros.node.create_client(ConvertRotation, '/rot_convert/convert')
    response = ros.call(client, ConvertRotation.Request(
        from_representation='quaternion', values=[0.0, 0.0, 0.0, 1.0],
        to_representation='matrix'))
    assert response is not None and response.success, node.output()
    code, elapsed = node.stop(sig)
    output = node.output()
    assert code == 0, output
    assert elapsed < 2.0, output
    assert 'Traceback' not in output


def test_proper_euler_convention_in_degrees_on_the_topics(ros, start_node):
    node = start_node('-p', 'euler_convention:=rzxz', '-p', 'input_degrees:=true',
                      '-p', 'output_degrees:=true')
    angles = [30.0, 60.0, -45.0]
    rotation = Rotation.from_euler('ZXZ', angles, degrees=True)
    outs = {name: ros.collect(t, f'/rot_convert/out/{name}') for name, t in (
        ('quaternion', QuaternionStamped), ('euler', Vector3Stamped),
        ('rotation_vector', Vector3Stamped), ('rodrigues', Vector3Stamped))}
    publisher = ros.node.create_publisher(Vector3Stamped, '/rot_convert/in/euler', 10)
    msg = Vector3Stamped()
    msg.vector.x, msg.vector.y, msg.vector.z = angles
    sec = stamp(msg, 'zxz_frame')
    assert ros.publish_until(
        publisher, msg, lambda: all(with_stamp(r, sec) for r in outs.values())), node.output()
    got = {name: with_stamp(r, sec)[0] for name, r in outs.items()}
    q = got['quaternion'].quaternion
    want_q = rotation.as_quat()
    want_q = -want_q if want_q[3] < 0 else want_q
    np.testing.assert_allclose([q.x, q.y, q.z, q.w], want_q, atol=1e-12)

    def vec(m):
        return [m.vector.x, m.vector.y, m.vector.z]

    np.testing.assert_allclose(vec(got['euler']), angles, atol=1e-9)
    np.testing.assert_allclose(vec(got['rotation_vector']), rotation.as_rotvec(degrees=True),
                               atol=1e-9)
    rotvec = rotation.as_rotvec()
    angle = np.linalg.norm(rotvec)
    np.testing.assert_allclose(vec(got['rodrigues']), rotvec / angle * np.tan(angle / 2),
                               atol=1e-12)  # dimensionless: degrees do not apply
    assert all(m.header.frame_id == 'zxz_frame' for m in got.values())


def test_input_in_radians_output_in_degrees(ros, start_node):
    """Issue 24: a REP 103 topic in radians shown in degrees (input_degrees false, the default)."""
    node = start_node('-p', 'output_degrees:=true')
    outs = {name: ros.collect(Vector3Stamped, f'/rot_convert/out/{name}')
            for name in ('euler', 'rotation_vector')}
    publisher = ros.node.create_publisher(Vector3Stamped, '/rot_convert/in/euler', 10)
    msg = Vector3Stamped()
    msg.vector.x, msg.vector.y, msg.vector.z = 0.0, 0.0, math.pi / 2  # yaw 90 degrees, radians
    sec = stamp(msg, 'units')
    assert ros.publish_until(
        publisher, msg, lambda: all(with_stamp(r, sec) for r in outs.values())), node.output()
    for name in outs:  # hand-derived: yaw 90 degrees; the rotation vector is 90 degrees about z
        v = with_stamp(outs[name], sec)[0].vector
        np.testing.assert_allclose([v.x, v.y, v.z], [0.0, 0.0, 90.0], atol=1e-9)
