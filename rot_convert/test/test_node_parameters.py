"""Run-time parameters of the converter node through real rcl_interfaces services."""

import math
import random

from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import DescribeParameters, GetParameters, SetParameters
from rot_convert.testing.ros_messages import stamp, with_stamp
from scipy.spatial.transform import Rotation


pytestmark = pytest.mark.ros

NS = '/rot_convert'
ROTATION = Rotation.from_euler('xyz', [0.3, -0.4, 0.5])


def string_value(text):
    return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=text)


def bool_value(flag):
    return ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=flag)


class Params:
    """SetParameters / GetParameters / DescribeParameters clients of the node under test."""

    def __init__(self, ros, process, node=NS):
        self.ros = ros
        self.set_client = ros.node.create_client(SetParameters, f'{node}/set_parameters')
        self.get_client = ros.node.create_client(GetParameters, f'{node}/get_parameters')
        self.describe_client = ros.node.create_client(DescribeParameters,
                                                      f'{node}/describe_parameters')
        for client in (self.set_client, self.get_client, self.describe_client):
            ros.wait_for_service(client, process)

    def set_value(self, name, value):
        request = SetParameters.Request(parameters=[Parameter(name=name, value=value)])
        response = self.ros.call(self.set_client, request)
        assert response is not None
        return response.results[0]

    def get(self, name):
        response = self.ros.call(self.get_client, GetParameters.Request(names=[name]))
        assert response is not None
        return response.values[0]

    def describe(self, name):
        response = self.ros.call(self.describe_client, DescribeParameters.Request(names=[name]))
        assert response is not None
        return response.descriptors[0]


@pytest.fixture(scope='module')
def node(start_module_node):
    return start_module_node()


@pytest.fixture(scope='module')
def params(module_ros, node):
    return Params(module_ros, node)


@pytest.fixture(scope='module')
def euler_out(module_ros, node):
    return module_ros.collect(Vector3Stamped, f'{NS}/out/euler')


@pytest.fixture(scope='module')
def quaternion_in(module_ros, node):
    return module_ros.node.create_publisher(QuaternionStamped, f'{NS}/in/quaternion', 10)


@pytest.fixture(autouse=True)
def restore_defaults(params):
    yield
    params.set_value('euler_convention', string_value('sxyz'))
    params.set_value('output_degrees', bool_value(False))


def euler_of(ros, publisher, received, rotation=ROTATION):
    msg = QuaternionStamped()
    msg.quaternion.x, msg.quaternion.y, msg.quaternion.z, msg.quaternion.w = (
        float(v) for v in rotation.as_quat())
    sec = stamp(msg)
    assert ros.publish_until(publisher, msg, lambda: with_stamp(received, sec))
    v = with_stamp(received, sec)[0].vector
    return np.array([v.x, v.y, v.z])


