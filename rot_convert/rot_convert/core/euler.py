"""
Euler angles (a, b, c) in any of the 24 conventions of :mod:`rot_convert.core.conventions`.

Angles are given and returned in the order the convention names them. Output ranges: a and c in
(-pi, pi] (-pi is folded to +pi), b in [-pi/2, pi/2] (Tait-Bryan) or [0, pi] (proper Euler).
With ``degrees=True`` the same ranges hold in degrees.

Quaternion -> Euler uses the direct method of Bernardes and Viollet (2022, PLoS ONE 17(11):
e0276302), derived here for the intrinsic form q = q_i(a) q_j(b) q_k(c) with half angles
A, B, C and e_i e_j = eps e_m:

- proper (k = i): w = cos B cos(A+C), q_i = cos B sin(A+C), q_j = sin B cos(A-C),
  eps q_m = sin B sin(A-C);
- Tait-Bryan: with C' = eps C, w + q_j = (cos B + sin B) cos(A+C'),
  q_i + eps q_k = (cos B + sin B) sin(A+C'), w - q_j = (cos B - sin B) cos(A-C'),
  q_i - eps q_k = (cos B - sin B) sin(A-C').

Every equation is homogeneous in q, so a quaternion of any norm is converted without being
normalised (one rounding fewer). b comes from the two hypots (never asin): Tait-Bryan
tan(B) = (h+ - h-) / (h+ + h-), whose denominator is >= sqrt(2); proper tan(B) = h- / h+, taken
as the ratio of the smaller to the larger (atan is about 3x cheaper than atan2 on arrays).
A +- C come from two atan2 calls; all are well conditioned. At gimbal lock one of the two hypots
vanishes and only A + C or A - C is defined. Only at an *exact* lock (the vanishing hypot of the
unit quaternion <= EXACT_LOCK, tested as tan(B) within 1 - LOCK_TAN of +-1 (Tait-Bryan) or the
hypot ratio <= LOCK_RATIO (proper), so on any norm: b within about 1.3e-15 or 1.8e-15 rad of
the lock) the undefined half is chosen so that the third angle is 0 and the whole angle goes
into the first; anywhere else nothing is snapped: the angles are computed as they
are and reproduce the rotation to rounding error.

"""

import math
import numbers

import numpy as np

from rot_convert.core.angles import D2R, R2D, radians, radians_rows
from rot_convert.core.conventions import parse_convention
from rot_convert.core.errors import ConversionError, describe
from rot_convert.core.euler_generated import (
    FROM_UNIT_QUATERNION,
    LOCK_RATIO,
    LOCK_TAN,
)
from rot_convert.core.inputs import clean, flag
from rot_convert.core.quaternion import canonical, canonical_rows, normalize_rows

_atan2 = math.atan2
_sin = math.sin
_cos = math.cos
PI = math.pi
TAU = 2.0 * math.pi
HALF_PI = 0.5 * math.pi

#: Radians. is_gimbal_lock() reports a lock when the middle angle is this close to it. The first
#: and third angles individually have an error of about 1e-16 / d at a distance d from the lock
#: (only their sum or difference is well defined); at d = 1e-9 that is 1e-7 rad, coarser than a
#: float32 angle, so below this distance the split into a and c carries no reliable information.
GIMBAL_LOCK_TOLERANCE = 1e-9


