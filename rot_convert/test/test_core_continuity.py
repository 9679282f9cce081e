"""
continuous() and ContinuityState (issue #15): each output row checked against an oracle.

Every output row is compared with its input row through scipy's Rotation (an independent
implementation): the same rotation, matrices equal to 1e-12. Expected continuous values are the
smooth paths the inputs were generated from, or derived by hand.

"""

import math

from hypothesis import assume, given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from rot_convert import ContinuityState, continuous, ConversionError, convert
from rot_convert.testing import oracles, samples
from rot_convert.testing.asserts import assert_same_rotation
from scipy.spatial.transform import Rotation

SAME = 1e-12
TRANSFORMS3D = samples.TF_SPELLINGS  # sxyz ... rzyz
SCIPY = tuple(oracles.scipy_sequence(c) for c in TRANSFORMS3D)  # xyz ... ZYZ


def assert_same_rotations(out, rows, representation, convention='sxyz', degrees=False):
    """Assert row i of ``out`` is the rotation of row i of ``rows`` (the oracle's matrices)."""
    assert np.shape(out) == np.shape(rows)
    want = oracles.matrix_of(representation, np.atleast_2d(rows), convention, degrees)
    assert_same_rotation(representation, np.atleast_2d(out), want, convention, degrees, tol=SAME)


def steps(rows):
    """Return the Euclidean distance between consecutive rows."""
    return np.linalg.norm(np.diff(np.asarray(rows, dtype=float), axis=0), axis=1)


# ----------------------------------------------------------------------------------------------
# The scenarios of issue #15.

@pytest.mark.parametrize('degrees', [False, True])
@pytest.mark.parametrize('spelling, yaw', [('sxyz', 2), ('rpy', 2), ('xyz', 2), ('rzyx', 0),
                                           ('ZYX', 0), ('ypr', 0)])
def test_ten_turns_of_yaw(spelling, yaw, degrees):
    step = 1.0 if degrees else math.radians(1.0)
    angle = np.arange(3601) * step
    smooth = np.zeros((3601, 3))
    smooth[:, yaw] = angle
    quats = Rotation.from_euler(oracles.scipy_sequence(spelling), smooth,
                                degrees=degrees).as_quat()
    rows = convert(quats, 'quaternion', 'euler', to_convention=spelling, degrees=degrees)
    assert np.abs(rows).max() <= (180.0 if degrees else math.pi)  # canonical: it wraps
    out = continuous(rows, 'euler', convention=spelling, degrees=degrees)
    assert_same_rotations(out, rows, 'euler', spelling, degrees)
    assert (np.diff(out[:, yaw]) > 0.0).all()  # monotonic
    assert out[-1, yaw] == pytest.approx(3600.0 if degrees else 20.0 * math.pi, abs=1e-9)
    assert (steps(out) <= step + 1e-9).all()
    np.testing.assert_allclose(out, smooth, rtol=0, atol=1e-9)


def lock_path(convention):
    """Return the 2001-sample smooth path (degrees) whose middle angle crosses the lock at 1000."""
    t = np.linspace(0.0, 1.0, 2001)
    proper = oracles.is_proper_convention(convention)
    middle = (170.0 if proper else 80.0) + 20.0 * t
    path = np.column_stack([10.0 + 5.0 * t, middle, -20.0 + 3.0 * t])
    assert path[1000, 1] in (90.0, 180.0)  # one sample exactly at the lock
    return path


@pytest.mark.parametrize('spelling', TRANSFORMS3D + SCIPY)
def test_path_through_gimbal_lock(spelling):
    smooth = np.radians(lock_path(spelling))
    quats = Rotation.from_euler(oracles.scipy_sequence(spelling), smooth).as_quat()
    rows = convert(quats, 'quaternion', 'euler', to_convention=spelling)
    out = continuous(rows, 'euler', convention=spelling)
    assert_same_rotations(out, rows, 'euler', spelling)
    if len(spelling) == 4:  # a second, independent oracle: transforms3d's euler2mat
        for index in (0, 999, 1000, 1001, 2000):
            np.testing.assert_allclose(oracles.transforms3d_euler_matrix(out[index], spelling),
                                       oracles.transforms3d_euler_matrix(rows[index], spelling),
                                       rtol=0, atol=SAME)
    away = np.ones(len(smooth), dtype=bool)
    away[1000] = False
    np.testing.assert_allclose(out[away], smooth[away], rtol=0, atol=1e-9)
    one_step = np.linalg.norm(smooth[1001] - smooth[1000])
    assert np.linalg.norm(out[1000] - smooth[1000]) <= one_step
    # The canonical input does jump (second solution past the lock), the output does not.
    assert steps(rows).max() > 1.0
    assert steps(out).max() <= 2.0 * one_step


