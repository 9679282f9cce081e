"""Euler angles: ranges, round trips, gimbal lock (exact and near), second solution."""

import fractions
import math
import pathlib
import re

import numpy as np
import pytest

import rot_convert
from rot_convert import (
    ConversionError,
    convert,
    euler_second_solution,
    GIMBAL_LOCK_TOLERANCE,
    is_gimbal_lock,
    parse_convention,
)
from rot_convert.core import euler as euler_module
from rot_convert.core import euler_generated, euler_generator
from rot_convert.testing import oracles, samples
from rot_convert.testing.asserts import assert_in_range, assert_rows_match_single
from scipy.spatial.transform import Rotation

ALL = samples.TF_SPELLINGS
DISTANCES = samples.LOCK_DISTANCES
matrix = oracles.euler_matrix
locks = samples.lock_angles
seed = samples.spelling_seed


@pytest.mark.parametrize('degrees', [False, True])
@pytest.mark.parametrize('spelling', ALL)
def test_round_trip_euler_quaternion_euler(spelling, degrees):
    rng = np.random.default_rng(seed(spelling) + degrees)
    for angles in samples.principal_euler(spelling, 50, rng):
        if degrees:
            angles = np.degrees(angles)
        q = convert(list(angles), 'euler', 'quaternion', from_convention=spelling,
                    degrees=degrees)
        back = convert(q, 'quaternion', 'euler', to_convention=spelling, degrees=degrees)
        assert_in_range('euler', back, spelling, degrees)
        assert np.linalg.norm(matrix(back, spelling, degrees)
                              - matrix(angles, spelling, degrees)) <= 1e-12
        # Away from the lock the principal triple is unique, so the angles come back.
        tol = 1e-9 * (180 / math.pi if degrees else 1.0)
        assert np.allclose(back, angles, rtol=0, atol=tol)


@pytest.mark.parametrize('spelling', ALL)
def test_agrees_with_scipy_away_from_lock(spelling):
    rng = np.random.default_rng(seed(spelling) + 11)
    rots = Rotation.random(300, random_state=rng)
    seq = oracles.scipy_sequence(spelling)
    ours = convert(rots.as_quat(), 'quaternion', 'euler', to_convention=spelling)
    theirs = rots.as_euler(seq)
    dist = np.min([np.abs(ours[:, 1] - lock) for lock in locks(spelling)], axis=0)
    far = dist >= 1e-6
    diff = np.abs(ours - theirs)
    diff = np.minimum(diff, 2 * math.pi - diff)  # -pi vs +pi
    assert diff[far].max() <= 1e-9


@pytest.mark.parametrize('spelling', ALL)
def test_agrees_with_scipy_near_lock(spelling):
    # 1e-6 .. 1e-3 rad from the lock: still well defined, scipy and we must agree to 1e-9 rad.
    rng = np.random.default_rng(seed(spelling) + 13)
    seq = oracles.scipy_sequence(spelling)
    rows = []
    for lock in locks(spelling):
        for d in (1e-3, 1e-4, 1e-5, 1e-6):
            b = lock + d if (lock <= 0.0) else lock - d
            for a, c in rng.uniform(-3.0, 3.0, (5, 2)):
                rows.append([a, b, c])
    rows = np.array(rows)
    q = Rotation.from_euler(seq, rows).as_quat()
    ours = convert(q, 'quaternion', 'euler', to_convention=spelling)
    theirs = Rotation.from_quat(q).as_euler(seq)
    diff = np.abs(ours - theirs)
    diff = np.minimum(diff, 2 * math.pi - diff)
    assert diff.max() <= 1e-9
    assert np.abs(ours - rows).max() <= 1e-9


