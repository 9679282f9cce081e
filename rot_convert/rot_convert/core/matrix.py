"""
Rotation matrices: 9 values, row-major (r00, r01, r02, r10, ..., r22).

An input matrix must be finite, orthonormal within :data:`ORTHONORMAL_TOLERANCE` (Frobenius norm
of R^T R - I) and have det R > 0; otherwise ConversionError says how far off it is. Use
:func:`rot_convert.core.ops.matrix_nearest_rotation` explicitly to repair a matrix.

Matrix -> quaternion is Shepperd's method: the largest of (trace, r00, r11, r22) is the pivot, so
the division is always by a number >= 1/2 (the plain trace formula fails near 180 degrees).

"""

import math

import numpy as np

from rot_convert.core.errors import ConversionError
from rot_convert.core.inputs import clean
from rot_convert.core.quaternion import canonical, canonical_rows, sumsq_rows

_sqrt = math.sqrt

#: Frobenius norm of R^T R - I above which an input matrix is rejected.
ORTHONORMAL_TOLERANCE = 1e-6
#: to_unit_quaternion refuses non-finite values itself (they make ||R^T R - I|| nan or inf, which
#: fails the tolerance), so the hub's guard need not test them (see
#: :mod:`rot_convert.core.conversion`).
REFUSES_NON_FINITE = True


def _orthonormality(r00, r01, r02, r10, r11, r12, r20, r21, r22, sqrt=_sqrt):
    """
    Return (||R^T R - I||_F, det R).

    Plain arithmetic: the same function serves one matrix (floats, math.sqrt) and arrays of
    matrices (columns, numpy.sqrt).

    """
    # Columns dot products.
    c00 = r00 * r00 + r10 * r10 + r20 * r20 - 1.0
    c11 = r01 * r01 + r11 * r11 + r21 * r21 - 1.0
    c22 = r02 * r02 + r12 * r12 + r22 * r22 - 1.0
    c01 = r00 * r01 + r10 * r11 + r20 * r21
    c02 = r00 * r02 + r10 * r12 + r20 * r22
    c12 = r01 * r02 + r11 * r12 + r21 * r22
    err = sqrt(c00 * c00 + c11 * c11 + c22 * c22 + 2.0 * (c01 * c01 + c02 * c02 + c12 * c12))
    det = (r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20)
           + r02 * (r10 * r21 - r11 * r20))
    return err, det


def shepperd(r00, r01, r02, r10, r11, r12, r20, r21, r22):
    """Return an unnormalised quaternion (x, y, z, w) of a rotation matrix (Shepperd pivot)."""
    trace = r00 + r11 + r22
    if trace >= r00 and trace >= r11 and trace >= r22:
        return (r21 - r12, r02 - r20, r10 - r01, 1.0 + trace)
    if r00 >= r11 and r00 >= r22:
        return (1.0 + r00 - r11 - r22, r01 + r10, r02 + r20, r21 - r12)
    if r11 >= r22:
        return (r01 + r10, 1.0 - r00 + r11 - r22, r12 + r21, r02 - r20)
    return (r02 + r20, r12 + r21, 1.0 - r00 - r11 + r22, r10 - r01)


