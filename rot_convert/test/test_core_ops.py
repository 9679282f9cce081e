"""Operations beyond convert(): compose, inverse, apply, slerp, angle, repair, 4x4, Cayley."""

import math

import numpy as np
import pytest

from rot_convert import (
    cayley_from_skew,
    cayley_to_skew,
    ConversionError,
    convert,
    matrix_nearest_rotation,
    quaternion_angle,
    quaternion_apply,
    quaternion_inverse,
    quaternion_multiply,
    quaternion_slerp,
    transform_apply,
    transform_from_pose,
    transform_from_rt,
    transform_inverse,
    transform_multiply,
    transform_to_pose,
    transform_to_rt,
)
from rot_convert.testing import oracles
from rot_convert.testing.asserts import canonical
from rot_convert.testing.oracles import skew
from scipy.spatial.transform import Rotation, Slerp


def test_multiply_matches_scipy():
    a, b = oracles.random_rotations(50, 1), oracles.random_rotations(50, 2)
    for ra, rb in zip(a, b, strict=True):
        ours = quaternion_multiply(ra.as_quat(), rb.as_quat())
        assert np.abs(np.array(ours) - (ra * rb).as_quat(canonical=True)).max() <= 1e-15
        m = np.reshape(convert(ours, 'quaternion', 'matrix'), (3, 3))
        assert np.linalg.norm(m - ra.as_matrix() @ rb.as_matrix()) <= 1e-14


def test_multiply_hand_value():
    qz90 = [0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)]
    assert quaternion_multiply(qz90, qz90) == pytest.approx([0.0, 0.0, 1.0, 0.0], abs=1e-16)
    assert quaternion_multiply([0, 0, 0, 2.0], qz90) == pytest.approx(qz90, abs=1e-16)


def test_inverse():
    for r in oracles.random_rotations(30, 3):
        q = r.as_quat()
        inv = quaternion_inverse(q)
        assert np.abs(np.array(inv) - r.inv().as_quat(canonical=True)).max() <= 2.3e-16
        ident = quaternion_multiply(q, inv)
        assert ident == pytest.approx([0.0, 0.0, 0.0, 1.0], abs=1e-15)


def test_apply():
    rng = np.random.default_rng(4)
    for r in oracles.random_rotations(20, 4):
        v = rng.normal(size=3)
        assert np.allclose(quaternion_apply(r.as_quat(), v), r.apply(v), atol=1e-14)
        many = rng.normal(size=(7, 3))
        out = quaternion_apply(r.as_quat(), many)
        assert out.shape == (7, 3) and np.allclose(out, r.apply(many), atol=1e-14)
    assert quaternion_apply([0, 0, math.sqrt(0.5), math.sqrt(0.5)], [1.0, 0.0, 0.0]) == \
        pytest.approx([0.0, 1.0, 0.0], abs=4.5e-16)
    with pytest.raises(ConversionError, match='shape'):
        quaternion_apply([0, 0, 0, 1], [1.0, 2.0])
    with pytest.raises(ConversionError, match='non-finite'):
        quaternion_apply([0, 0, 0, 1], [1.0, math.nan, 0.0])
    with pytest.raises(ConversionError, match='zero quaternion'):
        quaternion_apply([0, 0, 0, 0], [1.0, 0.0, 0.0])


def test_slerp():
    a, b = oracles.random_rotations(20, 5), oracles.random_rotations(20, 6)
    for ra, rb in zip(a, b, strict=True):
        qa, qb = ra.as_quat(), rb.as_quat()
        assert quaternion_slerp(qa, qb, 0.0) == pytest.approx(canonical(qa), abs=1e-15)
        assert quaternion_slerp(qa, qb, 1.0) == pytest.approx(canonical(qb), abs=1e-15)
        key = Rotation.concatenate([ra, rb])
        for t in (0.25, 0.5, 0.9):
            theirs = Slerp([0.0, 1.0], key)([t]).as_quat(canonical=True)[0]
            assert quaternion_slerp(qa, qb, t) == pytest.approx(theirs, abs=1e-14)
        mid = quaternion_slerp(qa, qb, 0.5)
        assert quaternion_angle(qa, mid) == pytest.approx(quaternion_angle(mid, qb), abs=1e-14)
    # Shorter arc: -q is the same rotation.
    assert quaternion_slerp([0, 0, 0, 1.0], [0, 0, -1e-13, -1.0], 0.5) == pytest.approx(
        [0, 0, 5e-14, 1.0], abs=1e-20)
    with pytest.raises(ConversionError, match='t must be'):
        quaternion_slerp([0, 0, 0, 1.0], [0, 0, 1.0, 0], math.nan)


def test_angle_between():
    a, b = oracles.random_rotations(30, 7), oracles.random_rotations(30, 8)
    for ra, rb in zip(a, b, strict=True):
        expected = (ra.inv() * rb).magnitude()
        assert quaternion_angle(ra.as_quat(), rb.as_quat()) == pytest.approx(expected, abs=1e-14)
    q = [0.0, 0.0, 0.0, 1.0]
    tiny = convert([0.0, 0.0, 1e-9], 'rotation_vector', 'quaternion')
    assert quaternion_angle(q, tiny) == pytest.approx(1e-9, rel=1e-12)
    assert quaternion_angle(q, [1.0, 0.0, 0.0, 0.0], degrees=True) == pytest.approx(180.0)
    assert quaternion_angle(q, [0.0, 0.0, 0.0, -1.0]) == 0.0


