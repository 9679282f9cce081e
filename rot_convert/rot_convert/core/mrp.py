"""
Modified Rodrigues parameters: p = n tan(theta / 4) = (x, y, z) / (1 + w), dimensionless.

Output (from a canonical quaternion, w >= 0) has |p| <= 1, for the exact norm: within about
4e-15 of a half turn (w < :data:`NEAR_HALF_TURN_W`, where |p| is 1 to a few ulp) p is moved by an
ulp or two towards 0 where needed (:func:`rot_convert.core.quaternion.within_norm`), on both
paths. Input of any size is accepted: when
|p| > 1 the shadow set -p / |p|^2 (the same rotation) is used, which also keeps |p|^2 from
overflowing. Inverse: w = (1 - |p|^2) / (1 + |p|^2), xyz = 2 p / (1 + |p|^2).

"""

import math

import numpy as np

from rot_convert.core.quaternion import canonical, canonical_rows, sumsq_rows, within_norm

_sqrt = math.sqrt
#: w below which the exact norm of the result is checked against 1.
NEAR_HALF_TURN_W = 4e-15


def _shadow(x, y, z):
    """Return -p / |p|^2 without overflow or underflow of |p|^2."""
    big = max(abs(x), abs(y), abs(z))
    ux, uy, uz = x / big, y / big, z / big
    nu = _sqrt(ux * ux + uy * uy + uz * uz)
    f = -1.0 / nu / nu / big
    return ux * f, uy * f, uz * f


def to_unit_quaternion(values, conv, degrees):
    """Convert MRPs (3 values) to a canonical unit quaternion (x, y, z, w)."""
    x, y, z = values
    n2 = x * x + y * y + z * z  # inf when huge: the shadow set below handles it
    if not n2 <= 1.0:
        x, y, z = _shadow(x, y, z)
        n2 = x * x + y * y + z * z
    d = 1.0 / (1.0 + n2)
    t = 2.0 * d
    return canonical(x * t, y * t, z * t, (1.0 - n2) * d)


def from_unit_quaternion(q, conv, degrees):
    """Convert a canonical unit quaternion to [px, py, pz] with |p| <= 1."""
    d = 1.0 + q[3]
    if q[3] < NEAR_HALF_TURN_W:  # |p| is 1 to a few ulp: keep its exact norm <= 1
        return list(within_norm(q[0] / d, q[1] / d, q[2] / d, 1.0))
    return [q[0] / d, q[1] / d, q[2] / d]


def to_unit_quaternion_rows(arr, conv, degrees):
    """Convert (N, 3) MRPs to (N, 4) canonical unit quaternions."""
    p = arr
    with np.errstate(over='ignore', invalid='ignore'):
        n2 = sumsq_rows(p)
    outside = ~(n2 <= 1.0)
    if outside.any():
        p = p.copy()
        sub = p[outside]
        big = np.max(np.abs(sub), axis=1)
        u = sub / big[:, None]
        nu = np.sqrt(sumsq_rows(u))
        p[outside] = u * (-1.0 / nu / nu / big)[:, None]
        n2 = sumsq_rows(p)
    d = 1.0 / (1.0 + n2)
    q = np.empty((arr.shape[0], 4))
    q[:, :3] = p * (2.0 * d)[:, None]
    q[:, 3] = (1.0 - n2) * d
    return canonical_rows(q)


def from_unit_quaternion_rows(q, conv, degrees):
    """Convert (N, 4) canonical unit quaternions to (N, 3) MRPs."""
    out = q[:, :3] / (1.0 + q[:, 3])[:, None]
    for row in np.flatnonzero(q[:, 3] < NEAR_HALF_TURN_W):  # as from_unit_quaternion()
        out[row] = within_norm(*out[row].tolist(), 1.0)
    return out