def check_matrix(values):
    """Check 9 plain floats (row-major) as a rotation matrix; return them as a tuple."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = values
    err, det = _orthonormality(r00, r01, r02, r10, r11, r12, r20, r21, r22)
    if not err <= ORTHONORMAL_TOLERANCE:
        clean(values, 9, 'matrix')  # a non-finite value makes err nan or inf: named first
        raise ConversionError(
            'matrix is not orthonormal: ||R^T R - I|| = %.3g > %.3g (ORTHONORMAL_TOLERANCE); '
            'use matrix_nearest_rotation() to repair it explicitly'
            % (err, ORTHONORMAL_TOLERANCE))
    if not det > 0.0:
        raise ConversionError('matrix has det = %.6g <= 0: a reflection, not a rotation' % det)
    return r00, r01, r02, r10, r11, r12, r20, r21, r22


def to_unit_quaternion(values, conv, degrees):
    """Convert a rotation matrix (9 values, row-major) to a canonical unit quaternion."""
    x, y, z, w = shepperd(*check_matrix(values))
    n = _sqrt(x * x + y * y + z * z + w * w)
    return canonical(x / n, y / n, z / n, w / n)


def from_unit_quaternion(q, conv, degrees):
    """Convert a unit quaternion (x, y, z, w) to 9 row-major matrix entries."""
    x, y, z, w = q
    xx, yy, zz, ww = x * x, y * y, z * z, w * w
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    # Diagonal as (w^2 + x^2) - (y^2 + z^2) etc.: for |q| = 1 equal to 1 - 2 (y^2 + z^2), but
    # rounded better (worst error over 1e6 random rotations 1.1e-15 instead of 1.8e-15).
    return [
        (ww + xx) - (yy + zz), 2.0 * (xy - wz), 2.0 * (xz + wy),
        2.0 * (xy + wz), (ww + yy) - (xx + zz), 2.0 * (yz - wx),
        2.0 * (xz - wy), 2.0 * (yz + wx), (ww + zz) - (xx + yy),
    ]


# ---------------------------------------------------------------------------------------------
# Arrays.

def check_matrix_rows(arr):
    """Validate an (N, 9) array of row-major matrices; raise naming the first bad row."""
    with np.errstate(over='ignore', invalid='ignore'):
        err, det = _orthonormality(*(arr[:, k] for k in range(9)), sqrt=np.sqrt)
    bad = ~(err <= ORTHONORMAL_TOLERANCE)
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ConversionError(
            'matrix in row %d is not orthonormal: ||R^T R - I|| = %.3g > %.3g '
            '(ORTHONORMAL_TOLERANCE); %d of %d rows fail'
            % (row, err[row], ORTHONORMAL_TOLERANCE, int(bad.sum()), len(arr)))
    bad = ~(det > 0.0)
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ConversionError('matrix in row %d has det = %.6g <= 0: a reflection, not a rotation'
                              % (row, det[row]))


def shepperd_rows(arr):
    """Unnormalised quaternions (N, 4) of (N, 9) matrices: shepperd() row by row, vectorised."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = (arr[:, k] for k in range(9))
    trace = r00 + r11 + r22
    # The pivot decided by the same comparisons, in the same order, as shepperd().
    c0 = (trace >= r00) & (trace >= r11) & (trace >= r22)
    c1 = (r00 >= r11) & (r00 >= r22)
    c2 = r11 >= r22
    sxw, syw, szw = r21 - r12, r02 - r20, r10 - r01
    sxy, sxz, syz = r01 + r10, r02 + r20, r12 + r21
    q = np.empty((arr.shape[0], 4))
    q[:, 0] = np.where(c0, sxw, np.where(c1, 1.0 + r00 - r11 - r22, np.where(c2, sxy, sxz)))
    q[:, 1] = np.where(c0, syw, np.where(c1, sxy, np.where(c2, 1.0 - r00 + r11 - r22, syz)))
    q[:, 2] = np.where(c0, szw, np.where(c1, sxz, np.where(c2, syz, 1.0 - r00 - r11 + r22)))
    q[:, 3] = np.where(c0, 1.0 + trace, np.where(c1, sxw, np.where(c2, syw, szw)))
    return q


def to_unit_quaternion_rows(arr, conv, degrees):
    """Convert (N, 9) rotation matrices to (N, 4) canonical unit quaternions."""
    check_matrix_rows(arr)
    q = shepperd_rows(arr)
    q /= np.sqrt(sumsq_rows(q))[:, None]
    return canonical_rows(q)


def from_unit_quaternion_rows(q, conv, degrees):
    """Convert (N, 4) unit quaternions to (N, 9) row-major matrices."""
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    out = np.empty((q.shape[0], 9))
    xx, yy, zz, ww = x * x, y * y, z * z, w * w
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    out[:, 0] = (ww + xx) - (yy + zz)
    out[:, 1] = 2.0 * (xy - wz)
    out[:, 2] = 2.0 * (xz + wy)
    out[:, 3] = 2.0 * (xy + wz)
    out[:, 4] = (ww + yy) - (xx + zz)
    out[:, 5] = 2.0 * (yz - wx)
    out[:, 6] = 2.0 * (xz - wy)
    out[:, 7] = 2.0 * (yz + wx)
    out[:, 8] = (ww + zz) - (xx + yy)
    return out
