"""
The ~/convert service (rot_convert_interfaces/srv/ConvertRotation) of a real node process.

Expectations come from scipy's Rotation (test-only oracle), never from rot_convert's core.
"""

import math

import numpy as np
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rot_convert.testing import oracles
from rot_convert.testing.asserts import canonical
from rot_convert_interfaces.srv import ConvertRotation
from scipy.spatial.transform import Rotation

pytestmark = pytest.mark.ros

REPRESENTATIONS = ('quaternion', 'matrix', 'euler', 'rodrigues', 'rotation_vector', 'mrp',
                   'axis_angle')
ROTATION = Rotation.from_euler('xyz', [0.3, -0.4, 0.5])


def oracle(rotation, rep, seq='xyz', degrees=False):
    """Return the values of `rotation` in `rep`, from scipy (quaternions: canonical sign)."""
    values = oracles.values_of(rep, rotation, convention=seq, degrees=degrees)
    return canonical(values) if rep == 'quaternion' else values


@pytest.fixture(scope='module')
def node(start_module_node):
    return start_module_node()


@pytest.fixture(scope='module')
def client(module_ros, node):
    client = module_ros.node.create_client(ConvertRotation, '/rot_convert/convert')
    module_ros.wait_for_service(client, node)
    return client


@pytest.fixture
def call(module_ros, client, node):
    def call(from_repr, values, to_repr, from_convention='', to_convention='', degrees=False):
        request = ConvertRotation.Request(
            from_representation=from_repr, from_convention=from_convention,
            values=[float(v) for v in values], to_representation=to_repr,
            to_convention=to_convention, degrees=degrees)
        response = module_ros.call(client, request)
        assert response is not None, node.output()
        assert type(response.success) is bool and type(response.gimbal_lock) is bool
        return response
    return call


def quaternion_of(response):
    q = response.quaternion
    return np.array([q.x, q.y, q.z, q.w])


@pytest.mark.parametrize('to_repr', REPRESENTATIONS)
@pytest.mark.parametrize('from_repr', REPRESENTATIONS)
def test_every_representation_pair(call, from_repr, to_repr):
    response = call(from_repr, oracle(ROTATION, from_repr), to_repr)
    assert response.success, response.message
    assert response.message == ''
    np.testing.assert_allclose(response.values, oracle(ROTATION, to_repr), atol=1e-9)
    np.testing.assert_allclose(quaternion_of(response), oracle(ROTATION, 'quaternion'),
                               atol=1e-12)
    assert response.gimbal_lock is False


CONVENTIONS = [  # (spellings of one convention, scipy's sequence)
    (('sxyz', 'xyz', 'rpy'), 'xyz'),
    (('rzyx', 'ZYX', 'ypr'), 'ZYX'),
    (('szxz', 'zxz'), 'zxz'),
    (('ryxy', 'YXY'), 'YXY'),
    (('sxzy', 'xzy'), 'xzy'),
    (('rzyz', 'ZYZ'), 'ZYZ'),
]
SPELLINGS = [(spelling, seq) for spellings, seq in CONVENTIONS for spelling in spellings]


@pytest.mark.parametrize('spelling,seq', SPELLINGS)
def test_conventions_in_each_spelling(call, spelling, seq):
    to_euler = call('quaternion', oracle(ROTATION, 'quaternion'), 'euler', to_convention=spelling)
    assert to_euler.success, to_euler.message
    np.testing.assert_allclose(to_euler.values, ROTATION.as_euler(seq), atol=1e-9)
    from_euler = call('euler', ROTATION.as_euler(seq), 'matrix', from_convention=spelling)
    assert from_euler.success, from_euler.message
    np.testing.assert_allclose(from_euler.values, ROTATION.as_matrix().ravel(), atol=1e-9)
    np.testing.assert_allclose(quaternion_of(from_euler), oracle(ROTATION, 'quaternion'),
                               atol=1e-12)


def test_euler_to_euler_between_two_conventions_in_degrees(call):
    response = call('euler', ROTATION.as_euler('ZYX', degrees=True), 'euler',
                    from_convention='rzyx', to_convention='szxz', degrees=True)
    assert response.success, response.message
    np.testing.assert_allclose(response.values, ROTATION.as_euler('zxz', degrees=True),
                               atol=1e-7)


