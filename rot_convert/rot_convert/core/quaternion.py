"""
Unit quaternions: the hub every representation converts to and from.

Order is (x, y, z, w) everywhere (geometry_msgs order). The only place that reorders to or from
(w, x, y, z) is :func:`xyzw_from_wxyz` / :func:`wxyz_from_xyzw`.

Canonical form: w >= 0, and when w == 0 the first non-zero of (x, y, z) is positive; q and -q are
the same rotation. Non-unit input is normalised (overflow-safe); zero or non-finite input is an
error.

Each representation module exposes the same four private hooks used by
:mod:`rot_convert.core.convert`: ``to_quat(values, conv, degrees)`` and
``from_quat(q, conv, degrees)`` for one rotation (pure :mod:`math`), and ``to_quat_batch`` /
``from_quat_batch`` for (N, k) numpy arrays.

"""

import math
import numbers

import numpy as np

from rot_convert.core.conventions import _show
from rot_convert.core.errors import ConversionError

_sqrt = math.sqrt


def xyzw_from_wxyz(q):
    """Reorder one quaternion (w, x, y, z) -> (x, y, z, w); the single reordering helper."""
    return (q[1], q[2], q[3], q[0])


def wxyz_from_xyzw(q):
    """Reorder one quaternion (x, y, z, w) -> (w, x, y, z); the single reordering helper."""
    return (q[3], q[0], q[1], q[2])


def clean(values, count, what):
    """
    Validate one rotation given as a flat sequence of ``count`` real, finite numbers.

    Returns a tuple of plain floats. Raises ConversionError naming the problem (wrong count,
    non-numeric entry, nesting, non-finite entry).

    """
    if isinstance(values, (str, bytes, bytearray, set, frozenset, dict)) or values is None:
        raise ConversionError(
            '%s expects a sequence of %d numbers, got %s' % (what, count, _show(values)))
    try:
        got = len(values)
    except Exception:  # noqa: BLE001 - len() of hostile objects
        raise ConversionError(
            '%s expects a sequence of %d numbers, got %s' % (what, count, _show(values))
        ) from None
    if got != count:
        raise ConversionError('%s expects %d values, got %d' % (what, count, got))
    out = []
    try:
        items = list(values)
    except Exception:  # noqa: BLE001
        raise ConversionError('%s values are not iterable: %s' % (what, _show(values))) from None
    for index, item in enumerate(items):
        if not isinstance(item, numbers.Real):  # bool is an int: accepted, as numpy does
            raise ConversionError('%s value %d is not a real number: %s'
                                  % (what, index, _show(item)))
        try:
            number = float(item)
        except (TypeError, ValueError, OverflowError):
            raise ConversionError('%s value %d cannot be converted to float: %s'
                                  % (what, index, _show(item))) from None
        if not math.isfinite(number):
            raise ConversionError('%s value %d is not finite: %r' % (what, index, number))
        out.append(number)
    return tuple(out)


def canonical(x, y, z, w):
    """Return the canonical sign of one quaternion (see module docstring), as a tuple."""
    if w > 0.0:
        return (x, y, z, w)
    if w < 0.0:
        return (-x, -y, -z, -w)
    first = x if x != 0.0 else (y if y != 0.0 else z)
    if first < 0.0:
        return (-x + 0.0, -y + 0.0, -z + 0.0, 0.0)
    return (x + 0.0, y + 0.0, z + 0.0, 0.0)


def normalize(x, y, z, w, what='quaternion'):
    """
    Return the canonical unit quaternion along (x, y, z, w); inputs must be finite floats.

    The norm is sqrt(x*x + y*y + z*z + w*w), evaluated in exactly this order by the single and
    the array code so both round alike. Overflow- and underflow-safe: a squared norm outside
    (1e-300, 1e300) is rescaled by the largest component first. Raises ConversionError for a
    zero quaternion.

    """
    n2 = x * x + y * y + z * z + w * w
    if not 1e-300 < n2 < 1e300:
        big = max(abs(x), abs(y), abs(z), abs(w))
        if big == 0.0:
            raise ConversionError('zero %s (norm 0) does not describe a rotation' % what)
        x, y, z, w = x / big, y / big, z / big, w / big
        n2 = x * x + y * y + z * z + w * w
    n = _sqrt(n2)
    return canonical(x / n, y / n, z / n, w / n)


