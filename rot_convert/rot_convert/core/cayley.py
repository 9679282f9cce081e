"""
Cayley's formula in n dimensions: skew-symmetric S <-> rotation R.

    S = (R - I)(R + I)^-1        R = (I - S)^-1 (I + S)        (seed Eqs. 1.9, 1.10)

Any real n x n skew S gives a rotation (I - S is always invertible since S has imaginary
eigenvalues). The inverse needs R + I invertible: it fails exactly when R has eigenvalue -1 (a
half turn in some plane; for n = 3 a 180-degree rotation). In 3-D, S is the cross-product matrix
of the Gibbs vector g = n tan(theta / 2): S = [[0, -gz, gy], [gz, 0, -gx], [-gy, gx, 0]].

"""

import numpy as np

from rot_convert.core.errors import ConversionError
from rot_convert.core.gibbs import GIBBS_180_TOLERANCE
from rot_convert.core.matrix import ORTHONORMAL_TOLERANCE

#: Relative tolerance on ||S + S^T|| for accepting a matrix as skew-symmetric.
SKEW_TOLERANCE = 1e-9


def _square(matrix, what):
    try:
        arr = np.array(matrix, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ConversionError('%s must be a square n x n array of numbers' % what) from None
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1] or arr.shape[0] < 1:
        raise ConversionError('%s must be square n x n, got shape %s' % (what, arr.shape))
    if not np.isfinite(arr).all():
        raise ConversionError('%s contains non-finite values' % what)
    return arr


def cayley_from_skew(skew):
    """
    Return the rotation R = (I - S)^-1 (I + S) of an n x n skew-symmetric matrix S.

    Raises ConversionError if S is not square, finite and skew-symmetric (||S + S^T|| within
    SKEW_TOLERANCE relative to max(1, ||S||)).

    """
    s = _square(skew, 'skew')
    asym = np.linalg.norm(s + s.T)
    if not asym <= SKEW_TOLERANCE * max(1.0, np.linalg.norm(s)):
        raise ConversionError('skew matrix is not skew-symmetric: ||S + S^T|| = %.3g' % asym)
    s = 0.5 * (s - s.T)
    eye = np.eye(len(s))
    return np.linalg.solve(eye - s, eye + s)


def cayley_to_skew(rotation):
    """
    Return S = (R - I)(R + I)^-1 for an n x n rotation R.

    Raises ConversionError if R is not orthonormal with det > 0 (ORTHONORMAL_TOLERANCE), or if
    R + I is singular (smallest singular value < 2 * GIBBS_180_TOLERANCE; R has eigenvalue -1,
    e.g. a 180-degree rotation in 3-D), where no skew matrix exists.

    """
    r = _square(rotation, 'rotation')
    n = len(r)
    eye = np.eye(n)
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