def to_unit_quaternion(values, conv, degrees):
    """Convert Euler angles (a, b, c) to a canonical unit quaternion (x, y, z, w)."""
    a, b, c = values
    proper, extrinsic, i, j, m, e = conv.parts
    if degrees:
        a = radians(a)
        b = radians(b)
        c = radians(c)
    if extrinsic:
        a, c = c, a
    q = [0.0, 0.0, 0.0, 0.0]
    # sin and cos of each half angle (halving is exact, and libm reduces any finite angle
    # exactly), combined by the angle-addition products: exact for angles of any size.
    ha = 0.5 * a
    hb = 0.5 * b
    hc = 0.5 * c
    ca = _cos(ha)
    sa = _sin(ha)
    cb = _cos(hb)
    sb = _sin(hb)
    cc = _cos(hc)
    sc = _sin(hc)
    if proper:
        # cos(A + C), sin(A + C), cos(A - C), sin(A - C), never A + C itself (whose rounding
        # is an ulp of |a| + |c|: 0.3 rad at 1e20).
        cacc = ca * cc
        sasc = sa * sc
        sacc = sa * cc
        casc = ca * sc
        w = cb * (cacc - sasc)
        q[i] = cb * (sacc + casc)
        q[j] = sb * (cacc + sasc)
        q[m] = e * sb * (sacc - casc)
    else:
        cacb = ca * cb
        sasb = e * sa * sb
        casb = ca * sb
        sacb = e * sa * cb
        w = cacb * cc - sasb * sc
        q[i] = e * (sacb * cc + casb * sc)
        q[j] = casb * cc - sacb * sc
        q[m] = cacb * sc + sasb * cc
    if w > 0.0:
        return (q[0], q[1], q[2], w)
    return canonical(q[0], q[1], q[2], w)


def from_unit_quaternion(q, conv, degrees):
    """Convert a canonical unit quaternion (x, y, z, w) to [a, b, c] (Bernardes-Viollet)."""
    return FROM_UNIT_QUATERNION[conv.index](q, conv, degrees)


def _wrap(angle):
    """Return an angle in (-pi, pi]."""
    if angle > PI:
        return angle - TAU
    if angle <= -PI:
        return angle + TAU
    return angle


# ---------------------------------------------------------------------------------------------
# Arrays. The same formulas as above, vectorised; tests compare both on the same inputs.

def to_unit_quaternion_rows(arr, conv, degrees):
    """Convert (N, 3) Euler angles to (N, 4) canonical unit quaternions."""
    if degrees:
        arr = radians_rows(arr)
    a, b, c = arr[:, 0], arr[:, 1], arr[:, 2]
    if conv.extrinsic:
        a, c = c, a
    proper, _, i, j, m, e = conv.parts
    q = np.empty((arr.shape[0], 4))
    # The expressions of to_unit_quaternion(), vectorised.
    ha = 0.5 * a
    hb = 0.5 * b
    hc = 0.5 * c
    ca = np.cos(ha)
    sa = np.sin(ha)
    cb = np.cos(hb)
    sb = np.sin(hb)
    cc = np.cos(hc)
    sc = np.sin(hc)
    if proper:
        cacc = ca * cc
        sasc = sa * sc
        sacc = sa * cc
        casc = ca * sc
        q[:, 3] = cb * (cacc - sasc)
        q[:, i] = cb * (sacc + casc)
        q[:, j] = sb * (cacc + sasc)
        q[:, m] = e * sb * (sacc - casc)
    else:
        cacb = ca * cb
        sasb = e * sa * sb
        casb = ca * sb
        sacb = e * sa * cb
        q[:, 3] = cacb * cc - sasb * sc
        q[:, i] = e * (sacb * cc + casb * sc)
        q[:, j] = casb * cc - sacb * sc
        q[:, m] = cacb * sc + sasb * cc
    return canonical_rows(q)


def from_unit_quaternion_rows(q, conv, degrees):
    """Convert (N, 4) canonical unit quaternions to (N, 3) Euler angles in range."""
    count = q.shape[0]
    out = np.empty((count, 3))
    work = np.empty((_WORK_ROWS, min(count, ROWS_CHUNK)))
    for start in range(0, count, ROWS_CHUNK):
        chunk = q[start:start + ROWS_CHUNK]
        cols = work[:4, :chunk.shape[0]]
        np.copyto(cols, chunk.T)
        _angles_rows(cols, conv, degrees, out[start:start + ROWS_CHUNK], work)
    return out