@pytest.mark.parametrize('spelling', ALL)
def test_near_gimbal_lock_reproduces_rotation(spelling):
    rng = np.random.default_rng(seed(spelling) + 3)
    seq, proper = oracles.scipy_sequence(spelling), samples.is_proper(spelling)
    worst = 0.0
    cases = []
    for lock in locks(spelling):
        for d in DISTANCES:
            for side in (-1.0, 1.0):
                b = lock + side * d
                if proper and not 0.0 <= b <= math.pi:
                    continue
                if not proper and abs(b) > math.pi / 2:
                    continue
                for a, c in rng.uniform(-math.pi, math.pi, (4, 2)):
                    angles = [a, b, c]
                    truth = matrix(angles, spelling)
                    q = Rotation.from_euler(seq, angles).as_quat()
                    out = convert(list(q), 'quaternion', 'euler', to_convention=spelling)
                    assert_in_range('euler', out, spelling)
                    assert out[2] != 0.0 or d == 0.0  # no snapping near the lock
                    err = np.linalg.norm(matrix(out, spelling) - truth)
                    worst = max(worst, err)
                    assert abs(out[1] - b) <= 1e-15
                    if d != GIMBAL_LOCK_TOLERANCE:  # the boundary itself is rounding's call
                        assert is_gimbal_lock(out, spelling) == (d < GIMBAL_LOCK_TOLERANCE)
                    cases.append((q, b, truth))
    assert worst <= 2e-15
    # The array path on the same rotations: the same middle angle, and the single path's matrix
    # error plus what numpy's arctan2 may add (one ulp on an angle near pi moves the matrix by
    # about 5e-16; measured under the perturbed-vmath mode: 2.3e-15 at the default share, 2.75e-15
    # with every arctan2 and arctan result moved).
    qs, bs, truths = (np.array(column) for column in zip(*cases, strict=True))
    out = convert(qs, 'quaternion', 'euler', to_convention=spelling)
    assert_in_range('euler', out, spelling)
    assert np.abs(out[:, 1] - bs).max() <= 1e-15
    assert np.linalg.norm((matrix(out, spelling) - truths).reshape(-1, 9), axis=1).max() <= 3e-15


@pytest.mark.parametrize('spelling', ALL)
def test_exact_gimbal_lock(spelling):
    rng = np.random.default_rng(seed(spelling) + 5)
    seq = oracles.scipy_sequence(spelling)
    for lock in locks(spelling):
        for a, c in rng.uniform(-math.pi, math.pi, (10, 2)):
            angles = [a, lock, c]
            truth = matrix(angles, spelling)
            for source in ('euler', 'matrix'):
                if source == 'euler':
                    out = convert(angles, 'euler', 'euler', from_convention=spelling,
                                  to_convention=spelling)
                else:
                    out = convert(list(truth.ravel()), 'matrix', 'euler', to_convention=spelling)
                assert_in_range('euler', out, spelling)
                assert out[2] == 0.0, out
                assert is_gimbal_lock(out, spelling)
                assert np.linalg.norm(matrix(out, spelling) - truth) <= 4e-15
                # scipy makes the same choice (third angle 0), so the first angle agrees.
                with pytest.warns(UserWarning):
                    theirs = Rotation.from_matrix(truth).as_euler(seq)
                d = abs(out[0] - theirs[0])
                assert min(d, 2 * math.pi - d) <= 1e-12


@pytest.mark.parametrize('spelling', ALL)
def test_tiny_angles(spelling):
    rng = np.random.default_rng(seed(spelling) + 9)
    proper = samples.is_proper(spelling)
    for scale in (1e-9, 1e-12, 1e-15):
        for angles in rng.uniform(-scale, scale, (5, 3)):
            if proper:
                angles[1] = abs(angles[1]) + math.pi / 3
            q = convert(list(angles), 'euler', 'quaternion', from_convention=spelling)
            out = convert(q, 'quaternion', 'euler', to_convention=spelling)
            assert np.allclose(out, angles, rtol=0, atol=4e-16 + scale * 1e-6)
            assert np.linalg.norm(matrix(out, spelling) - matrix(angles, spelling)) <= 1e-15


def test_minus_pi_folds_to_plus_pi():
    # atan2(-0.0, -1.0) = -pi: the fold must turn it into +pi.
    for q in ([1.0, 0.0, 0.0, 0.0], [1.0, -0.0, 0.0, 0.0], [1.0, 0.0, -0.0, 0.0]):
        out = convert(q, 'quaternion', 'euler')
        assert out == [math.pi, 0.0, 0.0]
    out = convert([-math.pi, 0.2, -math.pi], 'euler', 'euler', from_convention='rzyx',
                  to_convention='rzyx')
    assert out == pytest.approx([math.pi, 0.2, math.pi])
    assert out[0] > 0 and out[2] > 0
    deg = convert([-180.0, 10.0, -180.0], 'euler', 'euler', degrees=True)
    assert deg[0] == pytest.approx(180.0) and deg[2] == pytest.approx(180.0)
    assert -180.0 not in deg
    batch = convert([[1.0, -0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]], 'quaternion', 'euler')
    assert (batch[:, 0::2] > -math.pi).all()
    for spelling in ALL:
        rng = np.random.default_rng(seed(spelling))
        near = math.pi - rng.uniform(0, 1e-15, (20, 3))
        near *= rng.choice([-1.0, 1.0], near.shape)
        out = convert(near, 'euler', 'euler', from_convention=spelling, to_convention=spelling,
                      degrees=False)
        assert (out[:, 0::2] > -math.pi).all()
        out = convert(np.degrees(near), 'euler', 'euler', from_convention=spelling,
                      to_convention=spelling, degrees=True)
        assert (out[:, 0::2] > -180.0).all()


