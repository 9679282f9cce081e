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

import numpy as np

from rot_convert.core.conventions import _DEFAULT, RECORDS, parse_convention
from rot_convert.core.errors import ConversionError
from rot_convert.core.quaternion import canonical, canonical_rows, clean

_atan2 = math.atan2
_atan = math.atan
_sqrt = math.sqrt
_sin = math.sin
_cos = math.cos
PI = math.pi
TAU = 2.0 * math.pi
HALF_PI = 0.5 * math.pi
D2R = math.pi / 180.0
R2D = 180.0 / math.pi

#: Half-angle hypot (unit quaternion scale) at or below which a lock counts as exact.
EXACT_LOCK = 4.0 * 2.220446049250313e-16

#: Radians. is_gimbal_lock() reports a lock when the middle angle is this close to it. The first
#: and third angles individually have an error of about 1e-16 / d at a distance d from the lock
#: (only their sum or difference is well defined); at d = 1e-9 that is 1e-7 rad, coarser than a
#: float32 angle, so below this distance the split into a and c carries no reliable information.
GIMBAL_LOCK_TOLERANCE = 1e-9


def _conv(convention):
    if convention is None:
        return _DEFAULT
    return parse_convention(convention)


def to_quat(values, conv, degrees):
    """Convert Euler angles (a, b, c) to a canonical unit quaternion (x, y, z, w)."""
    try:
        a, b, c = values
        zero = a * 0.0 + b * 0.0 + c * 0.0  # 0.0 for finite numbers, nan otherwise
        if zero != 0.0 or type(zero) is not float:  # numpy scalars: take the careful path
            raise ValueError
    except (TypeError, ValueError):
        a, b, c = clean(values, 3, 'euler')
    proper, extrinsic, i, j, m, e = conv.plan
    if degrees:
        a *= D2R
        b *= D2R
        c *= D2R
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


# Quaternion -> Euler, written once as a template and specialised for each of the 24
# conventions at import time: the axis indices, the sign eps and the intrinsic/extrinsic and
# proper/Tait-Bryan branches become constants, which makes the single-rotation path about 1.6x
# faster than one generic function. The array code in from_quat_batch() evaluates the same
# expressions in the same order (tests compare both bit for bit).
_BV_TEMPLATE = """
def {fname}({args}):
{prologue}
{core}
    if hm <= _lock:
        minus = {lock_minus}
    elif hp <= _lock:
        plus = {lock_plus}
{combine}
    if a > _pi:
        a -= _tau
    elif a <= _npi:
        a += _tau
    if c > _pi:
        c -= _tau
    elif c <= _npi:
        c += _tau
    if degrees:
        a *= _r2d
        b *= _r2d
        c *= _r2d
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]
"""

# From a canonical unit quaternion (any indexable of 4 floats).
_PROLOGUE_UNIT = """    w = q[3]
    x = q[0]
    y = q[1]
    z = q[2]"""

# From raw values: exactly quaternion.to_quat()'s normalisation and canonical sign, so the result
# is bit for bit that of the hub path. Anything unusual (wrong count, not plain floats -- numpy
# scalars would make n2 a numpy type --, a norm needing rescaling, zero, inf, nan) raises
# _CarefulPathError and convert() takes the careful path instead.
_PROLOGUE_RAW = """    x, y, z, w = q
    n2 = x * x + y * y + z * z + w * w
    if type(n2) is not float or not 1e-300 < n2 < 1e300:
        raise _CarefulPathError
    n = _sqrt(n2)
    x = x / n
    y = y / n
    z = z / n
    w = w / n
    if not w > 0.0:
        x, y, z, w = _canonical(x, y, z, w)"""

_CORE_PROPER = """    qm = {qm}
    hp = _sqrt(w * w + {qi} * {qi})
    hm = _sqrt({qj} * {qj} + qm * qm)
    if hm <= hp:
        b = 2.0 * _atan(hm / hp)
    else:
        b = 2.0 * (_half_pi - _atan(hp / hm))
    plus = _atan2({qi}, w)
    minus = _atan2(qm, {qj})"""

# eps q_m enters only as q_i +- eps q_m: the sign is folded into the operators (a + (-b) and
# a - b round identically), saving a negation.
_CORE_TAIT_BRYAN = """    pr = w + {qj}
    pi_ = {qi} {add} {m}
    mr = w - {qj}
    mi = {qi} {sub} {m}
    hp = _sqrt(pr * pr + pi_ * pi_)
    hm = _sqrt(mr * mr + mi * mi)
    b = 2.0 * _atan((hp - hm) / (hp + hm))
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)"""


class _CarefulPathError(Exception):
    """Raised by the fast raw-quaternion path when the input needs the careful path."""


