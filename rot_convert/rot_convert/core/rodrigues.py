"""
Rodrigues (Gibbs) vectors: g = n tan(theta / 2) = (x, y, z) / w, dimensionless.

A rotation by 180 degrees has no Gibbs vector (w = 0, |g| infinite): asking for one is an error.
``GIBBS_180_TOLERANCE`` decides "180 degrees": w is known to an absolute error of about 1e-16, so
the relative error of g is about 1e-16 / |w|; below |w| = 1e-12 (within 2e-12 rad of 180 deg)
that exceeds 1e-4 and the vector is refused. A rotation 1e-9 rad short of 180 deg (w = 5e-10)
still gets its large, accurate vector (|g| = 2e9). Inverse: q = (g, 1) / sqrt(1 + |g|^2).

"""

import numpy as np

from rot_convert.core.errors import ConversionError
from rot_convert.core.quaternion import normalize, normalize_rows

#: |w| below this (unit quaternion) means "180 degrees": no Gibbs vector exists.
GIBBS_180_TOLERANCE = 1e-12


def to_unit_quaternion(values, conv, degrees):
    """Convert a Gibbs vector (3 values) to a canonical unit quaternion (x, y, z, w)."""
    x, y, z = values
    return normalize(x, y, z, 1.0, 'rodrigues')


def _refuse(w):
    raise ConversionError(
        'rodrigues (Gibbs) vector of a 180-degree rotation is not representable '
        '(|w| = %.3g < GIBBS_180_TOLERANCE = %.0e, |g| would be infinite); use rotation_vector, '
        'mrp or quaternion instead' % (w, GIBBS_180_TOLERANCE))


def from_unit_quaternion(q, conv, degrees):
    """Convert a canonical unit quaternion to [gx, gy, gz]; ConversionError at 180 degrees."""
    w = q[3]
    if not abs(w) >= GIBBS_180_TOLERANCE:
        _refuse(w)
    return [q[0] / w, q[1] / w, q[2] / w]


def to_unit_quaternion_rows(arr, conv, degrees):
    """Convert (N, 3) Gibbs vectors to (N, 4) canonical unit quaternions."""
    q = np.empty((arr.shape[0], 4))
    q[:, :3] = arr
    q[:, 3] = 1.0
    return normalize_rows(q, 'rodrigues')


def from_unit_quaternion_rows(q, conv, degrees):
    """Convert (N, 4) canonical unit quaternions to (N, 3) Gibbs vectors; 180 deg is an error."""
    w = q[:, 3]
    bad = ~(np.abs(w) >= GIBBS_180_TOLERANCE)
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        try:
            _refuse(w[row])
        except ConversionError as exc:
            raise ConversionError('row %d: %s' % (row, exc)) from None
    return q[:, :3] / w[:, None]