@pytest.mark.parametrize('spelling', ALL)
def test_single_and_batch_formulas_agree(spelling):
    # Euler -> quaternion and back, as a batch and row by row, at random angles and at and near
    # each lock: the rows agree within the batch-versus-single bound.
    rng = np.random.default_rng(seed(spelling) + 21)
    angles = np.vstack([samples.principal_euler(spelling, 50, rng), samples.lock_rows(spelling)])
    for degrees in (False, True):
        data = np.degrees(angles) if degrees else angles
        qb = convert(data, 'euler', 'quaternion', from_convention=spelling, degrees=degrees)
        qs = [convert(list(r), 'euler', 'quaternion', from_convention=spelling,
                      degrees=degrees) for r in data]
        assert_rows_match_single(qb, qs, 'quaternion')
        eb = convert(np.array(qs), 'quaternion', 'euler', to_convention=spelling,
                     degrees=degrees)
        es = [convert(q, 'quaternion', 'euler', to_convention=spelling, degrees=degrees)
              for q in qs]
        assert_rows_match_single(eb, es, 'euler', degrees)


@pytest.mark.parametrize('spelling', ALL)
def test_second_solution(spelling):
    rng = np.random.default_rng(seed(spelling) + 31)
    proper = samples.is_proper(spelling)
    for angles in samples.principal_euler(spelling, 10, rng):
        other = euler_second_solution(list(angles), spelling)
        assert np.linalg.norm(matrix(other, spelling) - matrix(angles, spelling)) <= 1e-14
        assert -math.pi < other[0] <= math.pi and -math.pi < other[2] <= math.pi
        if proper:
            assert other[1] == -angles[1]
        else:
            assert other[1] == pytest.approx(math.pi - angles[1])
            assert abs(other[1]) >= math.pi / 2
        deg = euler_second_solution(list(np.degrees(angles)), spelling, degrees=True)
        assert deg == pytest.approx(np.degrees(other), abs=1e-10)


def test_second_solution_hand_value():
    assert euler_second_solution([0.1, 0.2, 0.3], 'sxyz') == pytest.approx(
        [0.1 - math.pi, math.pi - 0.2, 0.3 - math.pi])
    assert euler_second_solution([10.0, 20.0, 30.0], 'szyz', degrees=True) == pytest.approx(
        [-170.0, -20.0, -150.0])


def test_is_gimbal_lock():
    assert is_gimbal_lock([0.3, math.pi / 2, 0.0], 'sxyz')
    assert is_gimbal_lock([0.3, -math.pi / 2 + 1e-10, 0.0], 'rzyx')
    assert not is_gimbal_lock([0.3, math.pi / 2 - 1e-8, 0.0], 'sxyz')
    assert is_gimbal_lock([0.3, math.pi / 2 - 1e-8, 0.0], 'sxyz', tolerance=1e-7)
    assert is_gimbal_lock([0.0, 0.0, 0.0], 'szxz')
    assert is_gimbal_lock([0.0, math.pi, 0.0], 'ZXZ')
    assert not is_gimbal_lock([0.0, 0.0, 0.0], 'sxyz')
    assert is_gimbal_lock([10.0, 90.0, 0.0], 'sxyz', degrees=True)
    assert not is_gimbal_lock([10.0, 89.9, 0.0], 'sxyz', degrees=True)
    assert is_gimbal_lock([0.0, 3 * math.pi / 2, 0.0], 'sxyz')  # any b, modulo 2 pi
    assert GIMBAL_LOCK_TOLERANCE == 1e-9
    with pytest.raises(ConversionError, match='tolerance'):
        is_gimbal_lock([0.0, 0.0, 0.0], 'sxyz', tolerance=-1.0)
    with pytest.raises(ConversionError, match='expects 3 values, got 2'):
        is_gimbal_lock([0.0, 0.0], 'sxyz')
    with pytest.raises(ConversionError, match='unknown Euler convention'):
        is_gimbal_lock([0.0, 0.0, 0.0], 'xYz')


