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

So b comes from the two hypots (never asin): Tait-Bryan tan(B) = (h+ - h-) / (h+ + h-), whose
denominator is >= sqrt(2); proper tan(B) = h- / h+, taken as the ratio of the smaller to the
larger (atan is about 3x cheaper than atan2 on arrays). A +- C come from two atan2 calls; all
are well conditioned. At gimbal lock one of the two hypots vanishes and only A + C or A - C is
defined. Only at an *exact* lock (the vanishing hypot <= :data:`EXACT_LOCK`, i.e. b within about
1e-15 rad of the lock) the undefined half is chosen so that the third angle is 0 and the whole
angle goes into the first; anywhere else nothing is snapped: the angles are computed as they
are and reproduce the rotation to rounding error.

"""

import math
import numbers

import numpy as np

from rot_convert.core.angles import D2R, R2D, radians, radians_rows
from rot_convert.core.conventions import parse_convention
from rot_convert.core.errors import ConversionError, describe
from rot_convert.core.euler_generated import EXACT_LOCK, FROM_UNIT_QUATERNION
from rot_convert.core.inputs import clean, flag
from rot_convert.core.quaternion import canonical, canonical_rows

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
    try:
        a, b, c = values
    except (TypeError, ValueError):
        a = None
    if not (a.__class__ is float and b.__class__ is float and c.__class__ is float
            and a * 0.0 + b * 0.0 + c * 0.0 == 0.0):  # plain finite floats, or clean them
        a, b, c = clean(values, 3, 'euler')
    proper, extrinsic, i, j, m, e = conv.parts
    if degrees:
        a = radians(a)
        b = radians(b)
        c = radians(c)
    if extrinsic:
        a, c = c, a
    q = [0.0, 0.0, 0.0, 0.0]
    if proper:
        hb = 0.5 * b
        cb = _cos(hb)
        sb = _sin(hb)
        # Halve first: 0.5 * (a + c) would overflow for |a|, |c| near 1e308.
        s = 0.5 * a + 0.5 * c
        d = 0.5 * a - 0.5 * c
        w = cb * _cos(s)
        q[i] = cb * _sin(s)
        q[j] = sb * _cos(d)
        q[m] = e * sb * _sin(d)
    else:
        ha = 0.5 * a
        hb = 0.5 * b
        hc = 0.5 * c
        ca = _cos(ha)
        sa = _sin(ha)
        cb = _cos(hb)
        sb = _sin(hb)
        cc = _cos(hc)
        sc = _sin(hc)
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
    return FROM_UNIT_QUATERNION[conv.index](q, degrees)


def reference_euler(q, conv):
    """
    Return Euler angles [a, b, c] (radians) of a unit quaternion, plainly, for any convention.

    The readable form of the method of Bernardes and Viollet (2022) in the equations of the
    module docstring, with the same exact-lock rule. The fast, per-convention functions of
    :mod:`rot_convert.core.euler_generated` compute the same angles (tests compare them, to
    rounding); this one is not used by :func:`rot_convert.convert`.

    >>> q = (0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5))  # 90 degrees about z
    >>> round(reference_euler(q, parse_convention('sxyz'))[2], 12)  # yaw
    1.570796326795

    """
    x, y, z, w = q
    v = (x, y, z)
    i, j, m, eps = conv.i, conv.j, conv.m, conv.eps
    if conv.proper:
        # w = cos B cos(A + C), q_i = cos B sin(A + C), q_j = sin B cos(A - C),
        # eps q_m = sin B sin(A - C); half angles A, B, C of the intrinsic form.
        hp = math.hypot(w, v[i])  # |cos B|
        hm = math.hypot(v[j], v[m])  # |sin B|
        b = 2.0 * math.atan2(hm, hp)
        plus = math.atan2(v[i], w)  # A + C
        minus = math.atan2(eps * v[m], v[j])  # A - C
        locked_b = (0.0, math.pi)
    else:
        # With C' = eps C: w + q_j = (cos B + sin B) cos(A + C'),
        # q_i + eps q_k = (cos B + sin B) sin(A + C'), w - q_j = (cos B - sin B) cos(A - C'),
        # q_i - eps q_k = (cos B - sin B) sin(A - C').
        hp = math.hypot(w + v[j], v[i] + eps * v[m])  # cos B + sin B
        hm = math.hypot(w - v[j], v[i] - eps * v[m])  # cos B - sin B
        b = 2.0 * math.atan((hp - hm) / (hp + hm))  # tan B = (hp - hm) / (hp + hm)
        plus = math.atan2(v[i] + eps * v[m], w + v[j])  # A + C'
        minus = math.atan2(v[i] - eps * v[m], w - v[j])  # A - C'
        locked_b = (HALF_PI, -HALF_PI)
    # At an exact lock only one of A + C, A - C is defined: the third named angle is set to 0.
    sign = -1.0 if conv.extrinsic else 1.0
    if hm <= EXACT_LOCK:
        minus, b = sign * plus, locked_b[0]
    elif hp <= EXACT_LOCK:
        plus, b = sign * minus, locked_b[1]
    first = plus + minus
    third = plus - minus if conv.proper else eps * (plus - minus)
    if conv.extrinsic:
        first, third = third, first
    return [_wrap(first), b, _wrap(third)]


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
    if proper:
        hb = 0.5 * b
        cb = np.cos(hb)
        sb = np.sin(hb)
        s = 0.5 * a + 0.5 * c
        d = 0.5 * a - 0.5 * c
        q[:, 3] = cb * np.cos(s)
        q[:, i] = cb * np.sin(s)
        q[:, j] = sb * np.cos(d)
        q[:, m] = e * sb * np.sin(d)
    else:
        ha = 0.5 * a
        hb = 0.5 * b
        hc = 0.5 * c
        ca = np.cos(ha)
        sa = np.sin(ha)
        cb = np.cos(hb)
        sb = np.sin(hb)
        cc = np.cos(hc)
        sc = np.sin(hc)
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
    """Convert (N, 4) unit quaternions to (N, 3) Euler angles in range (generated equations)."""
    proper, extrinsic, i, j, m, e = conv.parts
    w = q[:, 3]
    qi = q[:, i]
    qj = q[:, j]
    qm = q[:, m] if e > 0 else -q[:, m]
    if proper:
        hp = np.sqrt(w * w + qi * qi)
        hm = np.sqrt(qj * qj + qm * qm)
        t = np.arctan(np.minimum(hm, hp) / np.maximum(hm, hp))
        b = np.where(hm <= hp, 2.0 * t, 2.0 * (HALF_PI - t))
        plus = np.arctan2(qi, w)
        minus = np.arctan2(qm, qj)
        locked_b = (0.0, PI)
    else:
        pr, pi_, mr, mi = w + qj, qi + qm, w - qj, qi - qm
        hp = np.sqrt(pr * pr + pi_ * pi_)
        hm = np.sqrt(mr * mr + mi * mi)
        b = 2.0 * np.arctan((hp - hm) / (hp + hm))
        plus = np.arctan2(pi_, pr)
        minus = np.arctan2(mi, mr)
        locked_b = (HALF_PI, -HALF_PI)
    if (np.minimum(hp, hm) <= EXACT_LOCK).any():  # rare: exact locks present
        lock_m = hm <= EXACT_LOCK
        lock_p = (hp <= EXACT_LOCK) & ~lock_m
        sgn = -1.0 if extrinsic else 1.0
        minus = np.where(lock_m, sgn * plus, minus)
        plus = np.where(lock_p, sgn * minus, plus)
        b = np.where(lock_m, locked_b[0], np.where(lock_p, locked_b[1], b))
    out = np.empty((q.shape[0], 3))
    first, third = (out[:, 2], out[:, 0]) if extrinsic else (out[:, 0], out[:, 2])
    np.add(plus, minus, out=first)
    np.subtract(plus, minus, out=third)
    if not proper and e < 0:
        np.negative(third, out=third)
    for angle in (out[:, 0], out[:, 2]):
        np.subtract(angle, TAU, out=angle, where=angle > PI)
        np.add(angle, TAU, out=angle, where=angle <= -PI)
    out[:, 1] = b
    if degrees:
        out *= R2D
        ends = out[:, 0::2]
        ends[ends == -180.0] = 180.0
    return out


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
