"""
Unit quaternions: the hub every representation converts to and from.

Order is (x, y, z, w) everywhere (geometry_msgs order); rot_convert never reorders.

Canonical form: w >= 0, and when w == 0 the first non-zero of (x, y, z) is positive; q and -q are
the same rotation. Non-unit input is normalised (overflow-safe); zero or non-finite input is an
error.

Like every representation module, this one gives the hub (:mod:`rot_convert.core.conversion`) four
hooks: :func:`to_unit_quaternion` and :func:`from_unit_quaternion` for one rotation (pure
:mod:`math`), and :func:`to_unit_quaternion_rows` and :func:`from_unit_quaternion_rows` for
(N, k) numpy arrays.

"""

import math

import numpy as np

from rot_convert.core.errors import ConversionError
from rot_convert.core.inputs import clean

_sqrt = math.sqrt
#: A squared norm in [UNIT_LOW, UNIT_HIGH] (1 - 2^-52 and 1 + 2^-52: within rounding of 1) counts
#: as 1: the quaternion is taken as it is, undivided (dividing by its norm, 1 to half an ulp,
#: would change each component by at most the rounding of the division itself). Both paths.
UNIT_LOW = 1.0 - 2.0 ** -52
UNIT_HIGH = 1.0 + 2.0 ** -52