# ---------------------------------------------------------------------------------------------
# Issue 12: huge angles in degrees, the second solution of huge angles, the snapped band.

def _reduced_degrees(angle):
    """Angle in degrees reduced modulo 360 exactly (Fraction arithmetic), then in radians."""
    return math.radians(float(fractions.Fraction(angle) % 360))


HUGE_DEGREES = [1e3 + 0.1, -7.3e4, 1e6 + 0.25, 3.3e12, -1e16, 1e100, 1e308,
                -1.7976931348623157e308]


@pytest.mark.parametrize('spelling', ['sxyz', 'rzxz', 'syzy', 'rzyx'])
def test_huge_euler_degrees_are_reduced_exactly(spelling):
    # 12.2: convert([1e308, 0, 0], 'euler', 'quaternion', degrees=True) is 296 deg about x.
    rng = np.random.default_rng(seed(spelling) + 31)
    for _ in range(12):
        angles = [float(v) for v in rng.choice(HUGE_DEGREES, 3)]
        truth = matrix([_reduced_degrees(a) for a in angles], spelling)
        for values in (angles, [angles]):
            q = np.reshape(convert(values, 'euler', 'quaternion', from_convention=spelling,
                                   degrees=True), -1)
            got = Rotation.from_quat(q).as_matrix()
            assert np.linalg.norm(got - truth) <= 4e-15, (angles, q)
    q = convert([1e308, 0, 0], 'euler', 'quaternion', degrees=True)
    assert q == pytest.approx([-0.5299192642332049, 0.0, 0.0, 0.848048096156426], abs=1e-15)


def test_huge_rotation_vector_and_axis_angle_degrees_are_reduced_exactly():
    # 12.2: the rotation-vector magnitude and the axis-angle angle, in degrees.
    for angle in HUGE_DEGREES:
        theta = _reduced_degrees(abs(angle))
        for axis in ([1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]):
            truth = Rotation.from_rotvec(np.multiply(axis, theta * math.copysign(1.0, angle)))
            vec = [a * angle for a in axis]
            for values in (vec, [vec]):
                q = np.reshape(convert(values, 'rotation_vector', 'quaternion', degrees=True), -1)
                assert np.linalg.norm(Rotation.from_quat(q).as_matrix() - truth.as_matrix()) \
                    <= 4e-15, (vec, q)
            aa = [*axis, angle]
            for values in (aa, [aa]):
                q = np.reshape(convert(values, 'axis_angle', 'quaternion', degrees=True), -1)
                assert np.linalg.norm(Rotation.from_quat(q).as_matrix() - truth.as_matrix()) \
                    <= 4e-15, (aa, q)
    # A vector whose norm is exact: (3, 4, 0) * 2^900 has norm 5 * 2^900.
    big = 2.0 ** 900
    theta = _reduced_degrees(5 * big)
    truth = Rotation.from_rotvec([0.6 * theta, 0.8 * theta, 0.0]).as_matrix()
    q = convert([3 * big, 4 * big, 0.0], 'rotation_vector', 'quaternion', degrees=True)
    assert np.linalg.norm(Rotation.from_quat(q).as_matrix() - truth) <= 4e-15


def _matrix_math(angles, spelling):
    """Rotation matrix from the definition, with libm's sin/cos (exact reduction of radians)."""
    conv = parse_convention(spelling)
    mats = []
    for axis, angle in zip(conv.name[1:], angles, strict=True):
        c, s = math.cos(angle), math.sin(angle)
        k = 'xyz'.index(axis)
        m = np.eye(3)
        i, j = [n for n in range(3) if n != k]
        m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
        if k == 1:
            m[i, j], m[j, i] = s, -s
        mats.append(m)
    if conv.extrinsic:
        return mats[2] @ mats[1] @ mats[0]
    return mats[0] @ mats[1] @ mats[2]


