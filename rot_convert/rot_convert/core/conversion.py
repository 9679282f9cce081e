"""
convert(): any registered representation to any other, through the unit-quaternion hub.

Every conversion is ``from_unit_quaternion(to_unit_quaternion(values))`` of the two
representations' hooks modules (see :mod:`rot_convert.core`), as their records in
:mod:`rot_convert.core.representations` name them. One rotation (a flat sequence)
takes pure :mod:`math` code and returns a list of floats; an (N, k) array-like takes the
numpy-vectorised ``*_rows`` hooks and returns an (N, m) array whose row i agrees with
converting row i alone within 4 ulp of max(the row's largest |component|, pi) (180 in degrees,
1 for unitless values), bit for bit where numpy's ``arctan2`` and ``arctan`` are libm's (see
:mod:`rot_convert.testing.asserts`).

:func:`convert` is the hub, the one place that looks a route up, checks the values and calls the
hooks; :func:`to_quaternion` and :func:`from_quaternion` call it with a private route key of their
own (one rotation only), and :func:`from_canonical_quaternion`, which trusts its input, takes
its route without the guard. Its guard lets one rotation given as a
list or tuple of plain finite floats (``__class__ is float``, see docs/speed.md) go straight to the
hooks; anything else takes :func:`_convert_careful`: a batch, or one rotation cleaned first
(:func:`rot_convert.core.inputs.clean`). So the one-rotation hooks only ever see plain finite
floats, and check nothing themselves. For quaternion -> Euler, the commonest pair, the route is the
generated function alone, which needs no normalisation (its equations are homogeneous in q);
batches of that pair take its array form, :func:`rot_convert.core.euler.from_quaternion_rows`.

"""

import numpy as np

from rot_convert.core import euler, quaternion, representations
from rot_convert.core.conventions import parse_convention
from rot_convert.core.errors import ConversionError, describe
from rot_convert.core.euler_generated import FROM_RAW_QUATERNION, FROM_UNIT_QUATERNION
from rot_convert.core.inputs import clean, flag, rows

#: The seven built-in representation names, in the order of the docs table (a representation
#: registered later, see :mod:`rot_convert.core.representations`, is in its ``names()``).
REPRESENTATIONS = representations.names()

_QUATERNION_IN = quaternion.to_unit_quaternion
_EULER_OUT = euler.from_unit_quaternion

#: Rows per chunk on the array path: keeps every temporary in the CPU cache (the elementwise
#: passes are memory-bound otherwise); results do not depend on it.
CHUNK = 8192


def convert(values, from_repr, to_repr, *, from_convention=None, to_convention=None,
            degrees=False):
    """
    Convert rotations between representations.

    Parameters
    ----------
    values : sequence of float, or (N, k) array-like
        One rotation as a flat sequence, or N rotations as rows.
    from_repr, to_repr : str
        One of :data:`REPRESENTATIONS`.
    from_convention, to_convention : str or None
        Euler convention (any of :data:`CONVENTIONS`; None or '' = ``sxyz``). Given for a
        non-euler representation it is still validated, otherwise ignored.
    degrees : bool
        Euler angles, rotation-vector magnitude and axis-angle angle in degrees, in and out.
        Only True, False or a numpy bool.

    Returns
    -------
    list of float or numpy.ndarray
        A list for one rotation; an (N, m) float array for a batch. Always finite.

    Raises
    ------
    ConversionError
        For every bad input (and no other exception type).

    Examples
    --------
    >>> [round(v, 12) for v in convert([0.0, 0.0, 90.0], 'euler', 'quaternion', degrees=True)]
    [0.0, 0.0, 0.707106781187, 0.707106781187]
    >>> convert([[0.0, 0.0, 0.0, 2.0]], 'quaternion', 'rotation_vector')
    array([[0., 0., 0.]])

    """
    # The hub (see the module docstring): the one route lookup and the one guard.
    try:
        route = _ROUTES[from_repr][to_repr][from_convention][to_convention]
    except Exception:  # noqa: BLE001 - not seen yet, unhashable or hostile: _route() decides
        route = _route(from_repr, to_repr, from_convention, to_convention)
    first, second, cin, cout, count, checked = route
    if degrees is not False and degrees is not True:
        degrees = flag(degrees, 'degrees')
    try:
        # The guard: a list or tuple of `count` plain floats, all finite (their sum times 0.0
        # is 0.0 only then; a sum that overflows merely takes the careful path) unless the
        # first hook refuses non-finite values itself (`checked`, see _route). Unpacked into
        # names count by count: the fastest test in Python.
        plain = False
        if values.__class__ is list or values.__class__ is tuple:
            if count == 4:
                try:
                    a, b, c, d = values
                except ValueError:  # another count: clean() says so
                    a = b = c = d = None
                plain = (a.__class__ is float and b.__class__ is float and c.__class__ is float
                         and d.__class__ is float and (checked or (a + b + c + d) * 0.0 == 0.0))
            elif count == 3:
                try:
                    a, b, c = values
                except ValueError:
                    a = b = c = None
                plain = (a.__class__ is float and b.__class__ is float and c.__class__ is float
                         and (checked or (a + b + c) * 0.0 == 0.0))
            elif count == 9:
                try:
                    a, b, c, d, e, f, g, h, i = values
                except ValueError:
                    a = b = c = d = e = f = g = h = i = None
                plain = (a.__class__ is float and b.__class__ is float and c.__class__ is float
                         and d.__class__ is float and e.__class__ is float and f.__class__ is float
                         and g.__class__ is float and h.__class__ is float and i.__class__ is float
                         and (checked or (a + b + c + d + e + f + g + h + i) * 0.0 == 0.0))
        if not plain:
            return _convert_careful(values, from_repr, to_repr, route, degrees)
        if second is None:
            return first(values, cout, degrees)
        return second(first(values, cin, degrees), cout, degrees)
    except ConversionError:
        raise
    except Exception as exc:  # noqa: BLE001 - safety net: the contract is ConversionError only
        raise ConversionError('cannot convert %s %s to %s: %s: %s'
                              % (_name(from_repr), describe(values), _name(to_repr),
                                 type(exc).__name__, exc)) from exc


