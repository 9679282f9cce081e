"""
Write :mod:`rot_convert.core.euler_generated`: quaternion -> Euler, one function per convention.

    python -m rot_convert.core.euler_generator      # rewrites euler_generated.py

The single-rotation path is plain Python, where every variable lookup, index and branch costs
time. Writing the Bernardes-Viollet method out once per convention turns the axis indices, the
sign eps and the intrinsic/extrinsic and proper/Tait-Bryan branches into constants and fuses the
normalisation of a raw quaternion into the same function. The output is ordinary source code,
committed to the repository; a test regenerates it and fails if the committed file differs.
:func:`rot_convert.core.euler.reference_euler` is the plain form of the same equations that the
generated functions are tested against.

"""

import pathlib

from rot_convert.core.conventions import RECORDS

TARGET = pathlib.Path(__file__).with_name('euler_generated.py')

_HEADER = '''"""
Quaternion -> Euler angles, one function per convention (GENERATED: do not edit).

Written by :mod:`rot_convert.core.euler_generator` from the equations in
:mod:`rot_convert.core.euler`; ``test_core_euler.py`` regenerates this file and fails if it
differs. Each convention ``name`` has two functions:

- ``_unit_<name>(q, degrees)``: from a canonical unit quaternion (x, y, z, w);
- ``_raw_<name>(q, conv, degrees)``: from 4 values of which the first is a plain float (the
  hub's fast path checks it), normalised here (``conv`` is unused, it is there so that the hub
  calls every route alike); anything unusual (not four plain floats, a norm outside
  (1e-300, 1e300), zero, nan, inf) goes through
  :func:`rot_convert.core.quaternion.to_unit_quaternion`, which normalises carefully or raises
  ConversionError.

:data:`FROM_UNIT_QUATERNION` and :data:`FROM_RAW_QUATERNION` hold them in
:attr:`Convention.index` order.

"""

import math

from rot_convert.core.angles import R2D
from rot_convert.core.quaternion import canonical, to_unit_quaternion

_atan = math.atan
_atan2 = math.atan2
_hypot = math.hypot
_sqrt = math.sqrt
_PI = math.pi
_TAU = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi

#: Half-angle hypot (unit quaternion scale) at or below which a lock counts as exact: 4 ulp of
#: 1, so b within about 1.8e-15 rad of the lock.
EXACT_LOCK = 4.0 * 2.220446049250313e-16
'''

_RAW_PROLOGUE = """\
    try:
        x, y, z, w = q
    except (TypeError, ValueError):
        y = None
    if not (y.__class__ is float and z.__class__ is float and w.__class__ is float):
        return _unit_{name}(to_unit_quaternion(q, None, False), degrees)
    n = _hypot(x, y, z, w)
    if not 1e-300 < n < 1e300:
        return _unit_{name}(to_unit_quaternion(q, None, False), degrees)
    x = x / n
    y = y / n
    z = z / n
    w = w / n
    if not w > 0.0:
        x, y, z, w = canonical(x, y, z, w)
"""

_UNIT_PROLOGUE = """\
    x, y, z, w = q
"""

# Proper Euler (k = i): w = cos B cos(A+C), q_i = cos B sin(A+C), q_j = sin B cos(A-C),
# eps q_m = sin B sin(A-C); B = b/2 from the ratio of the two hypots (atan, not atan2: the
# smaller over the larger, so the argument is <= 1).
_PROPER = """\
    qm = {qm}
    hp = _sqrt(w * w + {qi} * {qi})
    hm = _sqrt({qj} * {qj} + qm * qm)
    if hm <= hp:
        b = 2.0 * _atan(hm / hp)
    else:
        b = 2.0 * (_HALF_PI - _atan(hp / hm))
    plus = _atan2({qi}, w)
    minus = _atan2(qm, {qj})
    if hm <= EXACT_LOCK:
        minus = {lock_minus}
        b = 0.0
    elif hp <= EXACT_LOCK:
        plus = {lock_plus}
        b = _PI
"""

# Tait-Bryan: with C' = eps C, w + q_j = (cos B + sin B) cos(A+C'),
# q_i + eps q_k = (cos B + sin B) sin(A+C'), w - q_j = (cos B - sin B) cos(A-C'),
# q_i - eps q_k = (cos B - sin B) sin(A-C'); tan B = (hp - hm) / (hp + hm) (denominator >= 1).
_TAIT_BRYAN = """\
    pr = w + {qj}
    pi_ = {qi} {add} {qk}
    mr = w - {qj}
    mi = {qi} {sub} {qk}
    hp = _sqrt(pr * pr + pi_ * pi_)
    hm = _sqrt(mr * mr + mi * mi)
    b = 2.0 * _atan((hp - hm) / (hp + hm))
    plus = _atan2(pi_, pr)
    minus = _atan2(mi, mr)
    if hm <= EXACT_LOCK:
        minus = {lock_minus}
        b = _HALF_PI
    elif hp <= EXACT_LOCK:
        plus = {lock_plus}
        b = -_HALF_PI
"""

_EPILOGUE = """\
{combine}
    if a > _PI:
        a -= _TAU
    elif a <= -_PI:
        a += _TAU
    if c > _PI:
        c -= _TAU
    elif c <= -_PI:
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


def _body(conv):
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
    if conv.proper:
        core = _PROPER.format(qi=qi, qj=qj, qm=qk if positive else '-' + qk, **locks)
    else:
        # eps q_k enters only as q_i +- eps q_k: the sign is folded into the operator.
        core = _TAIT_BRYAN.format(qi=qi, qj=qj, qk=qk, add='+' if positive else '-',
                                  sub='-' if positive else '+', **locks)
    return core + _EPILOGUE.format(combine=combine)


def _function(kind, conv):
    prologue = _RAW_PROLOGUE if kind == 'raw' else _UNIT_PROLOGUE
    what = '4 values (x, y, z, w), x a float' if kind == 'raw' else 'a canonical unit quaternion'
    args = 'q, conv, degrees' if kind == 'raw' else 'q, degrees'
    return ('\n\ndef _%s_%s(%s):\n    """Return [a, b, c] (%s, %s) of %s."""\n%s%s'
            % (kind, conv.name, args, conv.name, 'proper' if conv.proper else 'Tait-Bryan', what,
               prologue.format(name=conv.name), _body(conv)))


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
