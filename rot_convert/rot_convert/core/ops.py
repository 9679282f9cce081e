"""
Operations on rotations: composition, inverse, applying to vectors, slerp, angle, repair.

Quaternions are single rotations [x, y, z, w] (any non-zero norm; normalised on the way in) and
results are canonical unit quaternions; conventions as in :mod:`rot_convert.core`.

"""

import math

import numpy as np

from rot_convert.core.angles import R2D
from rot_convert.core.errors import ConversionError, describe
from rot_convert.core.inputs import clean, flag, float_array, is_real_number
from rot_convert.core.quaternion import canonical, normalize, sin_half

_hypot = math.hypot
_atan2 = math.atan2
_PI = math.pi


def _unit(q, what='quaternion'):
    """Return q as a canonical unit quaternion (ConversionError for bad input)."""
    x, y, z, w = clean(q, 4, what)
    return normalize(x, y, z, w, what)


def _mul(a, b):
    """Return the Hamilton product a * b of two quaternions (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def quaternion_multiply(q1, q2):
    """
    Compose two rotations: q1 * q2 (Hamilton product), i.e. R(q1) R(q2).

    The result rotates by q2 first, then by q1. Return a canonical unit [x, y, z, w].

    >>> [round(v, 12) for v in quaternion_multiply([0, 0, 1, 1], [0, 0, 1, 1])]  # 90 + 90 deg
    [0.0, 0.0, 1.0, 0.0]

    """
    x, y, z, w = _mul(_unit(q1, 'q1'), _unit(q2, 'q2'))
    return list(normalize(x, y, z, w))


def quaternion_inverse(q):
    """
    Return the inverse rotation (the conjugate) as a canonical unit [x, y, z, w].

    >>> quaternion_inverse([0.0, 0.0, 0.6, 0.8])
    [-0.0, -0.0, -0.6, 0.8]

    """
    x, y, z, w = _unit(q)
    return list(canonical(-x, -y, -z, w))


def quaternion_apply(q, vectors):
    """
    Rotate vectors: v' = R(q) v.

    Parameters
    ----------
    q : sequence of 4 floats
        [x, y, z, w], any non-zero norm.
    vectors : sequence of 3 floats, or (N, 3) array-like
        One vector (returns a list) or N vectors as rows (returns an (N, 3) array). Vectors of
        any finite size are rotated without overflow; a result beyond the float range (only
        possible for components near 1.8e308) is a ConversionError.

    Examples
    --------
    >>> [round(v, 12) for v in quaternion_apply([0, 0, 1, 1], [1.0, 0.0, 0.0])]
    [0.0, 1.0, 0.0]

    """
    x, y, z, w = _unit(q)
    arr = float_array(vectors, 'vectors', '3 numbers or an (N, 3) array')
    if arr.ndim not in (1, 2) or arr.shape[-1] != 3:
        raise ConversionError('vectors must have shape (3,) or (N, 3), got %s' % (arr.shape,))
    rows = np.atleast_2d(arr)
    # Rotate v / s, s = the row's largest |component|: the cross products cannot overflow.
    scale = np.max(np.abs(rows), axis=1, keepdims=True) if len(rows) else np.ones((0, 1))
    scale[scale == 0.0] = 1.0
    v = rows / scale
    u = np.array([x, y, z])
    t = 2.0 * np.cross(u, v)
    with np.errstate(over='ignore'):
        out = (v + w * t + np.cross(u, t)) * scale
    _check_finite(out, 'rotated vectors')
    if arr.ndim == 1:
        return [float(value) for value in out[0]]
    return out


def _check_finite(out, what):
    """Raise ConversionError when a result left the float range."""
    if not np.isfinite(out).all():
        raise ConversionError('%s exceed the float range (|value| > 1.8e308)' % what)


def quaternion_slerp(q0, q1, t):
    """
    Spherical linear interpolation from q0 (t = 0) to q1 (t = 1) along the shorter arc.

    Any finite t is accepted (outside [0, 1] extrapolates). Return a canonical unit
    [x, y, z, w]. Computed as q0 d^t with d = q0^-1 q1 (sign chosen so that its w >= 0, the
    shorter arc): d^t = (sin(t W) n, cos(t W)) with W = atan2(|d_xyz|, d_w) and n the unit
    axis of d, so nothing cancels at small arcs, equal rotations give q0 for every t, and a
    large t is reduced exactly by libm's sin and cos. Raise ConversionError only when t W is
    beyond the float range (|t| above about 1e308).

    >>> [round(v, 12) for v in quaternion_slerp([0, 0, 0, 1], [0, 0, 1, 0], 0.5)]
    [0.0, 0.0, 0.707106781187, 0.707106781187]

    """
    a = _unit(q0, 'q0')
    b = _unit(q1, 'q1')
    if not is_real_number(t):
        raise ConversionError('t must be a number, got %s' % describe(t))
    try:
        t = float(t)
    except (TypeError, ValueError, OverflowError):
        raise ConversionError('t must be a finite number, got %s' % describe(t)) from None
    if not math.isfinite(t):
        raise ConversionError('t must be finite, got %r' % t)
    ax, ay, az, aw = a
    dx, dy, dz, dw = _mul((-ax, -ay, -az, aw), b)
    if dw < 0.0:
        dx, dy, dz, dw = -dx, -dy, -dz, -dw
    s = sin_half(dx, dy, dz)
    if s == 0.0:  # the same rotation: every t gives q0
        return list(a)
    half = _atan2(s, dw) * t
    if not math.isfinite(half):
        raise ConversionError('t * arc angle is beyond the float range (t = %r)' % t)
    k = math.sin(half) / s
    x, y, z, w = _mul(a, (dx * k, dy * k, dz * k, math.cos(half)))
    return list(normalize(x, y, z, w))


def quaternion_angle(q1, q2, *, degrees=False):
    """
    Return the angle of the rotation taking q1 to q2 (the geodesic distance), in [0, pi].

    Computed as 4 atan2(|q1 - q2|, |q1 + q2|) with the signs aligned, accurate also for tiny
    angles (no acos). Radians unless ``degrees`` (True or False only).

    >>> round(quaternion_angle([0, 0, 0, 1], [0, 0, 1, 1], degrees=True), 9)
    90.0

    """
    degrees = flag(degrees, 'degrees')
    a = _unit(q1, 'q1')
    b = _unit(q2, 'q2')
    if sum(p * r for p, r in zip(a, b, strict=True)) < 0.0:
        b = tuple(-v for v in b)
    diff = _hypot(*(p - r for p, r in zip(a, b, strict=True)))
    summ = _hypot(*(p + r for p, r in zip(a, b, strict=True)))
    angle = 4.0 * _atan2(diff, summ)
    if angle > _PI:  # diff <= summ, so atan2 <= pi / 4, but a faithful atan2 may be 1 ulp above
        angle = _PI
    return angle * R2D if degrees else angle


def matrix_nearest_rotation(matrix):
    """
    Return the rotation nearest (Frobenius) to a 3x3 matrix, as 9 row-major values.

    Only on explicit request: convert() rejects non-orthonormal input instead. Uses the SVD
    M = U S V^T and returns U diag(1, 1, d) V^T with d = sign det(U V^T), so det = +1.
    Accepts 9 values or a 3x3 nested sequence; raises ConversionError for non-finite or
    rank-deficient (rank < 2) input, where the nearest rotation is not unique.

    >>> matrix_nearest_rotation([2, 0, 0, 0, 2, 0, 0, 0, 2])
    [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]

    """
    arr = float_array(matrix, 'matrix', '9 numbers or 3x3')
    if arr.size != 9 or arr.ndim not in (1, 2):
        raise ConversionError('matrix must have 9 values (or 3x3), got shape %s' % (arr.shape,))
    m = arr.reshape(3, 3)
    scale = np.abs(m).max()
    if scale == 0.0:
        raise ConversionError('zero matrix has no nearest rotation')
    u, s, vt = np.linalg.svd(m / scale)
    if s[1] <= 1e-12 * s[0]:
        raise ConversionError('matrix has rank < 2; its nearest rotation is not unique')
    d = 1.0 if np.linalg.det(u @ vt) > 0.0 else -1.0
    r = (u * np.array([1.0, 1.0, d])) @ vt
    return [float(v) for v in r.ravel()]