def test_path_through_gimbal_lock_in_degrees_both_spellings_agree():
    smooth = lock_path('sxyz')
    quats = Rotation.from_euler('xyz', smooth, degrees=True).as_quat()
    results = []
    for spelling in ('sxyz', 'xyz', 'rpy'):
        rows = convert(quats, 'quaternion', 'euler', to_convention=spelling, degrees=True)
        out = continuous(rows, 'euler', convention=spelling, degrees=True)
        assert_same_rotations(out, rows, 'euler', spelling, degrees=True)
        results.append(out)
    away = np.arange(2001) != 1000
    np.testing.assert_allclose(results[0][away], smooth[away], rtol=0, atol=1e-7)
    np.testing.assert_allclose(results[1], results[0], rtol=0, atol=1e-12)


def smooth_quaternions(count=500, seed=7):
    """Return a smooth unit-quaternion path (dot of neighbours > 0, first w > 0), by hand."""
    axis = samples.random_unit_vectors(1, seed)
    half = np.linspace(0.1, 6.0, count)  # more than a full turn: w changes sign
    return samples.quaternions_from_axis_angle(np.repeat(axis, count, axis=0), 2.0 * half)


def test_quaternion_random_sign_flips():
    smooth = smooth_quaternions()
    rng = np.random.default_rng(3)
    flips = np.where(rng.random(len(smooth)) < 0.5, -1.0, 1.0)
    rows = smooth * flips[:, None] * 3.0  # and not unit
    out = continuous(rows, 'quaternion')
    np.testing.assert_allclose(out, smooth, rtol=0, atol=1e-15)
    assert (np.einsum('ij,ij->i', out[1:], out[:-1]) >= 0.0).all()
    assert_same_rotations(out, rows, 'quaternion')


def test_quaternion_first_row_canonical_unless_previous():
    rows = [[0.0, 0.0, 0.6, -0.8], [0.0, 0.0, 0.8, -0.6]]
    np.testing.assert_allclose(continuous(rows, 'quaternion'),
                               [[0.0, 0.0, -0.6, 0.8], [0.0, 0.0, -0.8, 0.6]], atol=1e-15)
    np.testing.assert_allclose(continuous(rows, 'quaternion', previous=[0.0, 0.0, 0.5, -0.5]),
                               rows, atol=1e-15)


@pytest.mark.parametrize('degrees', [False, True])
def test_rotation_vector_spun_past_180(degrees):
    axis = np.array([1.0, -2.0, 2.0]) / 3.0
    angle = np.arange(0.0, 721.0, 1.0)  # degrees
    quats = Rotation.from_rotvec(np.outer(np.radians(angle), axis)).as_quat()
    rows = convert(quats, 'quaternion', 'rotation_vector', degrees=degrees)
    limit = 180.0 if degrees else math.pi
    assert np.linalg.norm(rows, axis=1).max() <= limit + 1e-9  # canonical: it flips back
    out = continuous(rows, 'rotation_vector', degrees=degrees)
    assert_same_rotations(out, rows, 'rotation_vector', degrees=degrees)
    norm = np.linalg.norm(out, axis=1)
    assert (np.diff(norm) > 0.0).all()
    expected = np.outer(angle if degrees else np.radians(angle), axis)
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-9)


