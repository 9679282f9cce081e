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
    out = np.empty((q.shape[0], 3))
    for start in range(0, q.shape[0], ROWS_CHUNK):
        stop = start + ROWS_CHUNK
        _angles_rows(q[start:stop].T, conv, degrees, out[start:stop])
    return out


def from_quaternion_rows(arr, conv, degrees):
    """
    Convert (N, 4) finite quaternions of any norm to (N, 3) Euler angles in range.

    The array form of the generated ``_raw_<name>`` functions: the equations are homogeneous
    in q, so rows are only given their canonical sign, not normalised; rows whose squared norm
    is outside the generated functions' range take the careful route (normalised first), as
    there. Raise ConversionError for a zero row.
    """
    out = np.empty((arr.shape[0], 3))
    with np.errstate(over='ignore', invalid='ignore'):  # extreme rows are redone below
        for start in range(0, arr.shape[0], ROWS_CHUNK):
            stop = start + ROWS_CHUNK
            chunk = arr[start:stop]
            w = chunk[:, 3]
            if w.min(initial=1.0) > 0.0:  # canonical already (the common case): as they are
                cols = chunk.T
            else:
                sign = np.copysign(1.0, w)
                cols = np.multiply(chunk.T, sign)  # (4, n): the canonical sign, as columns
                zero = w == 0.0
                if zero.any():  # the w = 0 rule of canonical(), signed zeros included
                    cols[:, zero] = canonical_rows(chunk[zero]).T
            bad = _angles_rows(cols, conv, degrees, out[start:stop], check=True)
            if bad is not None:  # the careful route, for rows of extreme norm
                sub = chunk[bad]
                zero = ~(np.abs(sub).max(axis=1) > 0.0)
                if zero.any():
                    raise ConversionError('zero quaternion (norm 0) in row %d does not describe a '
                                          'rotation' % (start + bad[np.flatnonzero(zero)[0]]))
                out[start + bad] = from_unit_quaternion_rows(normalize_rows(sub), conv, degrees)
    return out


#: Rows per pass of the quaternion -> Euler array code (its temporaries stay in the CPU cache).
ROWS_CHUNK = 8192


def _angles_rows(cols, conv, degrees, out, check=False):
    """
    Write the Euler angles of quaternion columns (4, n) into out (n, 3): the generated equations.

    ``cols`` holds x, y, z, w as rows, with the canonical sign. With ``check``, return the
    indices of rows outside the raw functions' norm range (their ``out`` rows are to be
    replaced), or None when there are none.
    """
    proper, extrinsic, i, j, m, e = conv.parts
    n = cols.shape[1]
    # legs[0] = cosine legs, legs[1] = sine legs, each (plus, minus): atan2(legs[1], legs[0])
    # gives A + C and A - C (C' for Tait-Bryan) in one call.
    legs = np.empty((2, 2, n))
    if proper:
        legs[0, 0] = cols[3]
        legs[0, 1] = cols[j]
        legs[1, 0] = cols[i]
        if e > 0:
            legs[1, 1] = cols[m]
        else:
            np.negative(cols[m], out=legs[1, 1])
    else:
        np.add(cols[3], cols[j], out=legs[0, 0])
        np.subtract(cols[3], cols[j], out=legs[0, 1])
        (np.add if e > 0 else np.subtract)(cols[i], cols[m], out=legs[1, 0])
        (np.subtract if e > 0 else np.add)(cols[i], cols[m], out=legs[1, 1])
    sq = legs * legs
    h = np.add(sq[0], sq[1], out=sq[0])  # (hp^2, hm^2)
    bad = None
    if check:
        total = h[0] + h[1]
        if not (total.min(initial=1.0) > 2e-200 and total.max(initial=1.0) < 2e200):
            bad = np.flatnonzero(~((total > 2e-200) & (total < 2e200)))
    np.sqrt(h, out=h)
    hp, hm = h[0], h[1]
    angles = np.arctan2(legs[1], legs[0])  # (plus, minus)
    plus, minus = angles[0], angles[1]
    res = np.empty((3, n))  # a, b, c: contiguous rows, copied into out at the end
    b = res[1]
    if proper:
        small = hm <= hp
        t = np.divide(np.minimum(hm, hp), np.maximum(hm, hp))
        lock = t.min(initial=1.0) <= LOCK_RATIO
        if lock:
            lock_m = (t <= LOCK_RATIO) & small
            lock_p = (t <= LOCK_RATIO) & ~small
        np.arctan(t, out=t)
        np.subtract(HALF_PI, t, out=t, where=~small)
        locked_b = (0.0, PI)
    else:
        t = np.subtract(hp, hm)
        t /= np.add(hp, hm)
        lock = t.max(initial=0.0) >= LOCK_TAN or t.min(initial=0.0) <= -LOCK_TAN
        if lock:
            lock_m = t >= LOCK_TAN
            lock_p = t <= -LOCK_TAN
        np.arctan(t, out=t)
        locked_b = (HALF_PI, -HALF_PI)
    np.multiply(t, 2.0, out=b)
    if lock:  # rare: exact locks present; the third angle is set to 0 (as generated)
        sgn = -1.0 if extrinsic else 1.0
        np.multiply(plus, sgn, out=minus, where=lock_m)
        np.multiply(minus, sgn, out=plus, where=lock_p)
        b[lock_m] = locked_b[0]
        b[lock_p] = locked_b[1]
    first, third = (res[2], res[0]) if extrinsic else (res[0], res[2])
    np.add(plus, minus, out=first)
    if proper or e > 0:
        np.subtract(plus, minus, out=third)
    else:
        np.subtract(minus, plus, out=third)
    ends = res[0::2]
    np.subtract(ends, TAU, out=ends, where=ends > PI)
    np.add(ends, TAU, out=ends, where=ends <= -PI)
    if degrees:
        res *= R2D
        np.copyto(ends, 180.0, where=ends == -180.0)
    for k in range(3):  # column by column: much faster than one transposing copy
        out[:, k] = res[k]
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
