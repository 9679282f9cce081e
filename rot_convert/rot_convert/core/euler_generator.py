"""
Write :mod:`rot_convert.core.euler_generated`: quaternion -> Euler, one function per convention.

    python -m rot_convert.core.euler_generator      # rewrites euler_generated.py

The single-rotation path is plain Python, where every variable lookup, index and branch costs
time. Writing the Bernardes-Viollet method out once per convention turns the axis indices, the
sign eps and the intrinsic/extrinsic and proper/Tait-Bryan branches into constants and fuses the
normalisation of a raw quaternion into the same function. The output is ordinary source code,
committed to the repository; a test regenerates it and fails if the committed file differs.
:func:`rot_convert.testing.oracles.reference_euler` is the plain form of the same equations
that the generated functions are tested against.

"""

import pathlib

from rot_convert.core.conventions import RECORDS

TARGET = pathlib.Path(__file__).with_name('euler_generated.py')

_HEADER = '''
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
'''

# w nan would become 0.0 in canonical(): it takes the careful route, which refuses it (any other
# non-finite value makes hp^2 + hm^2 nan or inf, below).
_RAW_PROLOGUE = """\
    x, y, z, w = q
    if not w > 0.0:
        if not w <= 0.0:
            return _unit_{name}(to_unit_quaternion(q, None, False), None, degrees)
        x, y, z, w = canonical(x, y, z, w)
"""

# The norm check of raw input: hp^2 + hm^2 is |q|^2 (proper) or 2 |q|^2 (Tait-Bryan); outside
# this range (inf where the squares overflow) the input takes the careful route.
_RAW_CHECK = """\
    if not 2e-200 < hp2 + hm2 < 2e200:
        return _unit_{name}(to_unit_quaternion(q, None, False), None, degrees)
"""

_UNIT_PROLOGUE = """\
    x, y, z, w = q
"""

# Proper Euler (k = i): w = cos B cos(A+C), q_i = cos B sin(A+C), q_j = sin B cos(A-C),
# eps q_m = sin B sin(A-C); B = b/2 from the ratio of the two hypots (atan, not atan2: the
# smaller over the larger, so the argument is <= 1).
_PROPER_HEAD = """\
    qm = {qm}
    hp2 = w * w + {qi} * {qi}
    hm2 = {qj} * {qj} + qm * qm
"""
_PROPER = """\
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    if hm <= hp:
        r = hm / hp
        b = 2.0 * _atan(r)
    else:
        r = hp / hm
        b = 2.0 * (_HALF_PI - _atan(r))
    plus = _atan2({qi}, w)
    minus = _atan2(qm, {qj})
    if r <= LOCK_RATIO:
        if hm <= hp:
            minus = {lock_minus}
            b = 0.0
        else:
            plus = {lock_plus}
            b = _PI
"""

# Tait-Bryan: with C' = eps C, w + q_j = (cos B + sin B) cos(A+C'),
# q_i + eps q_k = (cos B + sin B) sin(A+C'), w - q_j = (cos B - sin B) cos(A-C'),
# q_i - eps q_k = (cos B - sin B) sin(A-C'); tan B = (hp - hm) / (hp + hm) (denominator >= 1).
_TAIT_BRYAN_HEAD = """\
    pr = w + {qj}
    mr = w - {qj}
    pi_ = {qi} {add} {qk}
    mi = {qi} {sub} {qk}
    hp2 = pr * pr + pi_ * pi_
    hm2 = mr * mr + mi * mi
"""
_TAIT_BRYAN = """\
    hp = _sqrt(hp2)
    hm = _sqrt(hm2)
    t = (hp - hm) / (hp + hm)
    b = 2.0 * _atan(t)
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if t >= LOCK_TAN:
        minus = {lock_minus}
        b = _HALF_PI
    elif t <= _MINUS_LOCK_TAN:
        plus = {lock_plus}
        b = -_HALF_PI
"""

_EPILOGUE = """\
{combine}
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
"""


def _body(conv, kind):
    """Return the convention-specific middle part (from q's components to a, b, c)."""
    names = 'xyz'
    qi, qj, qk = names[conv.i], names[conv.j], names[conv.m]
    positive = conv.eps > 0
    # Intrinsic angles: first = plus + minus, third = plus - minus (times eps for Tait-Bryan).
    # Extrinsic conventions name them in the opposite order. At an exact lock the third named
    # angle is set to 0: intrinsic minus = plus, extrinsic minus = -plus.
    third = 'plus - minus' if conv.proper or positive else 'minus - plus'
    if conv.extrinsic:
        combine = '    c = plus + minus\n    a = %s' % third
    else:
        combine = '    a = plus + minus\n    c = %s' % third
    locks = {'lock_minus': '-plus' if conv.extrinsic else 'plus',
             'lock_plus': '-minus' if conv.extrinsic else 'minus'}
    check = _RAW_CHECK.format(name=conv.name) if kind == 'raw' else ''
    if conv.proper:
        core = (_PROPER_HEAD.format(qi=qi, qj=qj, qm=qk if positive else '-' + qk) + check
                + _PROPER.format(qi=qi, qj=qj, **locks))
    else:
        # eps q_k enters only as q_i +- eps q_k: the sign is folded into the operator.
        core = (_TAIT_BRYAN_HEAD.format(qi=qi, qj=qj, qk=qk, add='+' if positive else '-',
                                        sub='-' if positive else '+') + check
                + _TAIT_BRYAN.format(**locks))
    return core + _EPILOGUE.format(combine=combine)


def _function(kind, conv):
    prologue = _RAW_PROLOGUE if kind == 'raw' else _UNIT_PROLOGUE
    what = '4 plain floats (x, y, z, w)' if kind == 'raw' else 'a canonical unit quaternion'
    return ('\n\ndef _%s_%s(q, conv, degrees):\n    """Return [a, b, c] (%s, %s) of %s."""\n%s%s'
            % (kind, conv.name, conv.name, 'proper' if conv.proper else 'Tait-Bryan', what,
               prologue.format(name=conv.name), _body(conv, kind)))


def source():
    """Return the text of euler_generated.py."""
    parts = [_HEADER]
    for conv in RECORDS:
        parts.append(_function('unit', conv))
        parts.append(_function('raw', conv))
    for table, kind in (('FROM_UNIT_QUATERNION', 'unit'), ('FROM_RAW_QUATERNION', 'raw')):
        parts.append('\n\n#: Per Convention.index: the ``_%s_<name>`` functions.\n%s = (\n'
                     % (kind, table))
        parts.extend('    _%s_%s,\n' % (kind, conv.name) for conv in RECORDS)
        parts.append(')\n')
    return ''.join(parts)


def main():
    """Rewrite euler_generated.py next to this file."""
    TARGET.write_text(source())
    print('wrote %s' % TARGET)


if __name__ == '__main__':
    main()