def test_rotation_vector_zero_rows_follow_the_previous_direction():
    turn = 2.0 * math.pi
    rows = [[0.0, 0.0, 3.0], [0.0, 0.0, -(turn - 6.0)], [0.0, 0.0, 0.0], [0.0, 0.0, 0.1]]
    out = continuous(rows, 'rotation_vector')
    np.testing.assert_allclose(out[:, 2], [3.0, 6.0, turn, turn + 0.1], rtol=0, atol=1e-14)
    assert_same_rotations(out, rows, 'rotation_vector')
    # A zero first row without previous stays zero; with a previous it takes its direction.
    np.testing.assert_array_equal(continuous([[0.0, 0.0, 0.0]], 'rotation_vector'), [[0, 0, 0]])
    out = continuous([[0.0, 0.0, 0.0]], 'rotation_vector', previous=[0.0, 5.0, 0.0])
    np.testing.assert_allclose(out, [[0.0, turn, 0.0]], atol=1e-15)


def test_rotation_vector_turning_axis_is_nearest_candidate():
    rng = np.random.default_rng(11)
    drift = np.cumsum(rng.normal(scale=0.05, size=(3000, 3)), axis=0)
    spin = np.linspace(0.0, 40.0, 3000)[:, None] * np.array([0.0, 0.0, 1.0])
    quats = Rotation.from_rotvec(spin + drift).as_quat()
    rows = convert(quats, 'quaternion', 'rotation_vector')
    out = continuous(rows, 'rotation_vector')
    assert_same_rotations(out, rows, 'rotation_vector')
    assert_nearest_rotation_vector(out, rows)


def assert_nearest_rotation_vector(out, rows, start=None):
    """Assert each output row is the nearest of v + 2 pi k v/|v| (k = -3..3) to the previous."""
    rows = np.asarray(rows, dtype=float)
    prev = np.vstack([out[:1] if start is None else [start], out[:-1]])
    chosen = np.linalg.norm(out - prev, axis=1)
    norm = np.linalg.norm(rows, axis=1)
    unit = rows / np.where(norm > 0, norm, 1.0)[:, None]
    for k in range(-3, 4):
        cand = rows + 2.0 * math.pi * k * unit
        other = np.linalg.norm(cand - prev, axis=1)
        assert (chosen[1:] <= other[1:] + 1e-9).all()


def test_mrp_takes_the_nearer_of_p_and_its_shadow():
    angle = np.radians(np.arange(0.0, 350.0, 2.0))
    quats = Rotation.from_rotvec(np.outer(angle, [0.0, 0.0, 1.0])).as_quat()
    rows = convert(quats, 'quaternion', 'mrp')
    out = continuous(rows, 'mrp')
    assert_same_rotations(out, rows, 'mrp')
    np.testing.assert_allclose(out[:, 2], np.tan(angle / 4.0), rtol=1e-12)  # past |p| = 1
    assert np.abs(rows[:, 2]).max() <= 1.0 + 1e-15


def test_mrp_zero_has_no_shadow():
    out = continuous([[0.0, 0.0, 2.0], [0.0, 0.0, 0.0]], 'mrp')
    np.testing.assert_array_equal(out, [[0.0, 0.0, 2.0], [0.0, 0.0, 0.0]])


@pytest.mark.parametrize('degrees', [False, True])
def test_axis_angle_sign_and_angle_continuity(degrees):
    axis = np.array([2.0, 3.0, 6.0]) / 7.0
    angle = np.arange(0.0, 900.0, 5.0)
    quats = Rotation.from_rotvec(np.outer(np.radians(angle), axis)).as_quat()
    rows = convert(quats, 'quaternion', 'axis_angle', degrees=degrees)
    out = continuous(rows, 'axis_angle', degrees=degrees)
    assert_same_rotations(out, rows, 'axis_angle', degrees=degrees)
    # Row 0 is the identity, returned as given (a stream cannot know the axis that follows).
    np.testing.assert_array_equal(out[0], rows[0])
    np.testing.assert_allclose(out[1:, :3], np.tile(axis, (len(angle) - 1, 1)), rtol=0,
                               atol=1e-12)
    expected = angle if degrees else np.radians(angle)
    np.testing.assert_allclose(out[:, 3], expected, rtol=0, atol=1e-9)


def test_axis_angle_identity_rows_keep_the_axis():
    rows = [[0.0, 0.0, 1.0, 0.0], [0.0, 3.0, 0.0, 1.0], [1.0, 0.0, 0.0, 0.0],
            [0.0, -1.0, 0.0, 0.5], [1.0, 0.0, 0.0, 360.0]]
    out = continuous(rows, 'axis_angle', degrees=True)
    # The first row keeps its own axis (without look-ahead, as a stream does); identity rows
    # after it keep the previous output's.
    expected = [[0.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 1.0], [0.0, 1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0, -0.5], [0.0, 1.0, 0.0, 0.0]]
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-15)