def from_quaternion_rows(arr, conv, degrees):
    """
    Convert (N, 4) finite quaternions of any norm to (N, 3) Euler angles in range.

    The array form of the generated ``_raw_<name>`` functions: the equations are homogeneous
    in q, so rows are only given their canonical sign, not normalised; rows whose squared norm
    is outside the generated functions' range take the careful route (normalised first), as
    there. Raise ConversionError for a zero row.
    """
    count = arr.shape[0]
    out = np.empty((count, 3))
    work = np.empty((_WORK_ROWS, min(count, ROWS_CHUNK)))  # every chunk's buffers, allocated once
    with np.errstate(over='ignore', invalid='ignore'):  # extreme rows are redone below
        for start in range(0, count, ROWS_CHUNK):
            chunk = arr[start:start + ROWS_CHUNK]
            cols = work[:4, :chunk.shape[0]]
            np.copyto(cols, chunk.T)  # x, y, z, w as contiguous rows
            w = cols[3]
            if not np.minimum.reduce(w) > 0.0:  # else canonical already (the common case)
                np.multiply(cols, np.copysign(1.0, w), out=cols)
                zero = w == 0.0
                if zero.any():  # the w = 0 rule of canonical(), signed zeros included
                    cols[:, zero] = canonical_rows(chunk[zero]).T
            bad = _angles_rows(cols, conv, degrees, out[start:start + ROWS_CHUNK], work)
            if bad is not None:  # the careful route, for rows of extreme norm
                sub = chunk[bad]
                zero = ~(np.abs(sub).max(axis=1) > 0.0)
                if zero.any():
                    raise ConversionError('zero quaternion (norm 0) in row %d does not describe a '
                                          'rotation' % (start + bad[np.flatnonzero(zero)[0]]))
                out[start + bad] = from_unit_quaternion_rows(normalize_rows(sub), conv, degrees)
    return out


#: Rows per pass of the quaternion -> Euler array code (its buffers stay in the CPU cache).
ROWS_CHUNK = 8192
#: Rows of the work buffer of one pass: x, y, z, w; the four legs; the two hypots.
_WORK_ROWS = 10


def _pair(rows, first, second):
    """Return rows[first] and rows[second] of a 2-d array as one (2, n) view (no copy)."""
    return rows[first::second - first][:2]