def to_quat(values, conv, degrees):
    """Normalise a quaternion (x, y, z, w) of any non-zero norm to canonical unit form."""
    try:
        x, y, z, w = values
        n2 = x * x + y * y + z * z + w * w
        if type(n2) is not float:  # ints, numpy scalars: clean them into plain floats
            raise ValueError
    except (TypeError, ValueError):
        x, y, z, w = clean(values, 4, 'quaternion')
        n2 = x * x + y * y + z * z + w * w
    if 1e-300 < n2 < 1e300:
        n = _sqrt(n2)
        if w > 0.0:
            return (x / n, y / n, z / n, w / n)
        return canonical(x / n, y / n, z / n, w / n)
    x, y, z, w = clean(values, 4, 'quaternion')
    return normalize(x, y, z, w)


def from_quat(q, conv, degrees):
    """Canonical unit quaternion -> list [x, y, z, w]."""
    return [q[0], q[1], q[2], q[3]]


# ---------------------------------------------------------------------------------------------
# Arrays: (N, 4) float arrays, columns x, y, z, w.

def canonical_rows(q):
    """
    Canonical sign for every row of an (N, 4) array of quaternions (returns a new array).

    Row for row the same values, signed zeros included, as :func:`canonical`.

    """
    w = q[:, 3]
    sign = np.where(w < 0.0, -1.0, 1.0)
    zero = w == 0.0
    has_zero = zero.any()
    if has_zero:
        sub = q[zero]
        x, y, z = sub[:, 0], sub[:, 1], sub[:, 2]
        first = np.where(x != 0.0, x, np.where(y != 0.0, y, z))
        sign[zero] = np.where(first < 0.0, -1.0, 1.0)
    out = q * sign[:, None]
    if has_zero:
        out[zero] += 0.0  # -0.0 -> 0.0, as canonical() does for w == 0
        out[zero, 3] = 0.0
    return out


def normalize_rows(q, what='quaternion'):
    """Canonical unit quaternions from an (N, 4) array of finite rows; zero rows are errors."""
    n2 = sumsq_rows(q)
    bad = ~((n2 > 1e-300) & (n2 < 1e300))
    if bad.any():
        big = np.max(np.abs(q[bad]), axis=1)
        if (big == 0.0).any():
            row = int(np.flatnonzero(bad)[np.flatnonzero(big == 0.0)[0]])
            raise ConversionError('zero %s (norm 0) in row %d does not describe a rotation'
                                  % (what, row))
        q = q.copy()
        q[bad] /= big[:, None]
        n2 = sumsq_rows(q)
    n = np.sqrt(n2)
    w = q[:, 3]
    # Divide by the norm carrying w's sign: x / -n == -(x / n) exactly, which is what
    # canonical(x / n, ...) gives. Rows with w == 0 follow the full rule separately.
    out = q / np.copysign(n, w)[:, None]
    zero = w == 0.0
    if zero.any():
        out[zero] = canonical_rows(q[zero] / n[zero, None])
    return out


def sumsq_rows(a):
    """Row-wise sum of squares, column by column left to right (the order the math code uses)."""
    with np.errstate(over='ignore', under='ignore'):
        total = a[:, 0] * a[:, 0]
        for col in range(1, a.shape[1]):
            total = total + a[:, col] * a[:, col]
    return total


def to_quat_batch(arr, conv, degrees):
    """(N, 4) quaternions -> canonical unit quaternions."""
    return normalize_rows(arr)


def from_quat_batch(q, conv, degrees):
    """Canonical unit quaternions -> (N, 4) quaternions (a copy)."""
    return q.copy()