class _OneRotation:
    """A route key no caller can pass, for the one-rotation entry points (no batches)."""

    def __init__(self, meaning):
        self.meaning = meaning

    def __repr__(self):
        return '<%s>' % self.meaning


#: The route keys of to_quaternion() (to the canonical unit quaternion, a tuple: its route is
#: the to-unit hook alone), from_quaternion() (a quaternion, one rotation) and
#: from_canonical_quaternion() (from a canonical unit quaternion: the from-unit hook alone,
#: unguarded).
_UNIT = _OneRotation('the canonical unit quaternion')
_QUATERNION = _OneRotation('one quaternion')
_CANONICAL = _OneRotation('a canonical unit quaternion')


def to_quaternion(values, from_repr, *, convention=None, degrees=False):
    """
    Convert one rotation to its canonical unit quaternion (x, y, z, w); pure :mod:`math`.

    Return a tuple of plain floats (which :func:`from_canonical_quaternion` takes as it is).
    Raise ConversionError for bad input, like :func:`convert`.

    >>> to_quaternion([0.0, 0.0, 180.0], 'euler', degrees=True)
    (0.0, 0.0, 1.0, 6.123233995736766e-17)

    """
    return convert(values, from_repr, _UNIT, from_convention=convention, degrees=degrees)


def from_quaternion(q, to_repr, *, convention=None, degrees=False):
    """
    Convert one quaternion (x, y, z, w) of any non-zero norm to ``to_repr``; pure :mod:`math`.

    Return a list of floats, as :func:`convert` does for one rotation. Raise ConversionError for
    bad input (a zero quaternion, ...). For a quaternion from :func:`to_quaternion`,
    :func:`from_canonical_quaternion` skips the normalisation.

    >>> from_quaternion([0.0, 0.0, 0.0, 2.0], 'axis_angle')
    [1.0, 0.0, 0.0, 0.0]

    """
    return convert(q, _QUATERNION, to_repr, to_convention=convention, degrees=degrees)


def from_canonical_quaternion(q, to_repr, *, convention=None, degrees=False):
    """
    Convert a quaternion that :func:`to_quaternion` returned to ``to_repr``; pure :mod:`math`.

    ``q`` must be such a result (a canonical unit quaternion of plain floats): it is used as it
    is, without the check and normalisation of :func:`from_quaternion` (for converting one
    rotation to several outputs, as the node does per message). Anything else is the caller's
    error and may give a wrong answer: this is why it is not public API (not in
    ``rot_convert.__all__``, whose functions check every input). Return a list of floats.

    >>> q = to_quaternion([0.0, 0.0, 90.0], 'euler', degrees=True)
    >>> from_canonical_quaternion(q, 'axis_angle', degrees=True)
    [0.0, 0.0, 1.0, 90.0]

    """
    # convert()'s route, looked up here without its guard: through convert() this call would
    # cost about 40 % more (docs/speed.md), once per output of every message in the node.
    try:
        first, _, _, cout, _, _ = _ROUTES[_CANONICAL][to_repr][None][convention]
    except Exception:  # noqa: BLE001 - not seen yet, unhashable or hostile: _route() decides
        first, _, _, cout, _, _ = _route(_CANONICAL, to_repr, None, convention)
    if degrees is not False and degrees is not True:
        degrees = flag(degrees, 'degrees')
    try:
        return first(q, cout, degrees)
    except ConversionError:
        raise
    except Exception as exc:  # noqa: BLE001 - safety net: the contract is ConversionError only
        raise ConversionError('cannot convert quaternion %s: %s' % (describe(q), exc)) from exc