def _angles_rows(cols, conv, degrees, out, work):
    """
    Write the Euler angles of quaternion columns (4, n) into out (n, 3): the generated equations.

    ``cols`` is ``work[:4]`` holding x, y, z, w as rows, with the canonical sign; it and the
    rest of ``work`` (``_WORK_ROWS`` rows of at least n) are overwritten. Return the indices of
    rows outside the raw functions' norm range (their ``out`` rows are to be replaced), or None
    when there are none. Every operation writes into ``work`` or ``out`` except the arctan
    calls (called without keywords, so the test mode of :mod:`rot_convert.testing.vmath` sees
    them), and each evaluates what the generated one-rotation code evaluates, in the same order.
    """
    proper, extrinsic, i, j, m, e = conv.parts
    n = cols.shape[1]
    legs = work[4:8, :n]  # Tait-Bryan: sine legs (plus, minus), then cosine legs (plus, minus)
    h = work[8:10, :n]  # (hp, hm)
    if proper:
        # Legs: sines q_i and eps q_m, cosines w and q_j.
        if e < 0:
            np.negative(cols[m], out=cols[m])
        sines, cosines = _pair(cols, i, m), _pair(cols, 3, j)
        sq = np.multiply(cols, cols, out=legs)
        np.add(_pair(sq, 3, j), _pair(sq, i, m), out=h)  # w^2 + q_i^2, q_j^2 + q_m^2
    else:
        # (q_i, w) +- (q_m, q_j): q_i + q_m, w + q_j and q_i - q_m, w - q_j, the legs of
        # (plus, minus) for eps = +1, of (minus, plus) in the sines for eps = -1.
        qi_w, qm_qj = _pair(cols, i, 3), _pair(cols, m, j)
        if e > 0:
            np.add(qi_w, qm_qj, out=legs[0::2])
            np.subtract(qi_w, qm_qj, out=legs[1::2])
        else:
            np.add(qi_w, qm_qj, out=legs[1:3])
            np.subtract(qi_w, qm_qj, out=legs[0::3])
        sines, cosines = legs[:2], legs[2:]
        sq = np.multiply(legs, legs, out=cols)
        np.add(sq[:2], sq[2:], out=h)
    hp, hm = h[0], h[1]
    # The squares are used up: sq[0] will hold t, sq[1] the squared norm (hp^2 + hm^2), so that
    # one reduction of each kind gives the extremes of both.
    t, total = sq[0], sq[1]
    np.add(hp, hm, out=total)
    np.sqrt(h, out=h)
    plus, minus = np.arctan2(sines, cosines)  # A + C and A - C (C' for Tait-Bryan)
    # From here on work[:8] is free but for t and total: scratch in sq[2:] and the other four.
    spare = cols if proper else legs
    if proper:
        small = np.less_equal(hm, hp)
        np.minimum(hm, hp, out=t)
        np.divide(t, np.maximum(hm, hp, out=sq[2]), out=t)  # the smaller by the larger
    else:
        np.subtract(hp, hm, out=t)
        np.divide(t, np.add(hp, hm, out=sq[2]), out=t)  # tan B
    low, high = np.minimum.reduce(sq[:2], axis=1), np.maximum.reduce(sq[:2], axis=1)
    bad = None
    if not (low[1] > 2e-200 and high[1] < 2e200):
        bad = np.flatnonzero(~((total > 2e-200) & (total < 2e200)))
    # A NaN t (a row of extreme norm, redone by the caller) takes the lock branch too.
    if proper:
        lock = not low[0] > LOCK_RATIO
        if lock:
            lock_m = (t <= LOCK_RATIO) & small
            lock_p = (t <= LOCK_RATIO) & ~small
        half_b = np.arctan(t)
        np.subtract(HALF_PI, half_b, out=half_b, where=~small)
        locked_b = (0.0, PI)
    else:
        lock = not (high[0] < LOCK_TAN and low[0] > -LOCK_TAN)
        if lock:
            lock_m = t >= LOCK_TAN
            lock_p = t <= -LOCK_TAN
        half_b = np.arctan(t)
        locked_b = (HALF_PI, -HALF_PI)
    b = out[:, 1]
    if lock:  # rare: exact locks present; the third angle is set to 0 (as generated)
        np.multiply(half_b, 2.0, out=half_b)
        half_b[lock_m] = locked_b[0]
        half_b[lock_p] = locked_b[1]
        sgn = -1.0 if extrinsic else 1.0
        minus[lock_m] = sgn * plus[lock_m]
        plus[lock_p] = sgn * minus[lock_p]
        np.multiply(half_b, R2D if degrees else 1.0, out=b)
    elif degrees:
        np.multiply(half_b, 2.0, out=half_b)
        np.multiply(half_b, R2D, out=b)
    else:
        np.multiply(half_b, 2.0, out=b)
    ends = sq[2:]  # (a, c)
    first, third = (ends[1], ends[0]) if extrinsic else (ends[0], ends[1])
    np.add(plus, minus, out=first)
    if proper or e > 0:
        np.subtract(plus, minus, out=third)
    else:
        np.subtract(minus, plus, out=third)
    # Wrap into (-pi, pi] as the generated code does (x - 2 pi above pi, x + 2 pi at or below
    # -pi), without branching per element: x - 2 pi k, k = (x > pi) - (x <= -pi) in {1, 0, -1}
    # (exact: k 2 pi is 2 pi, 0 or -2 pi, and x - 0 is x, -0.0 included).
    above, below = spare[:2], spare[2:]
    np.greater(ends, PI, out=above)
    np.less_equal(ends, -PI, out=below)
    np.subtract(above, below, out=above)
    np.multiply(above, TAU, out=above)
    ac = out[:, 0::2].T
    if degrees:
        np.subtract(ends, above, out=ends)
        np.multiply(ends, R2D, out=ends)
        np.copyto(ends, 180.0, where=ends == -180.0)
        np.copyto(ac, ends)
    else:
        np.subtract(ends, above, out=ac)
    return bad