@pytest.mark.parametrize('representation', ['matrix', 'rodrigues'])
def test_unique_representations_are_returned_as_they_are(representation):
    quats = smooth_quaternions(50)
    rows = convert(quats, 'quaternion', representation)
    np.testing.assert_array_equal(continuous(rows, representation), rows)


# ----------------------------------------------------------------------------------------------
# Exact locks, hand-derived.

def test_exact_lock_is_nearest_on_the_family():
    # sxyz at pitch pi/2: R = Rz(c - a) Ry(pi/2), so only c - a = -0.3 is fixed. The point of
    # that line nearest the previous (a, c) = (0.1, 0.0): move both by 0.1 towards it.
    lock = [0.5, math.pi / 2.0, 0.2]
    out = continuous([lock], 'euler', previous=[0.1, 1.5, 0.0])
    np.testing.assert_allclose(out, [[0.2, math.pi / 2.0, -0.1]], rtol=0, atol=1e-15)
    assert_same_rotations(out, [lock], 'euler')
    # Without a previous row the lock row is returned as given.
    np.testing.assert_array_equal(continuous([lock], 'euler'), [lock])


def test_exact_lock_proper_and_intrinsic():
    # rzxz at b = pi: R = Rz(a - c) Rx(pi); previous (1, 3, 1) has a - c = 0, the row 0.4.
    out = continuous([[0.7, math.pi, 0.3]], 'euler', convention='rzxz', previous=[1.0, 3.0, 1.0])
    np.testing.assert_allclose(out, [[1.2, math.pi, 0.8]], rtol=0, atol=1e-15)
    assert_same_rotations(out, [[0.7, math.pi, 0.3]], 'euler', 'rzxz')
    # rxyz at b = -90 degrees: R = Rx(a - c) Ry(-90); the previous has a - c = 0, the row 20.
    out = continuous([[30.0, -90.0, 10.0]], 'euler', convention='XYZ', degrees=True,
                     previous=[0.0, -89.0, 0.0])
    np.testing.assert_allclose(out, [[10.0, -90.0, -10.0]], rtol=0, atol=1e-12)
    assert_same_rotations(out, [[30.0, -90.0, 10.0]], 'euler', 'XYZ', degrees=True)


def test_runs_of_lock_rows():
    rows = [[0.0, 89.0, 0.0], [10.0, 90.0, 0.0], [20.0, 90.0, 0.0], [190.0, 90.0, 180.0],
            [10.0, 89.0, -10.0]]
    out = continuous(rows, 'euler', degrees=True)
    assert_same_rotations(out, rows, 'euler', degrees=True)
    # Each lock row moves along its family (a - c fixed) no further than needed.
    np.testing.assert_allclose(out[1], [5.0, 90.0, -5.0], atol=1e-12)
    np.testing.assert_allclose(out[2], [10.0, 90.0, -10.0], atol=1e-12)
    np.testing.assert_allclose(out[3], [5.0, 90.0, -5.0], atol=1e-12)
    np.testing.assert_allclose(out[4], [10.0, 89.0, -10.0], atol=1e-12)


# ----------------------------------------------------------------------------------------------
# Streams: previous, ContinuityState.

@pytest.mark.parametrize('representation', ['quaternion', 'euler', 'rotation_vector', 'mrp',
                                            'axis_angle'])
def test_blocks_continue_like_one_series(representation):
    quats = Rotation.from_euler('xyz', np.radians(lock_path('sxyz')) * [30, 3, 40]).as_quat()
    rows = convert(quats, 'quaternion', representation, to_convention='rzyx')
    whole = continuous(rows, representation, convention='rzyx')
    state = ContinuityState(representation, convention='rzyx')
    parts = [state.step(rows[start:start + 333]) for start in range(0, len(rows), 333)]
    np.testing.assert_allclose(np.vstack(parts), whole, rtol=0, atol=1e-9)
    assert_same_rotations(whole, rows, representation, 'rzyx')
    state.reset()
    np.testing.assert_allclose(state.step(rows[-1]), continuous(rows[-1:], representation,
                                                                convention='rzyx')[0])


