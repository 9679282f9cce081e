"""
Rotation vectors: v = n theta (the so(3) logarithm; OpenCV's and scipy's "rotvec").

Output norm is in [0, pi] (radians) or [0, 180] (degrees=True; the magnitude is then in degrees).
Input of any norm is accepted (the angle is taken modulo 2 pi). Half angle h = |v| / 2 is
computed as hypot(v/2) so it never overflows; for h < 1e-4 sin(h)/h uses the series
1 - h^2/6 (truncation error below 1e-18). The inverse uses theta = 2 atan2(|xyz|, w), which is
accurate at every angle, including near 0 and 180 degrees.

"""

import math

import numpy as np

from rot_convert.core.quaternion import canonical, canonical_rows, clean

_hypot = math.hypot
_sin = math.sin
_cos = math.cos
_atan2 = math.atan2
D2R = math.pi / 180.0
R2D = 180.0 / math.pi
SERIES_BELOW = 1e-4


def to_quat(values, conv, degrees):
    """Rotation vector (3 values) -> canonical unit quaternion (x, y, z, w)."""
    try:
        x, y, z = values
        if x * 0.0 + y * 0.0 + z * 0.0 != 0.0:
            raise ValueError
    except (TypeError, ValueError):
        x, y, z = clean(values, 3, 'rotation_vector')
    if degrees:
        x, y, z = x * D2R, y * D2R, z * D2R
    h = _hypot(0.5 * x, 0.5 * y, 0.5 * z)
    if h < SERIES_BELOW:
        k = 0.5 - h * h / 12.0
    else:
        k = _sin(h) * (0.5 / h)
    return canonical(x * k, y * k, z * k, _cos(h))


def from_quat(q, conv, degrees):
    """Canonical unit quaternion -> [vx, vy, vz] with |v| <= pi."""
    x, y, z, w = q
    s = _hypot(x, y, z)
    if s == 0.0:
        return [0.0, 0.0, 0.0]
    f = 2.0 * _atan2(s, w) / s
    if degrees:
        f *= R2D
    return [x * f, y * f, z * f]


def to_quat_batch(arr, conv, degrees):
    """(N, 3) rotation vectors -> (N, 4) canonical unit quaternions."""
    v = arr * D2R if degrees else arr
    half = 0.5 * v
    h = np.hypot(np.hypot(half[:, 0], half[:, 1]), half[:, 2])
    small = h < SERIES_BELOW
    with np.errstate(divide='ignore', invalid='ignore'):
        k = np.where(small, 0.5 - h * h / 12.0, np.sin(h) * (0.5 / h))
    q = np.empty((arr.shape[0], 4))
    q[:, :3] = v * k[:, None]
    q[:, 3] = np.cos(h)
    return canonical_rows(q)


def from_quat_batch(q, conv, degrees):
    """(N, 4) canonical unit quaternions -> (N, 3) rotation vectors."""
    xyz = q[:, :3]
    s = np.hypot(np.hypot(xyz[:, 0], xyz[:, 1]), xyz[:, 2])
    with np.errstate(divide='ignore', invalid='ignore'):
        f = np.where(s == 0.0, 0.0, 2.0 * np.arctan2(s, q[:, 3]) / s)
    if degrees:
        f = f * R2D
    return xyz * f[:, None]
