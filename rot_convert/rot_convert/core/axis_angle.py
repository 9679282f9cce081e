"""
Axis-angle: 4 values [ax, ay, az, angle], unit axis, angle in [0, pi] (or [0, 180] degrees).

Input axes of any non-zero length are normalised (overflow-safe); a zero axis is an error; any
finite angle is accepted (in degrees reduced exactly modulo 360 first, see
:mod:`rot_convert.core.angles`). The identity is returned as [1, 0, 0, 0]. The angle is
2 atan2(|xyz|, w) and the axis xyz / |xyz| from the quaternion, so both stay accurate near 0 and
near 180 degrees (where R - R^T vanishes); when |xyz| is subnormal, the axis is still a unit
vector (:func:`~rot_convert.core.quaternion.unit_axis`). With w >= 0, atan2(|xyz|, w) is at most
pi / 2, but pi / 2 lies between float(pi / 2) and the next float up, so a faithfully rounded
atan2 (numpy's SIMD one on AVX-512, for example) may return that next float, and the angle
would be pi + 1 ulp: both paths clamp the angle to float(pi) (:data:`PI`), which keeps the
range [0, pi] (and [0, 180] in degrees, as float(pi) * R2D is 180.0).

"""

import math

import numpy as np

from rot_convert.core.angles import R2D, radians, radians_rows
from rot_convert.core.errors import ConversionError
from rot_convert.core.quaternion import (
    canonical,
    canonical_rows,
    sin_half,
    sin_half_rows,
    sumsq_rows,
    unit_axis,
    unit_axis_rows,
)

_sqrt = math.sqrt
_sin = math.sin
_cos = math.cos
_atan2 = math.atan2
#: The largest angle returned, float(pi) (see the module docstring).
PI = math.pi

_ZERO_AXIS = 'axis_angle has a zero axis (norm 0); the axis must be a non-zero 3-vector'


def to_unit_quaternion(values, conv, degrees):
    """Convert axis-angle (ax, ay, az, angle) to a canonical unit quaternion (x, y, z, w)."""
    ax, ay, az, angle = values
    n2 = ax * ax + ay * ay + az * az
    if not 1e-300 < n2 < 1e300:
        big = max(abs(ax), abs(ay), abs(az))
        if big == 0.0:
            raise ConversionError(_ZERO_AXIS)
        ax, ay, az = ax / big, ay / big, az / big
        n2 = ax * ax + ay * ay + az * az
    if degrees:
        angle = radians(angle)
    h = 0.5 * angle
    s = _sin(h) / _sqrt(n2)
    return canonical(ax * s, ay * s, az * s, _cos(h))


def from_unit_quaternion(q, conv, degrees):
    """Convert a canonical unit quaternion to [ax, ay, az, angle], angle in [0, pi]."""
    x, y, z, w = q
    s = sin_half(x, y, z)
    if s == 0.0:
        return [1.0, 0.0, 0.0, 0.0]
    angle = 2.0 * _atan2(s, w)
    if angle > PI:  # atan2 one ulp above float(pi / 2): see the module docstring
        angle = PI
    if degrees:
        angle *= R2D
    if s < 1e-150:  # |xyz| may be subnormal, with fewer than 53 bits: see unit_axis
        x, y, z = unit_axis(x, y, z, s)
        return [x, y, z, angle]
    return [x / s, y / s, z / s, angle]


def to_unit_quaternion_rows(arr, conv, degrees):
    """Convert (N, 4) axis-angles to (N, 4) canonical unit quaternions."""
    axis = arr[:, :3]
    with np.errstate(over='ignore'):
        n2 = sumsq_rows(axis)
    bad = ~((n2 > 1e-300) & (n2 < 1e300))
    if bad.any():
        big = np.max(np.abs(axis[bad]), axis=1)
        if (big == 0.0).any():
            row = int(np.flatnonzero(bad)[np.flatnonzero(big == 0.0)[0]])
            raise ConversionError('row %d: %s' % (row, _ZERO_AXIS))
        axis = axis.copy()
        axis[bad] /= big[:, None]
        n2 = sumsq_rows(axis)
    angle = radians_rows(arr[:, 3]) if degrees else arr[:, 3]
    h = 0.5 * angle
    q = np.empty((arr.shape[0], 4))
    q[:, :3] = axis * (np.sin(h) / np.sqrt(n2))[:, None]
    q[:, 3] = np.cos(h)
    return canonical_rows(q)


def from_unit_quaternion_rows(q, conv, degrees):
    """Convert (N, 4) canonical unit quaternions to (N, 4) axis-angles."""
    s = sin_half_rows(q)
    zero = s == 0.0
    out = np.empty((q.shape[0], 4))
    out[:, :3] = np.where(zero[:, None], np.array([1.0, 0.0, 0.0]), unit_axis_rows(q, s))
    angle = np.minimum(2.0 * np.arctan2(s, q[:, 3]), PI)  # clamped: see the module docstring
    out[:, 3] = angle * R2D if degrees else angle
    return out