def test_state_single_rows_and_reset():
    state = ContinuityState('euler', convention='sxyz', degrees=True)
    assert state.step([0.0, 0.0, 170.0]).tolist() == [0.0, 0.0, 170.0]
    assert state.step(np.array([0.0, 0.0, -170.0])).tolist() == [0.0, 0.0, 190.0]
    assert state.step([[0.0, 0.0, -160.0]]).tolist() == [[0.0, 0.0, 200.0]]
    assert state.previous.tolist() == [0.0, 0.0, 200.0]
    state.reset()
    assert state.previous is None
    assert state.step([0.0, 0.0, -160.0]).tolist() == [0.0, 0.0, -160.0]


def test_empty_series():
    assert continuous(np.empty((0, 3)), 'euler').shape == (0, 3)
    assert continuous([], 'quaternion').shape == (0, 4)


def test_huge_angles_are_reduced_first():
    rows = [[1e9, 0.2, 0.3], [1e9 + 0.01, 0.2, 0.3]]
    out = continuous(rows, 'euler')
    assert_same_rotations(out, rows, 'euler')
    assert np.abs(out[1] - out[0]).max() < 0.02


# ----------------------------------------------------------------------------------------------
# Errors: ConversionError naming the problem.

@pytest.mark.parametrize('args, kwargs, match', [
    (([[0.0, 0.0, 0.0, 1.0]], 'quat'), {}, 'unknown representation'),
    (([[0.0, 0.0, 0.0]], 'euler'), {'convention': 'xyzz'}, 'unknown Euler convention'),
    (([0.0, 0.0, 0.0], 'euler'), {}, r'expects an \(N, 3\) array'),
    ((np.zeros(3), 'euler'), {}, r'expects an \(N, 3\) array.*shape \(3,\)'),
    (([[0.0, 0.0]], 'euler'), {}, 'expects 3 values per row'),
    (([[0.0, 0.0, 0.0], [0.0, math.nan, 0.0]], 'euler'), {}, 'row 1 has non-finite'),
    (([[0.0, 0.0, 0.0, 0.0]], 'quaternion'), {}, 'zero quaternion'),
    (([[0.0, 0.0, 0.0, 1.0]], 'axis_angle'), {}, 'zero axis'),
    (([[0.0, 0.0, 0.0]], 'euler'), {'previous': [0.0, 0.0]}, 'previous: euler expects 3'),
    (([[0.0, 0.0, 0.0]], 'euler'), {'previous': [[0.0, 0.0, 0.0]]}, 'previous must be one'),
    (([[0.0, 0.0, 0.0]], 'euler'), {'previous': np.zeros((1, 3))},
     r'previous must be one euler row, got an array of shape \(1, 3\)'),
    (([[0.0, 0.0, 0.0, 1.0]], 'quaternion'), {'previous': [0.0, 0.0, 0.0, 0.0]},
     'previous: zero quaternion'),
])
def test_bad_input_names_the_problem(args, kwargs, match):
    with pytest.raises(ConversionError, match=match):
        continuous(*args, **kwargs)


def test_state_validates_at_construction():
    with pytest.raises(ConversionError, match='unknown representation'):
        ContinuityState('eulers')
    with pytest.raises(ConversionError, match='unknown Euler convention'):
        ContinuityState('euler', convention='abc')


# ----------------------------------------------------------------------------------------------
# Hypothesis: same rotation, steps never larger than the input's raw steps.

finite = st.floats(-4.0, 4.0, allow_nan=False, allow_infinity=False)
row3 = st.tuples(finite, finite, finite)
series3 = st.lists(row3, min_size=1, max_size=25)
conventions = st.sampled_from(TRANSFORMS3D + SCIPY)
TOL = 1e-9


def not_at_lock(rows, convention):
    b = np.asarray(rows)[:, 1]
    off = np.abs(np.sin(b)) if oracles.is_proper_convention(convention) else np.abs(np.cos(b))
    return bool((off > 1e-6).all())


