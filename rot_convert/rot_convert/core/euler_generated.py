
"""
Quaternion -> Euler angles, one function per convention (GENERATED: do not edit).

Written by :mod:`rot_convert.core.euler_generator` from the equations in
:mod:`rot_convert.core.euler`; ``test_core_euler.py`` regenerates this file and fails if it
differs. Each convention ``name`` has two functions:

- ``_unit_<name>(q, conv, degrees)``: from a canonical unit quaternion (x, y, z, w);
- ``_raw_<name>(q, conv, degrees)``: from 4 plain floats (the hub checks them) of any norm:
  the equations are homogeneous in q, so the quaternion is only given its canonical sign, not
  normalised; a squared norm outside (1e-200, 1e200) (zero, nan and inf included) goes through
  :func:`rot_convert.core.quaternion.to_unit_quaternion`, which normalises carefully or raises
  ConversionError.

``conv`` is unused: it is there so that the hub calls every route alike.

The array path (:func:`rot_convert.core.euler.from_quaternion_rows`) evaluates the same
expressions in the same order. :data:`FROM_UNIT_QUATERNION` and :data:`FROM_RAW_QUATERNION` hold
them in :attr:`Convention.index` order.

"""

import math

from rot_convert.core.angles import R2D
from rot_convert.core.quaternion import canonical, to_unit_quaternion

_atan = math.atan
_atan2 = math.atan2
_sqrt = math.sqrt
_PI = math.pi
_TAU = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi
_MINUS_PI = -math.pi  # named, so that no comparison negates on every call

#: Unit-quaternion half-angle hypot at or below which a lock counts as exact: 4 ulp of 1.
EXACT_LOCK = 4.0 * 2.220446049250313e-16
#: Tait-Bryan: t = tan(b / 2) at or beyond which (|t| >= LOCK_TAN) the lock is exact. 1 - t is
#: the distance d of b from +-pi/2 (to first order), and the unit hypot is d / sqrt(2), so
#: this is the EXACT_LOCK rule, b within about 1.26e-15 rad of the lock, on any norm.
LOCK_TAN = 1.0 - math.sqrt(2.0) * EXACT_LOCK
_MINUS_LOCK_TAN = -LOCK_TAN
#: Proper Euler: the ratio r = min(hp, hm) / max(hp, hm) at or below which the lock is exact
#: (r = tan(b / 2) or its inverse, about half the distance; b within about 1.8e-15 rad).
LOCK_RATIO = EXACT_LOCK