def canonical(x, y, z, w):
    """
    Return the canonical sign of one quaternion (see module docstring), as a tuple.

    >>> canonical(0.0, -1.0, 0.0, 0.0)
    (0.0, 1.0, 0.0, 0.0)

    """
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

    Overflow- and underflow-safe: a squared norm outside (1e-300, 1e300) is rescaled by the
    largest component first. Raise ConversionError for a zero quaternion. The norm is
    sqrt(((x^2 + y^2) + z^2) + w^2), the expression and order of :func:`normalize_rows` (not
    ``math.hypot``, which numpy has no equal of), so one row and a batch round alike.

    >>> normalize(0.0, 0.0, 3.0, 4.0)
    (0.0, 0.0, 0.6, 0.8)

    """
    n2 = x * x + y * y + z * z + w * w
    if not 1e-300 < n2 < 1e300:
        big = max(abs(x), abs(y), abs(z), abs(w))
        if big == 0.0:
            raise ConversionError('zero %s (norm 0) does not describe a rotation' % what)
        x, y, z, w = x / big, y / big, z / big, w / big
        n2 = x * x + y * y + z * z + w * w
    if UNIT_LOW <= n2 <= UNIT_HIGH:  # unit to rounding (see UNIT_LOW): as it is
        return canonical(x, y, z, w)
    n = _sqrt(n2)
    return canonical(x / n, y / n, z / n, w / n)


#: 2^600 and 2^-600: exact scale factors for vectors whose squares would underflow.
_UP = 2.0 ** 600
_DOWN = 2.0 ** -600


def sin_half(x, y, z):
    """
    Return |(x, y, z)| of a unit quaternion, sin(theta / 2), without underflow.

    Tiny vectors are scaled by 2^600 (exactly) before squaring, as :func:`sin_half_rows` does.

    >>> sin_half(0.0, 0.6, 0.8)
    1.0

    """
    s2 = x * x + y * y + z * z
    if s2 < 1e-300:
        x, y, z = x * _UP, y * _UP, z * _UP
        return _sqrt(x * x + y * y + z * z) * _DOWN
    return _sqrt(s2)


def unit_axis(x, y, z, s):
    """
    Return (x, y, z) / s, the unit rotation axis, given s = sin_half(x, y, z) > 0.

    Below 1e-150, s is a value sin_half scaled back down, and under about 2.2e-308 (subnormal)
    it keeps fewer than 53 significant bits: (0, 5e-324, 5e-324) has s = 5e-324, not
    7.07e-324. There the vector is scaled by 2^600 and divided by its own norm instead.

    >>> unit_axis(0.0, 5e-324, 5e-324, sin_half(0.0, 5e-324, 5e-324))
    (0.0, 0.7071067811865475, 0.7071067811865475)

    """
    if s < 1e-150:
        x, y, z = x * _UP, y * _UP, z * _UP
        s = _sqrt(x * x + y * y + z * z)
    return x / s, y / s, z / s


def within_norm(x, y, z, limit):
    """
    Return (x, y, z), each moved one ulp towards 0 as often as needed for |(x, y, z)| <= limit.

    The norm is compared exactly (rational arithmetic), so the closed output ranges (rotation
    vector norm <= float(pi) or 180, MRP norm <= 1) hold for the exact norm, whatever a norm
    computed in floating point rounds to. Called only for vectors within a few ulp of the
    limit; each step changes the vector by one ulp (about 1e-16 relative).

    >>> within_norm(1.0, 0.0, 2.2250738585072014e-308, 1.0)[0] < 1.0
    True

    """
    from fractions import Fraction  # only here: rare, and fractions imports decimal

    bound = Fraction(limit) ** 2
    while Fraction(x) ** 2 + Fraction(y) ** 2 + Fraction(z) ** 2 > bound:
        x, y, z = (math.nextafter(x, 0.0), math.nextafter(y, 0.0), math.nextafter(z, 0.0))
    return x, y, z


#: to_unit_quaternion refuses non-finite values itself (they make its squared norm nan or inf,
#: which takes the rare branch), so the hub's guard need not test them (see
#: :mod:`rot_convert.core.conversion`).
REFUSES_NON_FINITE = True


def to_unit_quaternion(values, conv, degrees):
    """Normalise a quaternion (x, y, z, w) of any non-zero norm to canonical unit form."""
    x, y, z, w = values
    n2 = x * x + y * y + z * z + w * w  # the expression of normalize() and normalize_rows()
    if UNIT_LOW <= n2 <= UNIT_HIGH:  # unit to rounding, e.g. from to_quaternion(): as it is
        if w > 0.0:
            return (x, y, z, w)
        return canonical(x, y, z, w)
    if 1e-300 < n2 < 1e300:
        n = _sqrt(n2)
        x, y, z, w = x / n, y / n, z / n, w / n
        if w > 0.0:  # tested after the division: a subnormal w may have become 0
            return (x, y, z, w)
        return canonical(x, y, z, w)
    # Zero, tiny, huge or not finite: clean() names a non-finite value; normalize() rescales
    # the others, or refuses zero.
    x, y, z, w = clean(values, 4, 'quaternion')
    return normalize(x, y, z, w)


def from_unit_quaternion(q, conv, degrees):
    """Return a canonical unit quaternion as the list [x, y, z, w]."""
    return [q[0], q[1], q[2], q[3]]


# ---------------------------------------------------------------------------------------------
# Arrays: (N, 4) float arrays, columns x, y, z, w.

def canonical_rows(q):
    """Return the canonical sign of every row of an (N, 4) array (as :func:`canonical`)."""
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
    """Return canonical unit quaternions of an (N, 4) array of finite rows; zero is an error."""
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
    n[(n2 >= UNIT_LOW) & (n2 <= UNIT_HIGH)] = 1.0  # unit to rounding: as normalize()
    # Divide by the norm carrying w's sign: x / -n == -(x / n) exactly, which is what
    # canonical(x / n, ...) gives. Rows whose w / n is 0 (w was 0, or a subnormal w
    # underflowed in the division) follow the full rule separately, as canonical() does.
    out = q / np.copysign(n, q[:, 3])[:, None]
    zero = out[:, 3] == 0.0
    if zero.any():
        out[zero] = canonical_rows(q[zero] / n[zero, None])
    return out


def sumsq_rows(a):
    """Return the row-wise sum of squares of a 2-D array, column by column left to right."""
    with np.errstate(over='ignore', under='ignore'):
        total = a[:, 0] * a[:, 0]
        for col in range(1, a.shape[1]):
            total = total + a[:, col] * a[:, col]
    return total


def sin_half_rows(q):
    """Return the row-wise |xyz| of unit quaternions, as :func:`sin_half` computes it."""
    xyz = q[:, :3]
    s2 = sumsq_rows(xyz)
    s = np.sqrt(s2)
    tiny = s2 < 1e-300
    if tiny.any():
        s[tiny] = np.sqrt(sumsq_rows(xyz[tiny] * _UP)) * _DOWN
    return s


def unit_axis_rows(q, s):
    """
    Return the (N, 3) unit axes xyz / s of unit quaternions, as :func:`unit_axis` computes them.

    `s` is :func:`sin_half_rows` of `q`; rows with s == 0 come back as inf or nan, for the
    caller to replace.
    """
    xyz = q[:, :3]
    with np.errstate(divide='ignore', invalid='ignore'):
        axis = xyz / s[:, None]
    tiny = (s < 1e-150) & (s > 0.0)
    if tiny.any():
        up = xyz[tiny] * _UP
        axis[tiny] = up / np.sqrt(sumsq_rows(up))[:, None]
    return axis


def to_unit_quaternion_rows(arr, conv, degrees):
    """Return canonical unit quaternions of an (N, 4) array of quaternions."""
    return normalize_rows(arr)


def from_unit_quaternion_rows(q, conv, degrees):
    """Return canonical unit quaternions (N, 4) as they are (a copy)."""
    return q.copy()