@settings(max_examples=300)
@given(series3, conventions, st.booleans())
def test_property_euler(rows, convention, degrees):
    assume(not_at_lock(rows, convention))
    rows = np.degrees(rows) if degrees else np.array(rows)
    out = continuous(rows, 'euler', convention=convention, degrees=degrees)
    assert_same_rotations(out, rows, 'euler', convention, degrees)
    assert (steps(out) <= steps(rows) * (1.0 + TOL) + TOL).all()


quat_row = st.tuples(finite, finite, finite, finite).filter(
    lambda q: sum(x * x for x in q) > 1e-3)


@settings(max_examples=300)
@given(st.lists(quat_row, min_size=1, max_size=25))
def test_property_quaternion(rows):
    unit = np.array(rows) / np.linalg.norm(rows, axis=1)[:, None]
    out = continuous(unit, 'quaternion')
    assert_same_rotations(out, unit, 'quaternion')
    assert (steps(out) <= steps(unit) + TOL).all()
    assert (np.einsum('ij,ij->i', out[1:], out[:-1]) >= 0.0).all()


@settings(max_examples=300)
@given(st.lists(st.tuples(quat_row, st.floats(-20.0, 20.0)), min_size=1, max_size=25),
       st.booleans())
def test_property_axis_angle(rows, degrees):
    axis = np.array([r[0][:3] for r in rows])
    assume((np.linalg.norm(axis, axis=1) > 1e-3).all())
    axis /= np.linalg.norm(axis, axis=1)[:, None]
    angle = np.array([r[1] for r in rows])
    rows = np.column_stack([axis, np.degrees(angle) if degrees else angle])
    out = continuous(rows, 'axis_angle', degrees=degrees)
    assert_same_rotations(out, rows, 'axis_angle', degrees=degrees)
    scale = np.array([1.0, 1.0, 1.0, math.pi / 180.0 if degrees else 1.0])
    turn = 360.0 if degrees else 2.0 * math.pi
    if (np.remainder(angle if not degrees else np.degrees(angle), turn) != 0.0).all():
        # No identity row (whose axis is free and taken from the previous row): isometries.
        assert (steps(out * scale) <= steps(rows * scale) + TOL).all()
    np.testing.assert_allclose(np.linalg.norm(out[:, :3], axis=1), 1.0, rtol=0, atol=1e-15)


@settings(max_examples=300)
@given(series3.map(lambda rows: [[3.0 * x for x in r] for r in rows]))
def test_property_rotation_vector(rows):
    out = continuous(rows, 'rotation_vector')
    assert_same_rotations(out, rows, 'rotation_vector')
    assert_nearest_rotation_vector(out, rows)
    # The input row itself is a candidate: no step is larger than the step to it.
    prev = np.vstack([out[:1], out[:-1]])
    assert (np.linalg.norm(out - prev, axis=1) <= np.linalg.norm(rows - prev, axis=1)
            + TOL).all()


@settings(max_examples=300)
@given(series3)
def test_property_mrp(rows):
    rows = np.array(rows)
    assume(((rows ** 2).sum(axis=1) > 1e-100).all())  # shadows stay far from overflow
    out = continuous(rows, 'mrp')
    assert_same_rotations(out, rows, 'mrp')
    prev = np.vstack([out[:1], out[:-1]])
    n2 = (rows ** 2).sum(axis=1)
    shadow = -rows / np.where(n2 > 0, n2, 1.0)[:, None]
    chosen = np.linalg.norm(out - prev, axis=1)
    assert (chosen <= np.linalg.norm(rows - prev, axis=1) + TOL).all()
    assert (chosen[n2 > 0] <= np.linalg.norm(shadow - prev, axis=1)[n2 > 0] + TOL).all()


@settings(max_examples=100)
@given(series3, conventions, st.integers(1, 24))
def test_property_split_anywhere(rows, convention, cut):
    assume(not_at_lock(rows, convention))
    rows = np.array(rows) * 3.0
    whole = continuous(rows, 'euler', convention=convention)
    cut = min(cut, len(rows))
    head = continuous(rows[:cut], 'euler', convention=convention)
    if cut < len(rows):
        tail = continuous(rows[cut:], 'euler', convention=convention, previous=head[-1])
        head = np.vstack([head, tail])
    np.testing.assert_allclose(head, whole, rtol=0, atol=1e-9)


