"""In-process tests of the node's parameter records, settings validation and the plan."""

import math

import pytest
from rcl_interfaces.msg import ParameterType
from rot_convert import CONVENTIONS
from rot_convert.ros.parameters import (
    check_change,
    DEFAULTS,
    PARAMETER,
    PARAMETERS,
    READ_ONLY,
    Settings,
    SettingsError,
    startup_reason,
)
from rot_convert.ros.plan import Plan
from scipy.spatial.transform import Rotation

ALL_IN = ['pose', 'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'imu', 'odom',
          'transform', 'pose_cov']
ALL_OUT = ['quaternion', 'euler', 'rodrigues', 'rotation_vector', 'pose']


def test_the_records_hold_the_documented_parameters():
    assert [p.name for p in PARAMETERS] == ['euler_convention', 'input_degrees',
                                            'output_degrees', 'continuous', 'inputs', 'outputs']
    assert DEFAULTS == {'euler_convention': 'sxyz', 'input_degrees': False,
                        'output_degrees': False, 'continuous': False,
                        'inputs': ALL_IN, 'outputs': ALL_OUT}
    assert READ_ONLY == ('inputs', 'outputs')
    assert [p.type_name for p in PARAMETERS] == ['string', 'bool', 'bool', 'bool', 'string[]',
                                                 'string[]']
    assert 'REP 103' in PARAMETER['input_degrees'].description
    d = PARAMETER['continuous'].descriptor()
    assert d.type == ParameterType.PARAMETER_BOOL and not d.read_only
    assert 'principal ranges' in d.description and d.additional_constraints == 'true or false'
    d = PARAMETER['inputs'].descriptor()
    assert d.type == ParameterType.PARAMETER_STRING_ARRAY and d.read_only
    assert 'restart' in d.description and d.additional_constraints.endswith(', '.join(ALL_IN))
    d = PARAMETER['euler_convention'].descriptor()
    assert not d.read_only and all(c in d.additional_constraints for c in ('sxyz', 'rzyx', 'ZYX'))


def test_settings_canonicalise_and_keep_order():
    s = Settings.from_values({'euler_convention': 'rpy', 'input_degrees': True,
                              'output_degrees': False,
                              'inputs': ['imu', 'pose', 'imu'], 'outputs': ['euler']})
    assert s == Settings('sxyz', True, False, ('imu', 'pose'), ('euler',))
    assert Settings.from_values(s.values()) == s
    assert Settings.from_values({**DEFAULTS, 'euler_convention': 'ZYX'}).euler_convention == \
        'rzyx'
    assert len(CONVENTIONS) >= 24


@pytest.mark.parametrize('name, value, match', [
    ('euler_convention', 'bogus', r"parameter 'euler_convention': .*bogus"),
    ('euler_convention', '', r'expected a non-empty string.*accepted: .*sxyz'),
    ('euler_convention', 3, r'expected a non-empty string, got 3'),
    ('input_degrees', 'false', r"parameter 'input_degrees': expected true or false, got 'false'"),
    ('output_degrees', 1, r'expected true or false, got 1'),
    ('continuous', 'true', r"parameter 'continuous': expected true or false, got 'true'"),
    ('inputs', ['gyro'], r"unknown name\(s\) 'gyro'; accepted: pose, quaternion"),
    ('inputs', 'imu', r"expected a list of strings, got 'imu'"),
    ('outputs', ['euler', 'matrix'], r"unknown name\(s\) 'matrix'; accepted: quaternion, "),
])
def test_bad_values_are_refused_with_the_parameter_and_the_accepted_values(name, value, match):
    with pytest.raises(SettingsError, match=match) as info:
        Settings.from_values({**DEFAULTS, name: value})
    assert info.value.parameter == name


def test_run_time_changes_are_checked_like_start_up_values():
    check_change('euler_convention', 'szxz')
    check_change('input_degrees', True)
    with pytest.raises(SettingsError, match="'degrees': no longer exists: .* set input_degrees"):
        check_change('degrees', True)
    check_change('qos_overrides./x.subscription.depth', 5)  # not the node's: rclpy's business
    with pytest.raises(SettingsError, match="'inputs': read-only: restart the node"):
        check_change('inputs', ['pose'])
    with pytest.raises(SettingsError, match='expected true or false'):
        check_change('output_degrees', 'yes')
    check_change('continuous', True)
    with pytest.raises(SettingsError, match="'continuous': expected true or false, got 1"):
        check_change('continuous', 1)


def test_start_up_reason_names_the_parameter_and_what_it_accepts():
    text = startup_reason('input_degrees', TypeError('wrong type: string'))
    assert text == ("invalid start-up parameter 'input_degrees' (wrong type: string); accepted: "
                    'true or false')


@pytest.mark.parametrize('convention, scipy_seq', [('sxyz', 'xyz'), ('rzyx', 'ZYX'),
                                                   ('szxz', 'zxz'), ('ryxy', 'YXY')])
@pytest.mark.parametrize('degrees', [False, True])
def test_the_plan_converts_with_its_settings(convention, scipy_seq, degrees):
    settings = Settings.from_values({**DEFAULTS, 'euler_convention': convention,
                                     'input_degrees': degrees})
    plan = Plan.build(settings)
    angles = [0.3, 1.1, -0.4]
    shown = [math.degrees(a) for a in angles] if degrees else angles
    rotation = Rotation.from_euler(scipy_seq, angles)
    q = plan.to_q['euler'](shown)
    assert q == pytest.approx(rotation.as_quat(canonical=True), abs=1e-12)
    assert plan.to_q['quaternion'](list(rotation.as_quat())) == pytest.approx(q, abs=1e-12)
    rotvec = rotation.as_rotvec(degrees=degrees)
    assert plan.to_q['rotation_vector'](list(rotvec)) == pytest.approx(q, abs=1e-12)
    assert set(plan.to_q) == set(ALL_IN) and plan.outputs == ()


@pytest.mark.parametrize('input_degrees, output_degrees', [(False, True), (True, False)])
def test_the_plan_reads_inputs_and_writes_outputs_each_in_its_own_unit(input_degrees,
                                                                       output_degrees):
    """Issue 24: yaw 90 degrees in one unit comes out in the other (hand-derived values)."""
    from rot_convert.ros.plan import from_q

    settings = Settings.from_values({**DEFAULTS, 'input_degrees': input_degrees,
                                     'output_degrees': output_degrees})
    plan = Plan.build(settings)
    yaw_in = 90.0 if input_degrees else math.pi / 2
    q = plan.to_q['euler']([0.0, 0.0, yaw_in])
    assert q == pytest.approx([0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)], abs=1e-15)
    yaw_out = 90.0 if output_degrees else math.pi / 2
    to_euler = from_q('euler', settings.euler_convention, settings.output_degrees)
    assert to_euler(q) == pytest.approx([0.0, 0.0, yaw_out], abs=1e-12)
    assert settings.units() == (f'input {"degrees" if input_degrees else "radians"}, '
                                f'output {"degrees" if output_degrees else "radians"}')