def _specialise(conv):
    proper, extrinsic, i, j, m, e = conv.plan
    names = 'xyz'
    sign = '' if e > 0 else '-'
    # c (intrinsic form) carries the factor eps for Tait-Bryan: c = eps * (plus - minus).
    third = '(plus - minus)' if proper or e > 0 else '-(plus - minus)'
    if extrinsic:
        combine = '    c = plus + minus\n    a = %s' % third
    else:
        combine = '    a = plus + minus\n    c = %s' % third
    core = _CORE_PROPER if proper else _CORE_TAIT_BRYAN
    fields = dict(core=core.format(qi=names[i], qj=names[j], qm=sign + names[m], m=names[m],
                                   add='+' if e > 0 else '-', sub='-' if e > 0 else '+'),
                  lock_minus='-plus' if extrinsic else 'plus',
                  lock_plus='-minus' if extrinsic else 'minus', combine=combine)
    env = dict(_sqrt=_sqrt, _atan2=_atan2, _atan=_atan, _lock=EXACT_LOCK, _pi=PI, _npi=-PI,
               _tau=TAU, _half_pi=HALF_PI, _r2d=R2D, _CarefulPathError=_CarefulPathError,
               _canonical=canonical)
    out = []
    for kind, prologue in (('unit', _PROLOGUE_UNIT), ('raw', _PROLOGUE_RAW)):
        fname = 'from_%s_quat_%s' % (kind, conv.name)
        source = _BV_TEMPLATE.format(fname=fname, args='q, degrees', prologue=prologue,
                                     **fields)
        exec(compile(source, '<rot_convert.core.euler %s>' % fname, 'exec'), env)  # noqa: S102
        out.append(env[fname])
    return out


_SPECIAL = [_specialise(conv) for conv in RECORDS]
#: Per convention index: quaternion (canonical unit) -> [a, b, c].
FROM_UNIT = tuple(pair[0] for pair in _SPECIAL)
#: Per convention index: raw quaternion values -> [a, b, c], or raises _CarefulPathError.
FROM_RAW = tuple(pair[1] for pair in _SPECIAL)


def from_quat(q, conv, degrees):
    """Convert a canonical unit quaternion (x, y, z, w) to [a, b, c] (Bernardes-Viollet)."""
    return FROM_UNIT[conv.index](q, degrees)


# ---------------------------------------------------------------------------------------------
# Arrays. The same formulas as above, vectorised; tests compare both on the same inputs.

def to_quat_batch(arr, conv, degrees):
    """(N, 3) Euler angles -> (N, 4) canonical unit quaternions."""
    if degrees:
        arr = arr * D2R
    a, b, c = arr[:, 0], arr[:, 1], arr[:, 2]
    if conv.extrinsic:
        a, c = c, a
    proper, _, i, j, m, e = conv.plan
    q = np.empty((arr.shape[0], 4))
    # Same expressions, in the same order, as to_quat() above.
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


def from_quat_batch(q, conv, degrees):
    """(N, 4) unit quaternions -> (N, 3) Euler angles in range (the template's expressions)."""
    proper, extrinsic, i, j, m, e = conv.plan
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
    else:
        pr, pi_, mr, mi = w + qj, qi + qm, w - qj, qi - qm
        hp = np.sqrt(pr * pr + pi_ * pi_)
        hm = np.sqrt(mr * mr + mi * mi)
        b = 2.0 * np.arctan((hp - hm) / (hp + hm))
        plus = np.arctan2(pi_, pr)
        minus = np.arctan2(mi, mr)
    if (np.minimum(hp, hm) <= EXACT_LOCK).any():  # rare: exact locks present
        lock_m = hm <= EXACT_LOCK
        lock_p = (hp <= EXACT_LOCK) & ~lock_m
        sgn = -1.0 if extrinsic else 1.0
        minus = np.where(lock_m, sgn * plus, minus)
        plus = np.where(lock_p, sgn * minus, plus)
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
# Euler-specific helpers of the public API.

def _angles(angles, degrees):
    a, b, c = clean(angles, 3, 'euler')
    if degrees:
        a, b, c = a * D2R, b * D2R, c * D2R
    return a, b, c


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
        Angles are in degrees.
    tolerance : float
        Radians (also when ``degrees`` is True). The lock is b = +-pi/2 (Tait-Bryan) or
        b in {0, pi} (proper Euler), modulo 2 pi.

    Returns
    -------
    bool
        True when |cos b| (Tait-Bryan) or |sin b| (proper) <= sin(tolerance), i.e. b is within
        ``tolerance`` of a lock, for any b (not only the principal range).

    """
    conv = _conv(convention)
    _, b, _ = _angles(angles, degrees)
    try:
        tol = float(tolerance)
    except (TypeError, ValueError, OverflowError):
        raise ConversionError('tolerance must be a number, got %r' % (tolerance,)) from None
    if not tol >= 0.0:
        raise ConversionError('tolerance must be >= 0, got %r' % (tolerance,))
    limit = _sin(min(tol, HALF_PI))
    off = abs(_sin(b)) if conv.proper else abs(_cos(b))
    return off <= limit


def euler_second_solution(angles, convention, *, degrees=False):
    """
    Return the other Euler triple describing the same rotation.

    Tait-Bryan: (a + pi, pi - b, c + pi); proper Euler: (a + pi, -b, c + pi). The first and third
    angles are wrapped into (-pi, pi]; the middle angle is *not* wrapped and lies outside the
    principal range when the input was inside it (that is what makes it the second solution).
    Degrees in and out when ``degrees`` is True.

    """
    conv = _conv(convention)
    a, b, c = _angles(angles, degrees)
    a += PI
    c += PI
    b = -b if conv.proper else PI - b
    a = math.remainder(a, TAU)
    c = math.remainder(c, TAU)
    if a <= -PI:
        a += TAU
    if c <= -PI:
        c += TAU
    if degrees:
        a, b, c = a * R2D, b * R2D, c * R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]