series4 = st.lists(st.tuples(finite, finite, finite, finite), min_size=1, max_size=25)


@settings(max_examples=200)
@given(series4, st.sampled_from(['quaternion', 'euler', 'rotation_vector', 'mrp',
                                 'axis_angle']), conventions, st.booleans())
def test_property_one_row_steps_equal_the_array_path(rows, representation, convention, degrees):
    # ContinuityState.step of one row takes a pure-math path; it must agree with the arrays.
    rows = np.array(rows) * (40.0 if degrees else 1.0)
    if representation == 'quaternion':
        assume((np.linalg.norm(rows, axis=1) > 1e-3).all())
    elif representation == 'axis_angle':
        assume((np.linalg.norm(rows[:, :3], axis=1) > 1e-3).all())
    else:
        rows = rows[:, :3]
    if representation == 'euler':
        assume(not_at_lock(np.radians(rows) if degrees else rows, convention))
    whole = continuous(rows, representation, convention=convention, degrees=degrees)
    state = ContinuityState(representation, convention=convention, degrees=degrees)
    steps_one = np.array([state.step(row) for row in rows])
    np.testing.assert_allclose(steps_one, whole, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(state.previous, whole[-1], rtol=1e-12, atol=1e-9)


def test_one_row_steps_through_a_lock_and_past_180():
    rows = [[0.0, 89.0, 0.0], [10.0, 90.0, 0.0], [20.0, 90.0, 0.0], [190.0, 90.0, 180.0],
            [10.0, 89.0, -10.0], [10.0, 89.0, -120.0], [10.0, 89.0, 170.0]]
    state = ContinuityState('euler', degrees=True)
    got = np.array([state.step(row) for row in rows])
    np.testing.assert_allclose(got, continuous(rows, 'euler', degrees=True), rtol=0, atol=1e-12)
    assert got[-1, 2] == -190.0  # past -180: from -120, 170 is 70 degrees further down
    state = ContinuityState('rotation_vector')
    got = np.array([state.step(row) for row in [[0.0, 0.0, 3.0], [0.0, 0.0, -3.0],
                                                [0.0, 0.0, 0.0], [0.0, 0.0, 0.5]]])
    np.testing.assert_allclose(got[:, 2], [3.0, 2 * math.pi - 3.0, 2 * math.pi,
                                           2 * math.pi + 0.5], rtol=0, atol=1e-14)
    state = ContinuityState('axis_angle', degrees=True)
    got = np.array([state.step(row) for row in [[0.0, 0.0, 2.0, 170.0], [0.0, 0.0, -1.0, 170.0],
                                                [1.0, 0.0, 0.0, 0.0]]])
    np.testing.assert_allclose(got, [[0.0, 0.0, 1.0, 170.0], [0.0, 0.0, 1.0, 190.0],
                                     [0.0, 0.0, 1.0, 360.0]], rtol=0, atol=1e-12)


def test_one_row_step_errors_name_the_problem():
    state = ContinuityState('euler')
    with pytest.raises(ConversionError, match='euler expects 3 values, got 2'):
        state.step([0.0, 1.0])
    with pytest.raises(ConversionError, match='not finite'):
        state.step([0.0, math.inf, 1.0])
    assert state.previous is None  # a bad row leaves the state as it was


def test_one_row_steps_near_the_float_limit():
    # Found by the hostile-input property: the one-row MRP step squared with ** (OverflowError).
    rows = [[0.0, 0.0, 1.3407807929942597e+154], [0.0, 0.0, 1.0]]
    state = ContinuityState('mrp')
    one = np.array([state.step(row) for row in rows])
    np.testing.assert_array_equal(one, continuous(rows, 'mrp'))
    np.testing.assert_array_equal(one[1], [0.0, 0.0, 1.0])  # both distances overflow: own row
    # A spin cannot be continued from beyond 2^40 (floats there no longer resolve a turn): a
    # clear error on both paths; a huge first row is reduced first on both paths.
    with pytest.raises(ConversionError, match='no longer resolve a turn'):
        continuous([[0.0, 0.0, 1.0]], 'rotation_vector', previous=[0.0, 0.0, 1.7e308])
    state = ContinuityState('rotation_vector')
    state.step([0.0, 0.0, 1.0])
    state._previous = [0.0, 0.0, 1.7e308]  # no public way to get there: the limit stops it first
    with pytest.raises(ConversionError, match='no longer resolve a turn'):
        state.step([0.0, 0.0, 1.0])
    rows = [[0.0, 0.0, 1.7e308], [0.0, 0.0, 1.0]]
    state = ContinuityState('rotation_vector')
    one = np.array([state.step(row) for row in rows])
    np.testing.assert_allclose(one, continuous(rows, 'rotation_vector'), rtol=1e-12, atol=1e-9)
    assert np.abs(one).max() < 2.0 * math.pi


def test_half_turn_steps_go_forwards_on_both_paths():
    # A step of exactly half a turn: +180 whether the input says +180 or -180 (ties by hand).
    for last in (180.0, -180.0, 540.0):
        rows = [[0.0, 0.0, 0.0], [0.0, 0.0, last]]
        state = ContinuityState('euler', degrees=True)
        one = np.array([state.step(row) for row in rows])
        np.testing.assert_array_equal(continuous(rows, 'euler', degrees=True), one)
        assert one[1].tolist() == [0.0, 0.0, 180.0]
    # The hypothesis example that found the 2 pi difference: row 1 takes the second solution
    # (-pi, pi - 1, 3 - pi), so row 2's first angle is exactly half a turn from it: 0, not -2 pi.
    rows = [[-1.0, 0.0, 0.0], [0.0, 1.0, 3.0], [0.0, 2.0, 0.0]]
    state = ContinuityState('euler')
    one = np.array([state.step(row) for row in rows])
    np.testing.assert_array_equal(continuous(rows, 'euler'), one)
    np.testing.assert_allclose(one, [[-1.0, 0.0, 0.0], [-math.pi, math.pi - 1.0, 3.0 - math.pi],
                                     [0.0, 2.0, 0.0]], rtol=0, atol=1e-15)


@settings(max_examples=200)
@given(series3, conventions)
def test_property_euler_is_the_nearest_candidate_by_brute_force(rows, convention):
    # Every output row against all 2 x 5^3 candidates (both solutions, -2..2 turns per angle)
    # of its input row, written out here from the two-solution formulas.
    assume(not_at_lock(rows, convention))
    rows = np.array(rows)
    out = continuous(rows, 'euler', convention=convention)
    proper = oracles.is_proper_convention(convention)
    turns = np.array(np.meshgrid(*[np.arange(-2, 3)] * 3)).reshape(3, -1).T * 2.0 * math.pi
    for i in range(1, len(rows)):
        a, b, c = rows[i]
        second = np.array([a + math.pi, -b if proper else math.pi - b, c + math.pi])
        cands = np.vstack([rows[i] + turns, second + turns])
        best = np.linalg.norm(cands - out[i - 1], axis=1).min()
        assert np.linalg.norm(out[i] - out[i - 1]) <= best + 1e-9


@pytest.mark.parametrize('representation, row, previous', [
    ('euler', [0.1, 0.2, 0.3], [0.0, 0.0, 1e200]),
    ('rotation_vector', [0.0, 0.0, 1.0], [0.0, 0.0, 1e300]),
    ('axis_angle', [0.0, 0.0, 1.0, 1.0], [0.0, 0.0, 1.0, -1e250]),
])
def test_previous_too_large_to_resolve_a_turn(representation, row, previous):
    with pytest.raises(ConversionError, match='no longer resolve a turn'):
        continuous([row], representation, previous=previous)
    # A stream starting at such a row starts from its canonical values instead.
    state = ContinuityState(representation)
    start = state.step(previous)
    assert np.abs(start).max() <= math.pi
    if representation == 'euler':  # scipy gives nan for a rotation vector or angle of 1e250
        assert_same_rotations([start], [previous], representation)


def test_huge_mrp_shadows_are_fine():
    out = continuous([[0.0, 0.0, 1e-200], [0.0, 0.0, 1e-200]], 'mrp', previous=[0, 0, -9e199])
    np.testing.assert_allclose(out, [[0.0, 0.0, -1e200], [0.0, 0.0, -1e200]], rtol=1e-15)