def _unit_sxyz(q, conv, degrees):
    """Return [a, b, c] (sxyz, Tait-Bryan) of a canonical unit quaternion."""
    x, y, z, w = q
    pr = w + y
    mr = w - y
    pi_ = z - x
    mi = z + x
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = -plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = -minus
        b = -_HALF_PI
    c = plus + minus
    a = minus - plus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_sxyz(q, conv, degrees):
    """Return [a, b, c] (sxyz, Tait-Bryan) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_sxyz(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    pr = w + y
    mr = w - y
    pi_ = z - x
    mi = z + x
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_sxyz(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = -plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = -minus
        b = -_HALF_PI
    c = plus + minus
    a = minus - plus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_rxyz(q, conv, degrees):
    """Return [a, b, c] (rxyz, Tait-Bryan) of a canonical unit quaternion."""
    x, y, z, w = q
    pr = w + y
    mr = w - y
    pi_ = x + z
    mi = x - z
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = minus
        b = -_HALF_PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_rxyz(q, conv, degrees):
    """Return [a, b, c] (rxyz, Tait-Bryan) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_rxyz(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    pr = w + y
    mr = w - y
    pi_ = x + z
    mi = x - z
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_rxyz(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = minus
        b = -_HALF_PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_sxzy(q, conv, degrees):
    """Return [a, b, c] (sxzy, Tait-Bryan) of a canonical unit quaternion."""
    x, y, z, w = q
    pr = w + z
    mr = w - z
    pi_ = y + x
    mi = y - x
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = -plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = -minus
        b = -_HALF_PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_sxzy(q, conv, degrees):
    """Return [a, b, c] (sxzy, Tait-Bryan) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_sxzy(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    pr = w + z
    mr = w - z
    pi_ = y + x
    mi = y - x
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_sxzy(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = -plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = -minus
        b = -_HALF_PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_rxzy(q, conv, degrees):
    """Return [a, b, c] (rxzy, Tait-Bryan) of a canonical unit quaternion."""
    x, y, z, w = q
    pr = w + z
    mr = w - z
    pi_ = x - y
    mi = x + y
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = minus
        b = -_HALF_PI
    a = plus + minus
    c = minus - plus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_rxzy(q, conv, degrees):
    """Return [a, b, c] (rxzy, Tait-Bryan) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_rxzy(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    pr = w + z
    mr = w - z
    pi_ = x - y
    mi = x + y
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_rxzy(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = minus
        b = -_HALF_PI
    a = plus + minus
    c = minus - plus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_syxz(q, conv, degrees):
    """Return [a, b, c] (syxz, Tait-Bryan) of a canonical unit quaternion."""
    x, y, z, w = q
    pr = w + x
    mr = w - x
    pi_ = z + y
    mi = z - y
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = -plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = -minus
        b = -_HALF_PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_syxz(q, conv, degrees):
    """Return [a, b, c] (syxz, Tait-Bryan) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_syxz(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    pr = w + x
    mr = w - x
    pi_ = z + y
    mi = z - y
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_syxz(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = -plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = -minus
        b = -_HALF_PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_ryxz(q, conv, degrees):
    """Return [a, b, c] (ryxz, Tait-Bryan) of a canonical unit quaternion."""
    x, y, z, w = q
    pr = w + x
    mr = w - x
    pi_ = y - z
    mi = y + z
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = minus
        b = -_HALF_PI
    a = plus + minus
    c = minus - plus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_ryxz(q, conv, degrees):
    """Return [a, b, c] (ryxz, Tait-Bryan) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_ryxz(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    pr = w + x
    mr = w - x
    pi_ = y - z
    mi = y + z
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_ryxz(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = minus
        b = -_HALF_PI
    a = plus + minus
    c = minus - plus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_syzx(q, conv, degrees):
    """Return [a, b, c] (syzx, Tait-Bryan) of a canonical unit quaternion."""
    x, y, z, w = q
    pr = w + z
    mr = w - z
    pi_ = x - y
    mi = x + y
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = -plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = -minus
        b = -_HALF_PI
    c = plus + minus
    a = minus - plus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_syzx(q, conv, degrees):
    """Return [a, b, c] (syzx, Tait-Bryan) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_syzx(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    pr = w + z
    mr = w - z
    pi_ = x - y
    mi = x + y
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_syzx(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = -plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = -minus
        b = -_HALF_PI
    c = plus + minus
    a = minus - plus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_ryzx(q, conv, degrees):
    """Return [a, b, c] (ryzx, Tait-Bryan) of a canonical unit quaternion."""
    x, y, z, w = q
    pr = w + z
    mr = w - z
    pi_ = y + x
    mi = y - x
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = minus
        b = -_HALF_PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_ryzx(q, conv, degrees):
    """Return [a, b, c] (ryzx, Tait-Bryan) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_ryzx(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    pr = w + z
    mr = w - z
    pi_ = y + x
    mi = y - x
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_ryzx(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = minus
        b = -_HALF_PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_szxy(q, conv, degrees):
    """Return [a, b, c] (szxy, Tait-Bryan) of a canonical unit quaternion."""
    x, y, z, w = q
    pr = w + x
    mr = w - x
    pi_ = y - z
    mi = y + z
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = -plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = -minus
        b = -_HALF_PI
    c = plus + minus
    a = minus - plus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_szxy(q, conv, degrees):
    """Return [a, b, c] (szxy, Tait-Bryan) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_szxy(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    pr = w + x
    mr = w - x
    pi_ = y - z
    mi = y + z
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_szxy(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = -plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = -minus
        b = -_HALF_PI
    c = plus + minus
    a = minus - plus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_rzxy(q, conv, degrees):
    """Return [a, b, c] (rzxy, Tait-Bryan) of a canonical unit quaternion."""
    x, y, z, w = q
    pr = w + x
    mr = w - x
    pi_ = z + y
    mi = z - y
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = minus
        b = -_HALF_PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_rzxy(q, conv, degrees):
    """Return [a, b, c] (rzxy, Tait-Bryan) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_rzxy(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    pr = w + x
    mr = w - x
    pi_ = z + y
    mi = z - y
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_rzxy(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = minus
        b = -_HALF_PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_szyx(q, conv, degrees):
    """Return [a, b, c] (szyx, Tait-Bryan) of a canonical unit quaternion."""
    x, y, z, w = q
    pr = w + y
    mr = w - y
    pi_ = x + z
    mi = x - z
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = -plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = -minus
        b = -_HALF_PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_szyx(q, conv, degrees):
    """Return [a, b, c] (szyx, Tait-Bryan) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_szyx(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    pr = w + y
    mr = w - y
    pi_ = x + z
    mi = x - z
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_szyx(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = -plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = -minus
        b = -_HALF_PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_rzyx(q, conv, degrees):
    """Return [a, b, c] (rzyx, Tait-Bryan) of a canonical unit quaternion."""
    x, y, z, w = q
    pr = w + y
    mr = w - y
    pi_ = z - x
    mi = z + x
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = minus
        b = -_HALF_PI
    a = plus + minus
    c = minus - plus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_rzyx(q, conv, degrees):
    """Return [a, b, c] (rzyx, Tait-Bryan) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_rzyx(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    pr = w + y
    mr = w - y
    pi_ = z - x
    mi = z + x
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_rzyx(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = plus
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = minus
        b = -_HALF_PI
    a = plus + minus
    c = minus - plus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_sxyx(q, conv, degrees):
    """Return [a, b, c] (sxyx, proper) of a canonical unit quaternion."""
    x, y, z, w = q
    qm = z
    hp2 = w * w + x * x
    hm2 = y * y + qm * qm
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(x, w)
    minus = _atan2(qm, y)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = -plus
            b = 0.0
        else:
            plus = -minus
            b = _PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_sxyx(q, conv, degrees):
    """Return [a, b, c] (sxyx, proper) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_sxyx(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    qm = z
    hp2 = w * w + x * x
    hm2 = y * y + qm * qm
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_sxyx(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(x, w)
    minus = _atan2(qm, y)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = -plus
            b = 0.0
        else:
            plus = -minus
            b = _PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_rxyx(q, conv, degrees):
    """Return [a, b, c] (rxyx, proper) of a canonical unit quaternion."""
    x, y, z, w = q
    qm = z
    hp2 = w * w + x * x
    hm2 = y * y + qm * qm
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(x, w)
    minus = _atan2(qm, y)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = plus
            b = 0.0
        else:
            plus = minus
            b = _PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_rxyx(q, conv, degrees):
    """Return [a, b, c] (rxyx, proper) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_rxyx(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    qm = z
    hp2 = w * w + x * x
    hm2 = y * y + qm * qm
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_rxyx(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(x, w)
    minus = _atan2(qm, y)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = plus
            b = 0.0
        else:
            plus = minus
            b = _PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_sxzx(q, conv, degrees):
    """Return [a, b, c] (sxzx, proper) of a canonical unit quaternion."""
    x, y, z, w = q
    qm = -y
    hp2 = w * w + x * x
    hm2 = z * z + qm * qm
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(x, w)
    minus = _atan2(qm, z)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = -plus
            b = 0.0
        else:
            plus = -minus
            b = _PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_sxzx(q, conv, degrees):
    """Return [a, b, c] (sxzx, proper) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_sxzx(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    qm = -y
    hp2 = w * w + x * x
    hm2 = z * z + qm * qm
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_sxzx(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(x, w)
    minus = _atan2(qm, z)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = -plus
            b = 0.0
        else:
            plus = -minus
            b = _PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_rxzx(q, conv, degrees):
    """Return [a, b, c] (rxzx, proper) of a canonical unit quaternion."""
    x, y, z, w = q
    qm = -y
    hp2 = w * w + x * x
    hm2 = z * z + qm * qm
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(x, w)
    minus = _atan2(qm, z)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = plus
            b = 0.0
        else:
            plus = minus
            b = _PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_rxzx(q, conv, degrees):
    """Return [a, b, c] (rxzx, proper) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_rxzx(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    qm = -y
    hp2 = w * w + x * x
    hm2 = z * z + qm * qm
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_rxzx(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(x, w)
    minus = _atan2(qm, z)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = plus
            b = 0.0
        else:
            plus = minus
            b = _PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_syxy(q, conv, degrees):
    """Return [a, b, c] (syxy, proper) of a canonical unit quaternion."""
    x, y, z, w = q
    qm = -z
    hp2 = w * w + y * y
    hm2 = x * x + qm * qm
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(y, w)
    minus = _atan2(qm, x)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = -plus
            b = 0.0
        else:
            plus = -minus
            b = _PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_syxy(q, conv, degrees):
    """Return [a, b, c] (syxy, proper) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_syxy(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    qm = -z
    hp2 = w * w + y * y
    hm2 = x * x + qm * qm
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_syxy(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(y, w)
    minus = _atan2(qm, x)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = -plus
            b = 0.0
        else:
            plus = -minus
            b = _PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_ryxy(q, conv, degrees):
    """Return [a, b, c] (ryxy, proper) of a canonical unit quaternion."""
    x, y, z, w = q
    qm = -z
    hp2 = w * w + y * y
    hm2 = x * x + qm * qm
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(y, w)
    minus = _atan2(qm, x)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = plus
            b = 0.0
        else:
            plus = minus
            b = _PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_ryxy(q, conv, degrees):
    """Return [a, b, c] (ryxy, proper) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_ryxy(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    qm = -z
    hp2 = w * w + y * y
    hm2 = x * x + qm * qm
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_ryxy(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(y, w)
    minus = _atan2(qm, x)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = plus
            b = 0.0
        else:
            plus = minus
            b = _PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_syzy(q, conv, degrees):
    """Return [a, b, c] (syzy, proper) of a canonical unit quaternion."""
    x, y, z, w = q
    qm = x
    hp2 = w * w + y * y
    hm2 = z * z + qm * qm
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(y, w)
    minus = _atan2(qm, z)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = -plus
            b = 0.0
        else:
            plus = -minus
            b = _PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_syzy(q, conv, degrees):
    """Return [a, b, c] (syzy, proper) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_syzy(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    qm = x
    hp2 = w * w + y * y
    hm2 = z * z + qm * qm
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_syzy(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(y, w)
    minus = _atan2(qm, z)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = -plus
            b = 0.0
        else:
            plus = -minus
            b = _PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_ryzy(q, conv, degrees):
    """Return [a, b, c] (ryzy, proper) of a canonical unit quaternion."""
    x, y, z, w = q
    qm = x
    hp2 = w * w + y * y
    hm2 = z * z + qm * qm
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(y, w)
    minus = _atan2(qm, z)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = plus
            b = 0.0
        else:
            plus = minus
            b = _PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_ryzy(q, conv, degrees):
    """Return [a, b, c] (ryzy, proper) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_ryzy(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    qm = x
    hp2 = w * w + y * y
    hm2 = z * z + qm * qm
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_ryzy(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(y, w)
    minus = _atan2(qm, z)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = plus
            b = 0.0
        else:
            plus = minus
            b = _PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_szxz(q, conv, degrees):
    """Return [a, b, c] (szxz, proper) of a canonical unit quaternion."""
    x, y, z, w = q
    qm = y
    hp2 = w * w + z * z
    hm2 = x * x + qm * qm
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(z, w)
    minus = _atan2(qm, x)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = -plus
            b = 0.0
        else:
            plus = -minus
            b = _PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_szxz(q, conv, degrees):
    """Return [a, b, c] (szxz, proper) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_szxz(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    qm = y
    hp2 = w * w + z * z
    hm2 = x * x + qm * qm
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_szxz(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(z, w)
    minus = _atan2(qm, x)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = -plus
            b = 0.0
        else:
            plus = -minus
            b = _PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_rzxz(q, conv, degrees):
    """Return [a, b, c] (rzxz, proper) of a canonical unit quaternion."""
    x, y, z, w = q
    qm = y
    hp2 = w * w + z * z
    hm2 = x * x + qm * qm
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(z, w)
    minus = _atan2(qm, x)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = plus
            b = 0.0
        else:
            plus = minus
            b = _PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_rzxz(q, conv, degrees):
    """Return [a, b, c] (rzxz, proper) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_rzxz(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    qm = y
    hp2 = w * w + z * z
    hm2 = x * x + qm * qm
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_rzxz(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(z, w)
    minus = _atan2(qm, x)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = plus
            b = 0.0
        else:
            plus = minus
            b = _PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_szyz(q, conv, degrees):
    """Return [a, b, c] (szyz, proper) of a canonical unit quaternion."""
    x, y, z, w = q
    qm = -x
    hp2 = w * w + z * z
    hm2 = y * y + qm * qm
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(z, w)
    minus = _atan2(qm, y)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = -plus
            b = 0.0
        else:
            plus = -minus
            b = _PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_szyz(q, conv, degrees):
    """Return [a, b, c] (szyz, proper) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_szyz(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    qm = -x
    hp2 = w * w + z * z
    hm2 = y * y + qm * qm
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_szyz(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(z, w)
    minus = _atan2(qm, y)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = -plus
            b = 0.0
        else:
            plus = -minus
            b = _PI
    c = plus + minus
    a = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _unit_rzyz(q, conv, degrees):
    """Return [a, b, c] (rzyz, proper) of a canonical unit quaternion."""
    x, y, z, w = q
    qm = -x
    hp2 = w * w + z * z
    hm2 = y * y + qm * qm
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(z, w)
    minus = _atan2(qm, y)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = plus
            b = 0.0
        else:
            plus = minus
            b = _PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


def _raw_rzyz(q, conv, degrees):
    """Return [a, b, c] (rzyz, proper) of 4 plain floats (x, y, z, w)."""
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_rzyz(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
    qm = -x
    hp2 = w * w + z * z
    hm2 = y * y + qm * qm
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_rzyz(to_unit_quaternion(q, None, False), None, degrees)
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2(z, w)
    minus = _atan2(qm, y)
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = plus
            b = 0.0
        else:
            plus = minus
            b = _PI
    a = plus + minus
    c = plus - minus
    if a > _PI:
        a -= _TAU
    elif a <= _MINUS_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= _MINUS_PI:
        c += _TAU
    if degrees:
        a *= R2D
        b *= R2D
        c *= R2D
        if a == -180.0:
            a = 180.0
        if c == -180.0:
            c = 180.0
    return [a, b, c]


#: Per Convention.index: the ``_unit_<name>`` functions.
FROM_UNIT_QUATERNION = (
    _unit_sxyz,
    _unit_rxyz,
    _unit_sxzy,
    _unit_rxzy,
    _unit_syxz,
    _unit_ryxz,
    _unit_syzx,
    _unit_ryzx,
    _unit_szxy,
    _unit_rzxy,
    _unit_szyx,
    _unit_rzyx,
    _unit_sxyx,
    _unit_rxyx,
    _unit_sxzx,
    _unit_rxzx,
    _unit_syxy,
    _unit_ryxy,
    _unit_syzy,
    _unit_ryzy,
    _unit_szxz,
    _unit_rzxz,
    _unit_szyz,
    _unit_rzyz,
)


#: Per Convention.index: the ``_raw_<name>`` functions.
FROM_RAW_QUATERNION = (
    _raw_sxyz,
    _raw_rxyz,
    _raw_sxzy,
    _raw_rxzy,
    _raw_syxz,
    _raw_ryxz,
    _raw_syzx,
    _raw_ryzx,
    _raw_szxy,
    _raw_rzxy,
    _raw_szyx,
    _raw_rzyx,
    _raw_sxyx,
    _raw_rxyx,
    _raw_sxzx,
    _raw_rxzx,
    _raw_syxy,
    _raw_ryxy,
    _raw_syzy,
    _raw_ryzy,
    _raw_szxz,
    _raw_rzxz,
    _raw_szyz,
    _raw_rzyz,
)