@pytest.mark.parametrize('spelling', ALL)
def test_second_solution_of_huge_angles(spelling):
    # 12.3: euler_second_solution([0.1, 1e16, 0.2], 'sxyz') was a different rotation.
    rng = np.random.default_rng(seed(spelling) + 41)
    sizes = [1e3, 1e6, 1e12, 1e16, 1e100, 1e308]
    for _ in range(10):
        angles = [float(rng.choice([-1, 1]) * rng.choice(sizes) * rng.uniform(0.5, 1.0))
                  for _ in range(3)]
        other = euler_second_solution(angles, spelling)
        assert np.linalg.norm(_matrix_math(other, spelling) - _matrix_math(angles, spelling)) \
            <= 4e-15
        deg = euler_second_solution(angles, spelling, degrees=True)
        truth = matrix([_reduced_degrees(a) for a in angles], spelling)
        assert np.linalg.norm(matrix(deg, spelling, degrees=True) - truth) <= 4e-15
    assert np.linalg.norm(_matrix_math(euler_second_solution([0.1, 1e16, 0.2], 'sxyz'), 'sxyz')
                          - _matrix_math([0.1, 1e16, 0.2], 'sxyz')) <= 4e-15


NEAR_LOCK = np.logspace(-17, -11, 25)


@pytest.mark.parametrize('spelling', ALL)
def test_snapped_band_reproduces_the_rotation(spelling):
    # 12.8: within ~1.8e-15 rad of the lock the angles are snapped; the error stays <= 4e-15.
    rng = np.random.default_rng(seed(spelling) + 51)
    qs = samples.near_lock_quaternions(spelling, NEAR_LOCK, 3, rng)
    truth = Rotation.from_quat(qs).as_matrix()
    batch = convert(qs, 'quaternion', 'euler', to_convention=spelling)
    for row, q, ref in zip(batch, qs, truth, strict=True):
        single = convert(q.tolist(), 'quaternion', 'euler', to_convention=spelling)
        for angles in (single, row):
            assert_in_range('euler', angles, spelling)
            assert np.linalg.norm(_matrix_math(angles, spelling) - ref) <= 4e-15, (q, angles)


def test_snapped_band_reproducer():
    q = [7.552025090653342e-16, -0.4754749261049059, 0.879729273495849, 4.522048990376565e-16]
    out = convert(q, 'quaternion', 'euler', to_convention='sxyx')
    assert np.linalg.norm(_matrix_math(out, 'sxyx') - Rotation.from_quat(q).as_matrix()) <= 4e-15
    assert out[1] == math.pi and out[2] == 0.0  # snapped: b exactly at the lock, c = 0


# ---------------------------------------------------------------------------------------------
# Issue 17.1: no exec; the generated module is up to date; the fast code matches the reference.

def test_no_exec_or_compile_in_the_package():
    root = pathlib.Path(rot_convert.__file__).parent
    for path in root.rglob('*.py'):
        text = path.read_text()
        assert not re.search(r'(?<![\w.])(exec|compile)\(', text), path


def test_generated_module_is_up_to_date():
    committed = pathlib.Path(euler_generator.TARGET).read_text()
    assert committed == euler_generator.source(), \
        'run: python -m rot_convert.core.euler_generator (and commit euler_generated.py)'


@pytest.mark.parametrize('spelling', ALL)
def test_generated_functions_match_the_reference(spelling):
    conv = parse_convention(spelling)
    rng = np.random.default_rng(seed(spelling) + 61)
    q = rng.normal(size=(200, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    q[q[:, 3] < 0] *= -1
    near = convert(np.column_stack([rng.uniform(-3, 3, 40), np.full(40, locks(spelling)[0]),
                                    rng.uniform(-3, 3, 40)]) + np.array([0, 1e-7, 0]),
                   'euler', 'quaternion', from_convention=spelling)
    exact = convert(np.column_stack([rng.uniform(-3, 3, 10), np.full(10, locks(spelling)[1]),
                                     rng.uniform(-3, 3, 10)]),
                    'euler', 'quaternion', from_convention=spelling)
    for row in np.vstack([q, near, exact]).tolist():
        ref = oracles.reference_euler(row, conv)
        fast = euler_module.from_unit_quaternion(tuple(row), conv, False)
        raw_euler = euler_generated.FROM_RAW_QUATERNION[conv.index]
        raw = raw_euler([2.0 * v for v in row], conv, False)
        for got in (fast, raw):
            diff = np.abs(np.subtract(got, ref))
            diff = np.minimum(diff, 2 * math.pi - diff)
            # Away from the lock the angles agree to rounding; near it a and c carry ~1e-16/d.
            assert diff.max() <= 1e-8, (row, got, ref)
            assert np.linalg.norm(matrix(got, spelling) - matrix(ref, spelling)) <= 4e-15
