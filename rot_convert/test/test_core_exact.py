"""
Exact references (mpmath, 60 digits) for inputs of any finite size, and the exact output ranges.

Issue 22: proper Euler angles of 1e20 rad came out 0.3 rad off (the half angles were added before
sin/cos), a rotation vector's norm came out one ulp above float(pi) and an MRP's 7e-17 above 1 at
half turns, and quaternion_slerp refused valid t. Errors are the rotation angle of R_ref^T R,
computed from the quaternions in mpmath: 2 atan2(|vec(r* q)|, |r . q|).
"""

from fractions import Fraction
import math

from hypothesis import given, settings
from hypothesis import strategies as st
import mpmath
import numpy as np
import pytest

from rot_convert import (
    ConversionError,
    convert,
    euler_second_solution,
    quaternion_slerp,
    to_quaternion,
)
from rot_convert.testing import samples
from rot_convert.testing.samples import TF_SPELLINGS

#: The bound of issue 22: every public function, every finite input.
BOUND = 4e-15
mpmath.mp.dps = 60


def _mp_axis_quaternion(axis, angle):
    """Return the quaternion (x, y, z, w) of a rotation by `angle` (exact float, rad)."""
    half = mpmath.mpf(angle) / 2
    q = [mpmath.mpf(0)] * 4
    q['xyz'.index(axis)] = mpmath.sin(half)
    q[3] = mpmath.cos(half)
    return q


def _mp_multiply(a, b):
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz]


def mp_euler_quaternion(angles, spelling, degrees=False):
    """Return the exact quaternion of Euler angles (floats), by definition (rotations.md)."""
    if degrees:  # exact: the float modulo 360 is exact, then converted in 60 digits
        angles = [mpmath.mpf(math.fmod(v, 360.0)) * mpmath.pi / 180 for v in angles]
    frame, seq = spelling[0], spelling[1:]
    qs = [_mp_axis_quaternion(axis, angle) for axis, angle in zip(seq, angles, strict=True)]
    if frame == 's':  # extrinsic: R = R_k(c) R_j(b) R_i(a)
        return _mp_multiply(_mp_multiply(qs[2], qs[1]), qs[0])
    return _mp_multiply(_mp_multiply(qs[0], qs[1]), qs[2])


def rotation_angle(q, ref):
    """Return the angle (rad) of the rotation taking the exact `ref` to float quaternion q."""
    q = [mpmath.mpf(v) for v in q]
    norm = mpmath.sqrt(sum(v * v for v in q))
    q = [v / norm for v in q]
    rx, ry, rz, rw = ref
    d = _mp_multiply([-rx, -ry, -rz, rw], q)
    return float(2 * mpmath.atan2(mpmath.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2), abs(d[3])))


def large_angles(size, seed):
    """Euler triples whose three angles all have magnitude about `size` (rad or degrees)."""
    rng = np.random.default_rng(seed)
    return (size * rng.uniform(1.0, 1.7, (4, 3)) * rng.choice([-1.0, 1.0], (4, 3))).tolist()


@pytest.mark.parametrize('degrees', [False, True])
@pytest.mark.parametrize('size', [1e3, 1e6, 1e16, 1e300])
@pytest.mark.parametrize('spelling', TF_SPELLINGS)
def test_large_euler_angles_are_exact(spelling, size, degrees):
    triples = large_angles(size, samples.spelling_seed(spelling, int(math.log10(size))))
    batch = convert(np.array(triples), 'euler', 'quaternion', from_convention=spelling,
                    degrees=degrees)
    for row, angles in enumerate(triples):
        ref = mp_euler_quaternion(angles, spelling, degrees)
        single = convert(angles, 'euler', 'quaternion', from_convention=spelling,
                         degrees=degrees)
        assert rotation_angle(single, ref) <= BOUND, (angles, single)
        assert rotation_angle(batch[row], ref) <= BOUND, (angles, batch[row])
        q = to_quaternion(angles, 'euler', convention=spelling, degrees=degrees)
        assert rotation_angle(q, ref) <= BOUND
        # the other public Euler function: the second solution is the same rotation
        other = euler_second_solution(angles, spelling, degrees=degrees)
        q2 = convert(other, 'euler', 'quaternion', from_convention=spelling, degrees=degrees)
        assert rotation_angle(q2, ref) <= BOUND, (angles, other)