def test_nearest_rotation():
    rng = np.random.default_rng(9)
    for r in oracles.random_rotations(20, 9):
        noisy = r.as_matrix() + rng.normal(scale=1e-3, size=(3, 3))
        with pytest.raises(ConversionError, match='not orthonormal'):
            convert(list(noisy.ravel()), 'matrix', 'quaternion')
        fixed = np.reshape(matrix_nearest_rotation(noisy), (3, 3))
        assert np.linalg.norm(fixed.T @ fixed - np.eye(3)) <= 1e-14
        assert np.linalg.det(fixed) > 0
        assert np.linalg.norm(fixed - r.as_matrix()) <= 1e-2
        convert(list(fixed.ravel()), 'matrix', 'quaternion')
        # A true rotation is its own nearest rotation.
        assert np.allclose(matrix_nearest_rotation(r.as_matrix().ravel()),
                           r.as_matrix().ravel(), atol=1e-15)
    # A reflection's nearest rotation has det +1.
    fixed = np.reshape(matrix_nearest_rotation(np.diag([1.0, 1.0, -1.0])), (3, 3))
    assert np.linalg.det(fixed) == pytest.approx(1.0)
    for bad, message in ((np.zeros((3, 3)), 'zero matrix'), ([1.0] * 9, 'rank'),
                         ([1.0] * 8, '9 values'), ([math.inf] * 9, 'non-finite'),
                         ('abc', '9 numbers|9 values')):
        with pytest.raises(ConversionError, match=message):
            matrix_nearest_rotation(bad)


def test_transforms():
    rng = np.random.default_rng(10)
    r1, r2 = oracles.random_rotations(2, 10)
    t1, t2 = rng.normal(size=3), rng.normal(size=3)
    a = transform_from_rt(r1.as_matrix(), t1)
    b = transform_from_pose(t2, r2.as_quat())
    assert a.shape == (4, 4) and np.array_equal(a[3], [0, 0, 0, 1])
    assert np.allclose(b[:3, :3], r2.as_matrix(), atol=1e-15)
    ab = transform_multiply(a, b)
    p = rng.normal(size=3)
    assert np.allclose(transform_apply(ab, p), r1.apply(r2.apply(p) + t2) + t1, atol=1e-14)
    inv = transform_inverse(ab)
    assert np.allclose(inv @ ab, np.eye(4), atol=1e-14)
    assert np.allclose(transform_apply(inv, transform_apply(ab, p)), p, atol=1e-14)
    rot, trans = transform_to_rt(a)
    assert np.allclose(rot, r1.as_matrix(), atol=1e-15) and np.allclose(trans, t1)
    trans, quat = transform_to_pose(b)
    assert np.allclose(trans, t2) and np.allclose(quat, r2.as_quat(canonical=True), atol=1e-15)
    pts = rng.normal(size=(5, 3))
    assert np.allclose(transform_apply(a, pts), r1.apply(pts) + t1, atol=1e-14)
    bad = a.copy()
    bad[3, 0] = 1.0
    with pytest.raises(ConversionError, match='bottom row'):
        transform_inverse(bad)
    with pytest.raises(ConversionError, match='not orthonormal'):
        transform_from_rt(np.eye(3) * 2.0, t1)
    with pytest.raises(ConversionError, match='t must have 3 values'):
        transform_from_rt(np.eye(3), [1.0, 2.0])
    with pytest.raises(ConversionError, match='zero quaternion'):
        transform_from_pose(t1, [0, 0, 0, 0])
    with pytest.raises(ConversionError, match='16 values'):
        transform_to_rt(np.eye(3))


def test_cayley_3d_is_gibbs():
    for r in oracles.random_rotations(20, 11):
        g = convert(r.as_quat(), 'quaternion', 'rodrigues')
        assert np.allclose(cayley_from_skew(skew(g)), r.as_matrix(), atol=1e-13)
        assert np.allclose(cayley_to_skew(r.as_matrix()), skew(g), rtol=1e-12, atol=1e-13)
    theta = 0.8  # rotations.md: Rz(theta) <-> s = (0, 0, tan(theta / 2))
    rz = Rotation.from_rotvec([0, 0, theta]).as_matrix()
    assert np.allclose(cayley_to_skew(rz), skew([0, 0, math.tan(theta / 2)]), atol=1e-15)


@pytest.mark.parametrize('n', [2, 4, 5])
def test_cayley_n_dimensions(n):
    rng = np.random.default_rng(n)
    a = rng.normal(size=(n, n))
    s = a - a.T
    r = cayley_from_skew(s)
    assert np.allclose(r.T @ r, np.eye(n), atol=1e-13)
    assert np.linalg.det(r) == pytest.approx(1.0)
    assert np.allclose(cayley_to_skew(r), s, atol=1e-11)


def test_cayley_errors():
    with pytest.raises(ConversionError, match='R \\+ I is singular'):
        cayley_to_skew(np.diag([-1.0, -1.0, 1.0]))
    with pytest.raises(ConversionError, match='R \\+ I is singular'):
        cayley_to_skew(np.diag([-1.0, -1.0, 1.0, 1.0]))  # a half turn in a plane of 4-D
    with pytest.raises(ConversionError, match='not skew-symmetric'):
        cayley_from_skew(np.eye(3))
    with pytest.raises(ConversionError, match='square'):
        cayley_from_skew(np.zeros((2, 3)))
    with pytest.raises(ConversionError, match='not orthonormal'):
        cayley_to_skew(np.eye(3) * 2)
    with pytest.raises(ConversionError, match='det'):
        cayley_to_skew(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ConversionError, match='non-finite'):
        cayley_from_skew([[0.0, math.nan], [-math.nan, 0.0]])
    with pytest.raises(ConversionError, match='square'):
        cayley_from_skew('abc')
