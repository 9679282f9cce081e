"""
Cayley's formula in n dimensions: skew-symmetric S <-> rotation R.

    S = (R - I)(R + I)^-1        R = (I - S)^-1 (I + S)        (seed Eqs. 1.9, 1.10)

Any real n x n skew S gives a rotation (I - S is always invertible since S has imaginary
eigenvalues). For n = 2 and n = 3 the rotation is computed in closed form from the angle
2 atan(s) or the Gibbs vector (exact for skew matrices of any finite size); for n >= 4 by a
linear solve, scaled so that huge entries cannot overflow, which loses digits in proportion to
||S|| (a result that is not orthonormal within ORTHONORMAL_TOLERANCE is refused).

The inverse needs R + I invertible: it fails exactly when R has eigenvalue -1 (a half turn in
some plane; for n = 3 a 180-degree rotation). In 3-D, S is the cross-product matrix
of the Gibbs vector g = n tan(theta / 2): S = [[0, -gz, gy], [gz, 0, -gx], [-gy, gx, 0]].

"""

import math

import numpy as np

from rot_convert.core import matrix as matrix_module
from rot_convert.core.errors import ConversionError
from rot_convert.core.inputs import float_array
from rot_convert.core.matrix import ORTHONORMAL_TOLERANCE
from rot_convert.core.quaternion import normalize
from rot_convert.core.rodrigues import GIBBS_180_TOLERANCE

#: Relative tolerance on ||S + S^T|| for accepting a matrix as skew-symmetric.
SKEW_TOLERANCE = 1e-9


def _square(matrix, what):
    """Return a finite square float array (ConversionError otherwise)."""
    arr = np.array(float_array(matrix, what, 'a square n x n array of numbers'))
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1] or arr.shape[0] < 1:
        raise ConversionError('%s must be square n x n, got shape %s' % (what, arr.shape))
    return arr


def cayley_from_skew(skew):
    """
    Return the rotation R = (I - S)^-1 (I + S) of an n x n skew-symmetric matrix S.

    Raise ConversionError if S is not square, finite and skew-symmetric (||S + S^T|| within
    SKEW_TOLERANCE relative to max(1, ||S||)).

    >>> cayley_from_skew([[0.0, -1.0], [1.0, 0.0]]).round(12).tolist()  # 2 atan(1) = 90 deg
    [[0.0, -1.0], [1.0, 0.0]]

    """
    s = _square(skew, 'skew')
    n = len(s)
    scale = max(1.0, float(np.abs(s).max()))
    u = s / scale  # entries <= 1: the norms below cannot overflow
    asym = float(np.linalg.norm(u + u.T))
    if not asym <= SKEW_TOLERANCE * max(1.0 / scale, float(np.linalg.norm(u))):
        raise ConversionError('skew matrix is not skew-symmetric: ||S + S^T|| / max |S| = %.3g'
                              % asym)
    s = 0.5 * s - 0.5 * s.T
    if n == 1:
        return np.ones((1, 1))
    if n == 2:
        angle = 2.0 * math.atan(s[1, 0])
        c, si = math.cos(angle), math.sin(angle)
        return np.array([[c, -si], [si, c]])
    if n == 3:  # S is the cross-product matrix of the Gibbs vector g
        q = normalize(float(s[2, 1]), float(s[0, 2]), float(s[1, 0]), 1.0, 'skew')
        return np.reshape(matrix_module.from_unit_quaternion(q, None, False), (3, 3))
    eye = np.eye(n)
    with np.errstate(all='ignore'):
        try:  # (I - S)^-1 (I + S) = (I/c - S/c)^-1 (I/c + S/c)
            r = np.linalg.solve(eye / scale - s / scale, eye / scale + s / scale)
        except np.linalg.LinAlgError:
            r = None
        ok = r is not None and np.isfinite(r).all() \
            and np.linalg.norm(r.T @ r - eye) <= ORTHONORMAL_TOLERANCE
    if not ok:
        raise ConversionError('skew matrix too large for an accurate %d-D Cayley transform '
                              '(max |S| = %.3g)' % (n, scale))
    return r


def cayley_to_skew(rotation):
    """
    Return S = (R - I)(R + I)^-1 for an n x n rotation R.

    Raise ConversionError if R is not orthonormal with det > 0 (ORTHONORMAL_TOLERANCE), or if
    R + I is singular (smallest singular value < 2 * GIBBS_180_TOLERANCE; R has eigenvalue -1,
    e.g. a 180-degree rotation in 3-D), where no skew matrix exists.

    >>> cayley_to_skew([[0.0, -1.0], [1.0, 0.0]]).round(12).tolist()
    [[0.0, -1.0], [1.0, 0.0]]

    """
    r = _square(rotation, 'rotation')
    n = len(r)
    eye = np.eye(n)
    with np.errstate(all='ignore'):  # huge entries: err is inf, and the matrix refused
        err = np.linalg.norm(r.T @ r - eye)
    if not err <= ORTHONORMAL_TOLERANCE:
        raise ConversionError('rotation is not orthonormal: ||R^T R - I|| = %.3g > %.3g'
                              % (err, ORTHONORMAL_TOLERANCE))
    det = np.linalg.det(r)
    if not det > 0.0:
        raise ConversionError('rotation has det = %.6g <= 0: a reflection' % det)
    sigma = np.linalg.svd(r + eye, compute_uv=False).min()
    if sigma < 2.0 * GIBBS_180_TOLERANCE:
        raise ConversionError(
            'R + I is singular (smallest singular value %.3g): R has eigenvalue -1 (a half turn, '
            'e.g. 180 degrees in 3-D), so it has no Cayley skew matrix' % sigma)
    # S = (R - I)(R + I)^-1  <=>  S^T = (R + I)^-T (R - I)^T
    s = np.linalg.solve((r + eye).T, (r - eye).T).T
    return 0.5 * (s - s.T)