@pytest.mark.parametrize('to_repr', ['euler', 'rotation_vector', 'axis_angle', 'matrix'])
def test_degrees_in_and_out(call, to_repr):
    rotation = Rotation.from_euler('ZXZ', [30.0, 60.0, -45.0], degrees=True)
    convention = 'rzxz' if to_repr == 'euler' else ''  # only for euler (as rot-convert)
    response = call('euler', [30.0, 60.0, -45.0], to_repr, from_convention='rzxz',
                    to_convention=convention, degrees=True)
    assert response.success, response.message
    want = oracle(rotation, to_repr, seq='ZXZ', degrees=True)
    np.testing.assert_allclose(response.values, want, atol=1e-7)
    back = call(to_repr, response.values, 'quaternion', from_convention=convention,
                degrees=True)
    np.testing.assert_allclose(back.values, oracle(rotation, 'quaternion'), atol=1e-12)


def test_empty_convention_is_the_nodes_euler_convention(module_ros, call, node):
    angles = ROTATION.as_euler('xyz')
    assert np.allclose(call('euler', angles, 'matrix').values, ROTATION.as_matrix().ravel())
    set_client = module_ros.node.create_client(SetParameters, '/rot_convert/set_parameters')

    def set_convention(spelling):
        value = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=spelling)
        request = SetParameters.Request(parameters=[Parameter(name='euler_convention',
                                                              value=value)])
        assert module_ros.call(set_client, request).results[0].successful

    set_convention('rzyx')
    try:
        response = call('quaternion', oracle(ROTATION, 'quaternion'), 'euler')
        np.testing.assert_allclose(response.values, ROTATION.as_euler('ZYX'), atol=1e-9)
        response = call('euler', ROTATION.as_euler('ZYX'), 'euler', to_convention='sxyz')
        np.testing.assert_allclose(response.values, angles, atol=1e-9)
    finally:
        set_convention('sxyz')


@pytest.mark.parametrize('convention,angles,seq', [
    ('sxyz', [0.3, math.pi / 2, 0.2], 'xyz'),
    ('rzyx', [0.7, -math.pi / 2, -0.1], 'ZYX'),
    ('rzxz', [0.4, 0.0, 0.3], 'ZXZ'),
    ('szyz', [0.4, math.pi, -0.3], 'zyz'),
])
def test_gimbal_lock_is_reported_and_the_angles_still_give_the_rotation(
        call, convention, angles, seq):
    rotation = Rotation.from_euler(seq, angles)
    response = call('quaternion', oracle(rotation, 'quaternion'), 'euler',
                    to_convention=convention)
    assert response.success, response.message
    assert response.gimbal_lock is True
    assert 'gimbal lock' in response.message
    np.testing.assert_allclose(Rotation.from_euler(seq, response.values).as_matrix(),
                               rotation.as_matrix(), atol=1e-12)
    # Only an Euler *output* can be at a lock.
    to_matrix = call('euler', angles, 'matrix', from_convention=convention)
    assert to_matrix.success and to_matrix.gimbal_lock is False and to_matrix.message == ''


def test_near_but_not_at_gimbal_lock_is_not_reported(call):
    rotation = Rotation.from_euler('xyz', [0.3, math.pi / 2 - 1e-3, 0.2])
    response = call('matrix', rotation.as_matrix().ravel(), 'euler')
    assert response.success and response.gimbal_lock is False
    np.testing.assert_allclose(response.values, [0.3, math.pi / 2 - 1e-3, 0.2], atol=1e-9)


BAD_REQUESTS = {
    'unknown from_representation': (('quat', [0.0, 0.0, 0.0, 1.0], 'euler'), {},
                                    "unknown representation 'quat'; accepted: quaternion"),
    'unknown to_representation': (('quaternion', [0.0, 0.0, 0.0, 1.0], 'gibbs'), {},
                                  "unknown representation 'gibbs'"),
    'unknown from_convention': (('euler', [0.1, 0.2, 0.3], 'matrix'),
                                {'from_convention': 'xyzzy'}, "unknown Euler convention 'xyzzy'"),
    'unknown to_convention': (('quaternion', [0.0, 0.0, 0.0, 1.0], 'euler'),
                              {'to_convention': 'XyZ'}, "unknown Euler convention 'XyZ'"),
    'wrong count': (('quaternion', [0.0, 0.0, 1.0], 'euler'), {}, 'expects 4 values, got 3'),
    'no values': (('matrix', [], 'euler'), {}, 'expects 9 values, got 0'),
    'NaN': (('euler', [0.1, math.nan, 0.3], 'quaternion'), {}, 'not finite'),
    'infinity': (('rotation_vector', [math.inf, 0.0, 0.0], 'quaternion'), {}, 'not finite'),
    'zero quaternion': (('quaternion', [0.0, 0.0, 0.0, 0.0], 'euler'), {}, 'zero quaternion'),
    '180 degrees to rodrigues': (('axis_angle', [0.0, 0.0, 1.0, 180.0], 'rodrigues'),
                                 {'degrees': True}, 'not representable'),
    'non-orthonormal matrix': (('matrix', [1, 0, 0, 0, 2, 0, 0, 0, 1], 'quaternion'), {},
                               'not orthonormal'),
    'reflection matrix': (('matrix', [1, 0, 0, 0, 1, 0, 0, 0, -1], 'quaternion'), {},
                          'reflection'),
}