def test_issue_22_proper_euler_reproducer():
    ref = mp_euler_quaternion([0.3, 0.2, 1e20], 'szxz')
    q = convert([0.3, 0.2, 1e20], 'euler', 'quaternion', from_convention='szxz')
    assert rotation_angle(q, ref) <= BOUND  # was 0.3 rad


# ---------------------------------------------------------------------------------------------
# Exact output ranges: |rotation vector| <= float(pi) (180), |MRP| <= 1, axis-angle angle
# <= float(pi) (180), for the exact norm of the returned floats, on both paths.

def _exact_norm2(row):
    return sum(Fraction(float(v)) ** 2 for v in row)


def _range_set():
    axes = samples.random_unit_vectors(200, 31)
    rows = [samples.hard_quaternions(), samples.near_half_turn_quaternions(50, seed=32),
            samples.quaternions_from_axis_angle(axes, np.full(len(axes), math.pi)),
            np.column_stack([axes, np.full(len(axes), 5e-17)]),
            np.column_stack([axes, np.full(len(axes), 1e-300)]),
            [[-0.3870889020639376, -0.8806204300522837, -0.27325782710375585,
              5.6907989644588765e-52]]]  # issue 22: rotation-vector norm 1 ulp above pi
    for spelling in TF_SPELLINGS:
        rows.append(convert(samples.lock_rows(spelling), 'euler', 'quaternion',
                            from_convention=spelling))
    return np.vstack(rows)


@pytest.mark.parametrize('degrees', [False, True])
def test_exact_output_ranges_on_half_turns_and_locks(degrees):
    q = _range_set()
    half = 180.0 if degrees else math.pi
    limit = {'rotation_vector': Fraction(half) ** 2, 'mrp': Fraction(1)}
    for rep in ('rotation_vector', 'mrp', 'axis_angle'):
        batch = convert(q, 'quaternion', rep, degrees=degrees)
        singles = [convert(row, 'quaternion', rep, degrees=degrees) for row in q.tolist()]
        for out in (batch.tolist(), singles):
            for row in out:
                if rep == 'axis_angle':
                    assert 0.0 <= row[3] <= half, row
                else:
                    assert _exact_norm2(row) <= limit[rep], (rep, row)
    # the closed ends are reached, not only approached
    assert max(row[3] for row in convert(q, 'quaternion', 'axis_angle', degrees=degrees)) == half


# ---------------------------------------------------------------------------------------------
# slerp: any finite t gives a unit quaternion or a ConversionError.

def test_issue_22_slerp_reproducers():
    assert quaternion_slerp([0, 0, 0, 1.0], [0, 0, 0, 1.0], 1e17) == [0.0, 0.0, 0.0, 1.0]
    with pytest.raises(ConversionError, match='beyond the float range'):
        quaternion_slerp([0, 0, 0, 1.0], [0, 0, 0.9, 0.1], 1.7e308)
    # a large t still gives the rotation by t times the arc (libm reduces sin/cos exactly)
    t = 1e16
    q = quaternion_slerp([0, 0, 0, 1.0], [0, 0, 0.6, 0.8], t)
    half = mpmath.atan2(mpmath.mpf(0.6), mpmath.mpf(0.8)) * mpmath.mpf(t)
    ref = [0, 0, mpmath.sin(half), mpmath.cos(half)]
    assert rotation_angle(q, ref) <= 1e-15 * t  # the arc's own rounding, times t


UNIT = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)
QUATS = st.tuples(UNIT, UNIT, UNIT, UNIT).filter(lambda q: math.hypot(*q) > 1e-3)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(q0=QUATS, q1=st.one_of(QUATS, st.none()),
       t=st.floats(allow_nan=False, allow_infinity=False))
def test_slerp_any_finite_t(q0, q1, t):
    q1 = q0 if q1 is None else q1
    try:
        out = quaternion_slerp(list(q0), list(q1), t)
    except ConversionError as exc:
        assert 'beyond the float range' in str(exc) and abs(t) > 1e300
        return
    assert all(type(v) is float and math.isfinite(v) for v in out)
    assert abs(math.fsum(v * v for v in out) - 1.0) <= 1e-15
