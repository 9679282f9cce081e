"""
Homogeneous transforms: x -> R x + t as the 4x4 T = [[R, t], [0, 0, 0, 1]].

Composition is the matrix product (T1 T2 applies T2 first); the inverse is
[[R^T, -R^T t], [0, 1]]. A pose is (t, q) with q = [x, y, z, w]. Arrays returned are numpy
float arrays; R must pass the same checks as convert()'s matrix input. Translations and points
of any finite size are accepted; a result beyond the float range (only possible for values near
1.8e308) is a ConversionError, never inf.

"""

import numpy as np

from rot_convert.core.conversion import convert
from rot_convert.core.errors import ConversionError
from rot_convert.core.inputs import float_array


def _array(values, shape, what):
    """Return values as a finite float array of the given shape (ConversionError otherwise)."""
    arr = float_array(values, what, 'numbers of shape %s' % (shape,))
    if arr.size != int(np.prod(shape)):
        raise ConversionError('%s must have %d values (shape %s), got shape %s'
                              % (what, int(np.prod(shape)), shape, arr.shape))
    return arr.reshape(shape)


def _rotation(r):
    """Return R as a validated 3x3 rotation matrix."""
    r = _array(r, (3, 3), 'R')
    convert(r.ravel().tolist(), 'matrix', 'quaternion')  # validates, raises ConversionError
    return r


def _finite(out, what):
    """Return out, or raise ConversionError when it left the float range."""
    if not np.isfinite(out).all():
        raise ConversionError('%s exceeds the float range (|value| > 1.8e308)' % what)
    return out


def _rotate_rows(rotation, points):
    """Return points (N, 3) rotated by R without overflow in the products (R p per row)."""
    scale = np.max(np.abs(points), axis=1, keepdims=True) if len(points) else np.ones((0, 1))
    scale[scale == 0.0] = 1.0
    with np.errstate(over='ignore'):
        return ((points / scale) @ rotation.T) * scale


def transform_from_rt(rotation, translation):
    """
    Build T (4x4) from a rotation matrix (3x3 or 9 row-major values) and t (3 values).

    >>> transform_from_rt([1, 0, 0, 0, 1, 0, 0, 0, 1], [1, 2, 3])[:3, 3].tolist()
    [1.0, 2.0, 3.0]

    """
    t = np.eye(4)
    t[:3, :3] = _rotation(rotation)
    t[:3, 3] = _array(translation, (3,), 't')
    return t


def _check_transform(transform):
    """Return a validated 4x4 transform."""
    t = _array(transform, (4, 4), 'transform')
    if not np.array_equal(t[3], [0.0, 0.0, 0.0, 1.0]):
        raise ConversionError('transform bottom row must be [0, 0, 0, 1], got %s' % t[3])
    _rotation(t[:3, :3])
    return t


def transform_to_rt(transform):
    """
    Split T into (R as a 3x3 array, t as a (3,) array); T is validated.

    >>> transform_to_rt(np.eye(4))[1].tolist()
    [0.0, 0.0, 0.0]

    """
    t = _check_transform(transform)
    return t[:3, :3].copy(), t[:3, 3].copy()


def transform_from_pose(translation, quaternion):
    """
    Build T from a pose: translation (3 values) and quaternion [x, y, z, w].

    >>> transform_from_pose([1, 2, 3], [0, 0, 0, 1]).tolist()[0]
    [1.0, 0.0, 0.0, 1.0]

    """
    t = np.eye(4)
    t[:3, :3] = np.reshape(convert(quaternion, 'quaternion', 'matrix'), (3, 3))
    t[:3, 3] = _array(translation, (3,), 't')
    return t


def transform_to_pose(transform):
    """
    Split T into (translation list, canonical unit quaternion list [x, y, z, w]).

    >>> transform_to_pose(np.eye(4))
    ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0])

    """
    t = _check_transform(transform)
    q = convert(t[:3, :3].ravel().tolist(), 'matrix', 'quaternion')
    return [float(v) for v in t[:3, 3]], q


def transform_multiply(t1, t2):
    """
    Compose transforms: T1 T2 (apply T2 first).

    >>> transform_multiply(np.eye(4), transform_from_rt(np.eye(3), [1, 0, 0]))[0].tolist()
    [1.0, 0.0, 0.0, 1.0]

    """
    a = _check_transform(t1)
    b = _check_transform(t2)
    out = np.eye(4)
    out[:3, :3] = a[:3, :3] @ b[:3, :3]
    with np.errstate(over='ignore'):
        out[:3, 3] = _rotate_rows(a[:3, :3], b[None, :3, 3])[0] + a[:3, 3]
    return _finite(out, 'composed translation')


def transform_inverse(transform):
    """
    Return the inverse [[R^T, -R^T t], [0, 1]].

    >>> transform_inverse(transform_from_rt(np.eye(3), [1, 2, 3]))[:3, 3].tolist()
    [-1.0, -2.0, -3.0]

    """
    t = _check_transform(transform)
    out = np.eye(4)
    rt = t[:3, :3].T
    out[:3, :3] = rt
    out[:3, 3] = -_rotate_rows(rt, t[None, :3, 3])[0]
    return _finite(out, 'inverse translation')


def transform_apply(transform, points):
    """
    Apply T to one point (3 values -> list) or N points ((N, 3) -> array): R p + t.

    >>> transform_apply(transform_from_rt(np.eye(3), [1, 2, 3]), [1, 1, 1])
    [2.0, 3.0, 4.0]

    """
    t = _check_transform(transform)
    arr = float_array(points, 'points', '3 numbers or an (N, 3) array')
    if arr.ndim not in (1, 2) or arr.shape[-1] != 3:
        raise ConversionError('points must have shape (3,) or (N, 3), got %s' % (arr.shape,))
    with np.errstate(over='ignore'):
        out = _finite(_rotate_rows(t[:3, :3], np.atleast_2d(arr)) + t[:3, 3], 'points')
    if arr.ndim == 1:
        return [float(v) for v in out[0]]
    return out