@pytest.mark.parametrize('case', list(BAD_REQUESTS))
def test_bad_request_fails_cleanly_and_the_next_good_one_succeeds(call, node, case):
    args, kwargs, words = BAD_REQUESTS[case]
    response = call(*args, **kwargs)
    assert response.success is False
    assert words in response.message
    assert list(response.values) == []
    assert list(quaternion_of(response)) == [0.0, 0.0, 0.0, 1.0]
    assert response.gimbal_lock is False
    good = call('rotation_vector', [0.0, 0.0, math.pi / 2], 'quaternion')
    assert good.success
    np.testing.assert_allclose(good.values, [0, 0, math.sqrt(0.5), math.sqrt(0.5)], atol=1e-15)
    assert node.proc.poll() is None
    assert 'Traceback' not in node.output()


# -- the service refuses what the command line refuses, for the same reason (issue 24) ---------

SAME_AS_CLI = [
    # (from, values, to, from_convention, to_convention, degrees): each refused by both.
    ('quaternion', [0.0, 0.0, 0.0, 1.0], 'matrix', '', 'rzyx', False),
    ('rotation_vector', [0.0, 0.0, 0.5], 'euler', 'sxyz', '', False),
    ('axis_angle', [0.0, 0.0, 1.0, 0.5], 'quaternion', 'rzyx', 'rzyx', False),
    ('quat', [0.0, 0.0, 0.0, 1.0], 'euler', '', '', False),
    ('euler', [0.1, 0.2, 0.3], 'eulr', '', '', False),
    ('quaternion', [0.0, 0.0, 0.0, 1.0], 'euler', '', 'xyZ', False),
    ('euler', [0.1, 0.2, 0.3], 'matrix', 'nope', '', False),
    ('quaternion', [0.0, 0.0, 1.0], 'euler', '', '', False),
    ('quaternion', [0.0, 0.0, 0.0, 0.0], 'euler', '', '', False),
    ('axis_angle', [0.0, 0.0, 1.0, 180.0], 'rodrigues', '', '', True),
]


def _cli_reason(from_repr, values, to_repr, from_convention, to_convention, degrees):
    """Run rot-convert with the same request; return its exit code and the reason it gives."""
    import subprocess
    import sys

    from rot_convert.testing.processes import process_env

    args = [from_repr, to_repr, *map(repr, values)]
    if from_convention:
        args += ['--from-convention', from_convention]
    if to_convention:
        args += ['--to-convention', to_convention]
    if degrees:
        args.append('--degrees')
    done = subprocess.run([sys.executable, '-m', 'rot_convert.cli', *args], capture_output=True,
                          text=True, env=process_env(), timeout=60)
    last = done.stderr.strip().splitlines()[-1]
    for prefix in ('rot-convert: ', 'error: '):
        last = last.removeprefix(prefix)
    return done.returncode, done.stdout, last


@pytest.mark.parametrize('request_fields', SAME_AS_CLI, ids=lambda r: f'{r[0]}-{r[2]}')
def test_the_service_and_the_command_line_refuse_alike_with_the_same_reason(call,
                                                                            request_fields):
    from_repr, values, to_repr, from_convention, to_convention, degrees = request_fields
    response = call(from_repr, values, to_repr, from_convention=from_convention,
                    to_convention=to_convention, degrees=degrees)
    code, out, reason = _cli_reason(*request_fields)
    assert (code, out) == (2, '')
    assert response.success is False
    assert response.message == reason