# ---------------------------------------------------------------------------------------------
# Euler-specific functions of the public API.

def _reduced(angles, degrees):
    """
    Return one triple of angles as plain floats, each reduced into [-pi, pi] or [-180, 180].

    Degrees are reduced with remainder (exact); radians through sin and cos, which libm
    reduces modulo 2 pi exactly for any finite angle.

    """
    out = []
    for angle in clean(angles, 3, 'euler'):
        if degrees:
            angle = math.remainder(angle, 360.0)
        elif not -PI <= angle <= PI:
            angle = _atan2(_sin(angle), _cos(angle))
        out.append(angle)
    return out


def _wrap_degrees(angle):
    """Return an angle in degrees, within [-180, 360], in (-180, 180]."""
    if angle > 180.0:
        return angle - 360.0
    if angle <= -180.0:
        return angle + 360.0
    return angle


def is_gimbal_lock(angles, convention, *, degrees=False, tolerance=GIMBAL_LOCK_TOLERANCE):
    """
    Tell whether Euler angles are within ``tolerance`` of gimbal lock.

    Parameters
    ----------
    angles : sequence of 3 floats
        (a, b, c) in the order the convention names them; radians unless ``degrees``.
    convention : str or None
        Any accepted spelling; None means the default ``sxyz``.
    degrees : bool
        Angles are in degrees (True or False only).
    tolerance : float
        Radians (also when ``degrees`` is True). The lock is b = +-pi/2 (Tait-Bryan) or
        b in {0, pi} (proper Euler), modulo 2 pi.

    Returns
    -------
    bool
        True when |cos b| (Tait-Bryan) or |sin b| (proper) <= sin(tolerance), i.e. b is within
        ``tolerance`` of a lock, for any b (not only the principal range).

    Examples
    --------
    >>> is_gimbal_lock([0.3, 90.0, 0.0], 'sxyz', degrees=True)
    True
    >>> is_gimbal_lock([0.3, 89.0, 0.0], 'sxyz', degrees=True)
    False

    """
    conv = parse_convention(convention)
    degrees = flag(degrees, 'degrees')
    _, b, _ = _reduced(angles, degrees)
    if degrees:
        b *= D2R
    if isinstance(tolerance, (bool, np.bool_)) or not isinstance(tolerance, numbers.Real):
        raise ConversionError('tolerance must be a number, got %s' % describe(tolerance))
    try:
        tol = float(tolerance)
    except OverflowError:  # an int or Fraction beyond the float range
        raise ConversionError('tolerance must be a finite number, got %s (beyond the float '
                              'range)' % describe(tolerance)) from None
    if not tol >= 0.0:
        raise ConversionError('tolerance must be >= 0, got %r' % (tolerance,))
    limit = _sin(min(tol, HALF_PI))
    off = abs(_sin(b)) if conv.proper else abs(_cos(b))
    return off <= limit


def euler_second_solution(angles, convention, *, degrees=False):
    """
    Return the other Euler triple describing the same rotation.

    Tait-Bryan: (a + pi, pi - b, c + pi); proper Euler: (a + pi, -b, c + pi). The input angles
    are first reduced (exactly, for any finite size) into [-pi, pi]; the first and third
    results are wrapped into (-pi, pi]; the middle one is *not* wrapped and lies outside the
    principal range when the input was inside it (that is what makes it the second solution).
    Degrees in and out when ``degrees`` is True.

    Examples
    --------
    >>> euler_second_solution([0.0, 30.0, 90.0], 'sxyz', degrees=True)
    [180.0, 150.0, -90.0]

    """
    conv = parse_convention(convention)
    degrees = flag(degrees, 'degrees')
    a, b, c = _reduced(angles, degrees)
    if degrees:
        return [_wrap_degrees(a + 180.0), -b if conv.proper else 180.0 - b,
                _wrap_degrees(c + 180.0)]
    return [_wrap(a + PI), -b if conv.proper else PI - b, _wrap(c + PI)]
