"""
Rotation vectors: v = n theta (the so(3) logarithm; OpenCV's and scipy's "rotvec").

Output norm is in [0, pi] (radians) or [0, 180] (degrees=True; the magnitude is then in degrees).
Input of any norm is accepted (the angle is taken modulo 2 pi). The half angle h = |v| / 2 is
computed from v / 2 (rescaled by its largest component if the squares would overflow), so it
never overflows; for h < 1e-4, sin(h) / h uses the series 1 - h^2/6 (truncation error below
1e-18). In degrees, a magnitude of 360 or more is first reduced exactly modulo 360 (see
:mod:`rot_convert.core.angles`); the magnitude itself is the rounded norm of the components
(exact for a vector along an axis), in degrees as in radians. The inverse uses
theta = 2 atan2(|xyz|, w), accurate at every angle including near 0 and 180 degrees. With
w >= 0, atan2(|xyz|, w) is at most pi / 2, but a faithfully rounded atan2 (numpy's SIMD one on
AVX-512, for example) may return the float one ulp above float(pi / 2), as pi / 2 lies between the
two: both paths clamp it to float(pi / 2), so theta <= float(pi) (180.0 in degrees). The norm of
the returned vector is within an ulp or two of theta; within about 2e-15 rad of a half turn
(:data:`NEAR_HALF_TURN`) the vector is also moved by an ulp or two towards 0 where needed
(:func:`rot_convert.core.quaternion.within_norm`), so that its exact norm is <= float(pi) (180.0
in degrees), on both paths.

"""

import math

import numpy as np

from rot_convert.core.angles import D2R, R2D
from rot_convert.core.quaternion import (
    canonical,
    canonical_rows,
    sin_half,
    sin_half_rows,
    sumsq_rows,
    within_norm,
)

_sqrt = math.sqrt
_fmod = math.fmod
_sin = math.sin
_cos = math.cos
_atan2 = math.atan2
HALF_PI = 0.5 * math.pi
SERIES_BELOW = 1e-4
#: Half angle (rad) above which the exact norm of the result is checked against its limit.
NEAR_HALF_TURN = HALF_PI * (1.0 - 16 * 2.0 ** -53)
_LIMIT = {False: math.pi, True: 180.0}


def _reduce_degrees(x, y, z):
    """Return (x, y, z) scaled so that the magnitude (degrees) is reduced modulo 360."""
    big = max(abs(x), abs(y), abs(z))
    if big <= 180.0:  # |v| < 360: nothing to reduce
        return x, y, z
    ux, uy, uz = x / big, y / big, z / big
    nu = _sqrt(ux * ux + uy * uy + uz * uz)  # as the rows code: huge results hinge on its ulp
    theta = big * nu
    if theta < math.inf:
        reduced = _fmod(theta, 360.0)
    else:  # |v| beyond the float range: its rounding (2e292 degrees) exceeds a turn anyway
        reduced = _fmod(_fmod(big, 360.0) * nu, 360.0)
    f = reduced / nu
    return ux * f, uy * f, uz * f


def to_unit_quaternion(values, conv, degrees):
    """Convert a rotation vector (3 values) to a canonical unit quaternion (x, y, z, w)."""
    x, y, z = values
    if degrees:
        x, y, z = _reduce_degrees(x, y, z)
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


def from_unit_quaternion(q, conv, degrees):
    """Convert a canonical unit quaternion to [vx, vy, vz] with |v| <= pi."""
    x, y, z, w = q
    s = sin_half(x, y, z)
    if s == 0.0:
        return [0.0, 0.0, 0.0]
    half = _atan2(s, w)
    if half > HALF_PI:  # one ulp above float(pi / 2): see the module docstring
        half = HALF_PI
    f = 2.0 * half / s
    if degrees:
        f *= R2D
    if half > NEAR_HALF_TURN:  # keep the exact norm within float(pi) or 180
        return list(within_norm(x * f, y * f, z * f, _LIMIT[degrees]))
    return [x * f, y * f, z * f]


def _reduce_degrees_rows(v):
    """Return (N, 3) rotation vectors in degrees with magnitudes reduced modulo 360."""
    big = np.max(np.abs(v), axis=1)
    far = big > 180.0
    if not far.any():
        return v
    v = v.copy()
    sub = v[far]
    u = sub / big[far, None]
    nu = np.sqrt(sumsq_rows(u))
    with np.errstate(over='ignore'):
        theta = big[far] * nu
    finite = np.isfinite(theta)
    reduced = np.where(finite, np.fmod(np.where(finite, theta, 1.0), 360.0),
                       np.fmod(np.fmod(big[far], 360.0) * nu, 360.0))
    v[far] = u * (reduced / nu)[:, None]
    return v


def to_unit_quaternion_rows(arr, conv, degrees):
    """Convert (N, 3) rotation vectors to (N, 4) canonical unit quaternions."""
    v = _reduce_degrees_rows(arr) * D2R if degrees else arr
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


def from_unit_quaternion_rows(q, conv, degrees):
    """Convert (N, 4) canonical unit quaternions to (N, 3) rotation vectors."""
    s = sin_half_rows(q)
    with np.errstate(divide='ignore', invalid='ignore'):
        half = np.minimum(np.arctan2(s, q[:, 3]), HALF_PI)  # clamped: see the module docstring
        f = np.where(s == 0.0, 0.0, 2.0 * half / s)
    if degrees:
        f = f * R2D
    out = q[:, :3] * f[:, None]
    for row in np.flatnonzero(half > NEAR_HALF_TURN):  # as from_unit_quaternion()
        out[row] = within_norm(*out[row].tolist(), _LIMIT[degrees])
    return out