def _name(rep):
    """Return the representation name of a route key, for messages."""
    return 'quaternion' if type(rep) is _OneRotation else rep  # type(): hostile objects too


# _ROUTES[from_repr][to_repr][from_convention][to_convention] = (first, second, cin, cout,
# count, checked), filled by _route() as combinations are first used; only valid names get in,
# and at most _MAX_ROUTES. convert() returns second(first(values, cin, degrees), cout, degrees),
# or where second is None first(values, cout, degrees) alone: the generated function for
# quaternion -> Euler, the to-unit hook for to_quaternion (whose cout is its cin), the from-unit
# hook for from_canonical_quaternion. count is the number of values of the input; checked says
# that the first hook refuses non-finite values itself (its module's REFUSES_NON_FINITE), or
# that they are a canonical quaternion's (from_canonical_quaternion), so the guard need not.
_ROUTES = {}
_MAX_ROUTES = 4096
_route_count = 0


def _route(from_repr, to_repr, from_convention, to_convention):
    """Look the names up (ConversionError for a bad one) and return the route."""
    cin, cout = parse_convention(from_convention), parse_convention(to_convention)
    if from_repr is _CANONICAL:
        to_unit, count, checked = None, 4, True
    else:
        record = representations.get(_name(from_repr))
        module = representations.hooks(record.name)
        to_unit, count = module.to_unit_quaternion, record.count
        checked = getattr(module, 'REFUSES_NON_FINITE', False) is True
    if to_repr is _UNIT:
        route = (to_unit, None, cin, cin, count, checked)
    else:
        from_unit = representations.hooks(representations.get(to_repr).name).from_unit_quaternion
        if from_unit is _EULER_OUT:  # the generated function itself: one call fewer
            from_unit = FROM_UNIT_QUATERNION[cout.index]
            if to_unit is _QUATERNION_IN:  # fused: the raw generated function alone (which
                # leaves non-finite values to quaternion.to_unit_quaternion, as it does zero)
                to_unit, from_unit = FROM_RAW_QUATERNION[cout.index], None
        if to_unit is None or from_unit is None:
            route = (to_unit or from_unit, None, cin, cout, count, checked)
        else:
            route = (to_unit, from_unit, cin, cout, count, checked)
    global _route_count
    if _route_count < _MAX_ROUTES:
        by_from = _ROUTES.setdefault(from_repr, {}).setdefault(to_repr, {})
        by_from.setdefault(from_convention, {})[to_convention] = route
        _route_count += 1
    return route


def _forget_routes():
    """Empty the route cache (a route may name a representation no longer registered)."""
    global _route_count
    _ROUTES.clear()
    _route_count = 0


representations.on_change(_forget_routes)


def _convert_careful(values, from_repr, to_repr, route, degrees):
    """Convert anything but the guard's plain floats: a batch, or one rotation of any kind."""
    if (type(from_repr) is not _OneRotation and type(to_repr) is not _OneRotation
            and _is_batch(values, from_repr)):
        return _convert_rows(values, from_repr, to_repr, route[2], route[3], degrees)
    first, second, cin, cout, count, _ = route
    values = clean(values, count, _name(from_repr))  # plain floats, or ConversionError
    if second is None:
        return first(values, cout, degrees)
    return second(first(values, cin, degrees), cout, degrees)


def _is_batch(values, rep):
    """Tell a 2-D batch from one rotation; raise for arrays of other dimensions."""
    if isinstance(values, np.ndarray):
        if values.ndim == 2:
            return True
        if values.ndim != 1:
            count = representations.get(rep).count
            raise ConversionError('%s expects one rotation of %d values or an (N, %d) array, got '
                                  'an array of shape %s' % (rep, count, count, values.shape))
        return False
    if isinstance(values, (list, tuple)) and values:
        first = values[0]
        return isinstance(first, (list, tuple)) or (
            isinstance(first, np.ndarray) and first.ndim > 0)
    return False


def _convert_rows(values, from_repr, to_repr, cin, cout, degrees):
    arr = rows(values, representations.get(from_repr).count, from_repr)
    if from_repr == 'quaternion' and to_repr == 'euler':  # fused, as the one-rotation route
        return euler.from_quaternion_rows(arr, cout, degrees)
    to_rows = representations.hooks(from_repr).to_unit_quaternion_rows
    from_rows = representations.hooks(to_repr).from_unit_quaternion_rows
    count = len(arr)
    if count <= CHUNK:
        return np.ascontiguousarray(from_rows(to_rows(arr, cin, degrees), cout, degrees),
                                    dtype=float)
    out = np.empty((count, representations.get(to_repr).count))
    try:
        for start in range(0, count, CHUNK):
            stop = start + CHUNK
            out[start:stop] = from_rows(to_rows(arr[start:stop], cin, degrees), cout, degrees)
    except ConversionError:
        from_rows(to_rows(arr, cin, degrees), cout, degrees)  # again, whole: global row numbers
        raise
    return out
