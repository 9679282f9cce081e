"""
Homogeneous transforms: x -> R x + t as the 4x4 T = [[R, t], [0, 0, 0, 1]].

Composition is the matrix product (T1 T2 applies T2 first); the inverse is
[[R^T, -R^T t], [0, 1]]. A pose is (t, q) with q = [x, y, z, w]. Arrays returned are numpy
float arrays; R must pass the same checks as convert()'s matrix input.

"""

import numpy as np

from rot_convert.core.convert import convert
from rot_convert.core.errors import ConversionError


def _array(values, shape, what):
    try:
        arr = np.array(values, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ConversionError('%s must be numbers of shape %s' % (what, shape)) from None
    if arr.size != int(np.prod(shape)):
        raise ConversionError('%s must have %d values (shape %s), got shape %s'
                              % (what, int(np.prod(shape)), shape, arr.shape))
    if not np.isfinite(arr).all():
        raise ConversionError('%s contains non-finite values' % what)
    return arr.reshape(shape)


def _rotation(r):
    r = _array(r, (3, 3), 'R')
    convert(r.ravel().tolist(), 'matrix', 'quaternion')  # validates, raises ConversionError
    return r


def transform_from_rt(rotation, translation):
    """Build T (4x4) from a rotation matrix (3x3 or 9 row-major values) and t (3 values)."""
    t = np.eye(4)
    t[:3, :3] = _rotation(rotation)
    t[:3, 3] = _array(translation, (3,), 't')
    return t


def _check_transform(transform):
    t = _array(transform, (4, 4), 'transform')
    if not np.array_equal(t[3], [0.0, 0.0, 0.0, 1.0]):
        raise ConversionError('transform bottom row must be [0, 0, 0, 1], got %s' % t[3])
    _rotation(t[:3, :3])
    return t


def transform_to_rt(transform):
    """Split T into (R as a 3x3 array, t as a (3,) array); T is validated."""
    t = _check_transform(transform)
    return t[:3, :3].copy(), t[:3, 3].copy()


def transform_from_pose(translation, quaternion):
    """Build T from a pose: translation (3 values) and quaternion [x, y, z, w]."""
    t = np.eye(4)
    t[:3, :3] = np.reshape(convert(quaternion, 'quaternion', 'matrix'), (3, 3))
    t[:3, 3] = _array(translation, (3,), 't')
    return t


def transform_to_pose(transform):
    """Split T into (translation list, canonical unit quaternion list [x, y, z, w])."""
    t = _check_transform(transform)
    q = convert(t[:3, :3].ravel().tolist(), 'matrix', 'quaternion')
    return [float(v) for v in t[:3, 3]], q


def transform_multiply(t1, t2):
    """Compose transforms: T1 T2 (apply T2 first)."""
    return _check_transform(t1) @ _check_transform(t2)


def transform_inverse(transform):
    """Return the inverse [[R^T, -R^T t], [0, 1]]."""
    t = _check_transform(transform)
    out = np.eye(4)
    rt = t[:3, :3].T
    out[:3, :3] = rt
    out[:3, 3] = -rt @ t[:3, 3]
    return out


def transform_apply(transform, points):
    """Apply T to one point (3 values -> list) or N points ((N, 3) -> array): R p + t."""
    t = _check_transform(transform)
    try:
        arr = np.asarray(points, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ConversionError('points must be 3 numbers or an (N, 3) array') from None
    if arr.ndim not in (1, 2) or arr.shape[-1] != 3:
        raise ConversionError('points must have shape (3,) or (N, 3), got %s' % (arr.shape,))
    if not np.isfinite(arr).all():
        raise ConversionError('points contain non-finite values')
    out = arr @ t[:3, :3].T + t[:3, 3]
    if arr.ndim == 1:
        return [float(v) for v in out]
    return out

