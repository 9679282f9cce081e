"""
Rotation vectors: v = n theta (the so(3) logarithm; OpenCV's and scipy's "rotvec").

Output norm is in [0, pi] (radians) or [0, 180] (degrees=True; the magnitude is then in degrees).
Input of any norm is accepted (the angle is taken modulo 2 pi). The half angle h = |v| / 2 is
computed from v / 2 (rescaled by its largest component if the squares would overflow), so it
never overflows; for h < 1e-4, sin(h) / h uses the series 1 - h^2/6 (truncation error below
1e-18). The inverse uses theta = 2 atan2(|xyz|, w), accurate at every angle including near 0 and
180 degrees. Single and array code evaluate the same expressions in the same order.

"""

import math

import numpy as np

from rot_convert.core.quaternion import canonical, canonical_rows, clean, sumsq_rows

_sqrt = math.sqrt
_hypot = math.hypot
_sin = math.sin
_cos = math.cos
_atan2 = math.atan2
D2R = math.pi / 180.0
R2D = 180.0 / math.pi
SERIES_BELOW = 1e-4


def to_quat(values, conv, degrees):
    """Convert a rotation vector (3 values) to a canonical unit quaternion (x, y, z, w)."""
    try:
        x, y, z = values
        zero = x * 0.0 + y * 0.0 + z * 0.0  # 0.0 for finite numbers, nan otherwise
        if zero != 0.0 or type(zero) is not float:  # numpy scalars: take the careful path
            raise ValueError
    except (TypeError, ValueError):
        x, y, z = clean(values, 3, 'rotation_vector')
    if degrees:
        x, y, z = x * D2R, y * D2R, z * D2R
    hx, hy, hz = 0.5 * x, 0.5 * y, 0.5 * z
    h2 = hx * hx + hy * hy + hz * hz
    if h2 < SERIES_BELOW * SERIES_BELOW:
        k = 0.5 - h2 / 12.0
    else:
        if h2 < 1e300:
            h = _sqrt(h2)
        else:
            big = max(abs(hx), abs(hy), abs(hz))
            ux, uy, uz = hx / big, hy / big, hz / big
            h = big * _sqrt(ux * ux + uy * uy + uz * uz)
        k = _sin(h) * (0.5 / h)
        return canonical(x * k, y * k, z * k, _cos(h))
    return canonical(x * k, y * k, z * k, 1.0 - 0.5 * h2 + h2 * h2 / 24.0)


def _sin_half(x, y, z):
    """|xyz| of a unit quaternion: sqrt of the sum of squares, hypot when it would underflow."""
    s2 = x * x + y * y + z * z
    if s2 < 1e-300:
        return _hypot(x, y, z)
    return _sqrt(s2)


def from_quat(q, conv, degrees):
    """Convert a canonical unit quaternion to [vx, vy, vz] with |v| <= pi."""
    x, y, z, w = q
    s = _sin_half(x, y, z)
    if s == 0.0:
        return [0.0, 0.0, 0.0]
    f = 2.0 * _atan2(s, w) / s
    if degrees:
        f *= R2D
    return [x * f, y * f, z * f]


def to_quat_batch(arr, conv, degrees):
    """Convert (N, 3) rotation vectors to (N, 4) canonical unit quaternions."""
    v = arr * D2R if degrees else arr
    half = 0.5 * v
    with np.errstate(over='ignore', divide='ignore', invalid='ignore'):
        h2 = sumsq_rows(half)
        h = np.sqrt(h2)
        huge = ~(h2 < 1e300)
        if huge.any():
            sub = half[huge]
            big = np.max(np.abs(sub), axis=1)
            h[huge] = big * np.sqrt(sumsq_rows(sub / big[:, None]))
        small = h2 < SERIES_BELOW * SERIES_BELOW
        k = np.where(small, 0.5 - h2 / 12.0, np.sin(h) * (0.5 / h))
        w = np.where(small, 1.0 - 0.5 * h2 + h2 * h2 / 24.0, np.cos(h))
    q = np.empty((arr.shape[0], 4))
    q[:, :3] = v * k[:, None]
    q[:, 3] = w
    return canonical_rows(q)


def sin_half_rows(q):
    """Row-wise |xyz| of unit quaternions, as _sin_half() computes it."""
    xyz = q[:, :3]
    s2 = sumsq_rows(xyz)
    s = np.sqrt(s2)
    tiny = s2 < 1e-300
    if tiny.any():
        sub = xyz[tiny]
        s[tiny] = np.hypot(np.hypot(sub[:, 0], sub[:, 1]), sub[:, 2])
    return s


def from_quat_batch(q, conv, degrees):
    """Convert (N, 4) canonical unit quaternions to (N, 3) rotation vectors."""
    s = sin_half_rows(q)
    with np.errstate(divide='ignore', invalid='ignore'):
        f = np.where(s == 0.0, 0.0, 2.0 * np.arctan2(s, q[:, 3]) / s)
    if degrees:
        f = f * R2D
    return q[:, :3] * f[:, None]