def test_descriptors_describe_every_parameter_and_mark_inputs_outputs_read_only(params):
    for name in ('euler_convention', 'input_degrees', 'output_degrees', 'inputs', 'outputs'):
        descriptor = params.describe(name)
        assert descriptor.description, name
        assert descriptor.read_only is (name in ('inputs', 'outputs')), name
    assert 'restart' in params.describe('inputs').description
    assert 'rzyx' in params.describe('euler_convention').additional_constraints
    assert params.describe('euler_convention').type == ParameterType.PARAMETER_STRING
    assert params.describe('outputs').type == ParameterType.PARAMETER_STRING_ARRAY
    assert list(params.get('inputs').string_array_value) == [
        'pose', 'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'imu', 'odom',
        'transform', 'pose_cov']
    assert list(params.get('outputs').string_array_value) == [
        'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'pose']


@pytest.mark.parametrize('spelling,scipy_seq', [('rzyx', 'ZYX'), ('ZYX', 'ZYX'), ('ypr', 'ZYX'),
                                                ('szxz', 'zxz'), ('XYX', 'XYX')])
def test_valid_convention_applies_from_the_next_message(module_ros, params, quaternion_in,
                                                        euler_out, spelling, scipy_seq):
    result = params.set_value('euler_convention', string_value(spelling))
    assert result.successful, result.reason
    assert params.get('euler_convention').string_value == spelling
    np.testing.assert_allclose(euler_of(module_ros, quaternion_in, euler_out),
                               ROTATION.as_euler(scipy_seq), atol=1e-9)


def test_output_degrees_applies_from_the_next_message(
        module_ros, params, quaternion_in, euler_out):
    assert params.set_value('output_degrees', bool_value(True)).successful
    np.testing.assert_allclose(euler_of(module_ros, quaternion_in, euler_out),
                               ROTATION.as_euler('xyz', degrees=True), atol=1e-7)


@pytest.mark.parametrize('name,value,reason', [
    ('euler_convention', string_value('xyzzy'), 'accepted: sxyz'),
    ('euler_convention', string_value(''), 'accepted: sxyz'),
    ('euler_convention', bool_value(True), 'type'),
    ('output_degrees', string_value('yes'), 'type'),
    ('degrees', bool_value(True), 'set input_degrees and output_degrees instead'),
    ('inputs', ParameterValue(type=ParameterType.PARAMETER_STRING_ARRAY,
                              string_array_value=['pose']), 'read-only'),
    ('outputs', ParameterValue(type=ParameterType.PARAMETER_STRING_ARRAY,
                               string_array_value=['euler']), 'read-only'),
])
def test_invalid_value_is_rejected_old_value_stays_node_keeps_converting(
        module_ros, params, quaternion_in, euler_out, node, name, value, reason):
    assert params.set_value('euler_convention', string_value('rzyx')).successful
    before = params.get(name)
    result = params.set_value(name, value)
    assert not result.successful
    assert reason in result.reason
    assert params.get(name) == before
    np.testing.assert_allclose(euler_of(module_ros, quaternion_in, euler_out),
                               ROTATION.as_euler('ZYX'), atol=1e-9)
    assert node.proc.poll() is None


def test_many_changes_while_messages_flow_each_output_matches_one_setting(
        module_ros, params, quaternion_in, euler_out):
    """Every euler output equals the conversion under one of the settings used, never a mix."""
    settings = [('sxyz', False), ('rzyx', True), ('szxz', False), ('rzyx', False)]
    scipy_seq = {'sxyz': 'xyz', 'rzyx': 'ZYX', 'szxz': 'zxz'}
    allowed = [ROTATION.as_euler(scipy_seq[c], degrees=d) for c, d in settings]
    euler_of(module_ros, quaternion_in, euler_out)  # matched now
    start = len(euler_out)
    rng = random.Random(4)
    msg = QuaternionStamped()
    msg.quaternion.x, msg.quaternion.y, msg.quaternion.z, msg.quaternion.w = (
        float(v) for v in ROTATION.as_quat())
    for _ in range(15):
        convention, degrees = rng.choice(settings)
        future_a = params.set_client.call_async(SetParameters.Request(parameters=[
            Parameter(name='euler_convention', value=string_value(convention)),
            Parameter(name='output_degrees', value=bool_value(degrees))]))
        for _ in range(3):
            quaternion_in.publish(msg)
            module_ros.spin_for(0.01)
        module_ros.spin_until(future_a.done, 5.0)
    module_ros.spin_for(0.5)
    got = [np.array([m.vector.x, m.vector.y, m.vector.z]) for m in euler_out[start:]]
    assert len(got) >= 20
    for angles in got:
        assert any(np.allclose(angles, a, atol=1e-7) for a in allowed), angles
    assert not math.isnan(got[-1][0])


@pytest.mark.parametrize('name,value,reason', [
    ('euler_convention', string_value('xyzzy'), 'accepted: sxyz'),  # the node's own check
    ('output_degrees', string_value('yes'), 'type'),  # rclpy's descriptor check
    ('inputs', ParameterValue(type=ParameterType.PARAMETER_STRING_ARRAY,
                              string_array_value=['pose']), 'read-only'),  # rclpy's too
])
def test_a_refused_change_is_logged_as_a_warning_and_counted_in_diagnostics(
        module_ros, params, node, name, value, reason):
    from diagnostic_msgs.msg import DiagnosticArray

    diagnostics = module_ros.collect(DiagnosticArray, '/diagnostics')
    result = params.set_value(name, value)
    assert not result.successful and reason in result.reason

    def refusal_reported():
        for array in diagnostics:
            kv = {v.key: v.value for v in array.status[0].values}
            if name in kv.get('last refused change', '') and \
                    result.reason in kv['last refused change']:
                return kv
        return None

    assert module_ros.spin_until(refusal_reported, 10.0), node.output()[-2000:]
    kv = refusal_reported()
    assert int(kv['parameter changes refused']) >= 1
    warning = [line for line in node.output().splitlines()
               if 'parameter change refused' in line and name in line]
    assert warning and '[WARN]' in warning[-1] and result.reason in warning[-1], warning
