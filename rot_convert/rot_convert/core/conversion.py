"""
convert(): any of the seven representations to any other, through the unit-quaternion hub.

Every conversion is ``from_unit_quaternion(to_unit_quaternion(values))`` of the two
representation modules (the hooks, see :mod:`rot_convert.core`). One rotation (a flat sequence)
takes pure :mod:`math` code and returns a list of floats; an (N, k) array-like takes the
numpy-vectorised ``*_rows`` hooks and returns an (N, m) array whose row i agrees with
converting row i alone within 4 ulp of max(the row's largest |component|, pi) (180 in degrees,
1 for unitless values), bit for bit where numpy's ``arctan2`` and ``arctan`` are libm's (see
:mod:`rot_convert.testing.asserts`).

There is one fast path, for one rotation given as a list or tuple whose first value is a plain
float: one dict lookup of the four names gives the function to call (the two hooks, composed).
Each hook checks that all its values are plain finite floats (``value.__class__ is float``,
about twice as fast as ``type(value) is float``) and cleans anything else itself
(:func:`rot_convert.core.inputs.clean`), so the fast path gives exactly what the careful path
gives, including its errors. For quaternion -> Euler, the commonest pair, that function is the
generated one, which needs no normalisation (its equations are homogeneous in q); batches of that
pair take its array form, :func:`rot_convert.core.euler.from_quaternion_rows`. Everything else
takes :func:`_convert_careful`.

"""

import numpy as np

from rot_convert.core import (
    axis_angle,
    euler,
    matrix,
    mrp,
    quaternion,
    rodrigues,
    rotation_vector,
)
from rot_convert.core.conventions import parse_convention
from rot_convert.core.errors import ConversionError, describe
from rot_convert.core.euler_generated import FROM_RAW_QUATERNION, FROM_UNIT_QUATERNION
from rot_convert.core.inputs import clean, flag, rows

#: The seven representation names, in the order of the docs table.
REPRESENTATIONS = (
    'quaternion', 'matrix', 'euler', 'rodrigues', 'rotation_vector', 'mrp', 'axis_angle')

# name -> (values per rotation, module holding the four hooks)
_MODULES = {
    'quaternion': (4, quaternion),
    'matrix': (9, matrix),
    'euler': (3, euler),
    'rodrigues': (3, rodrigues),
    'rotation_vector': (3, rotation_vector),
    'mrp': (3, mrp),
    'axis_angle': (4, axis_angle),
}
_COUNT = {name: count for name, (count, _) in _MODULES.items()}
_TO_UNIT = {name: mod.to_unit_quaternion for name, (_, mod) in _MODULES.items()}
_FROM_UNIT = {name: mod.from_unit_quaternion for name, (_, mod) in _MODULES.items()}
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
    try:
        first, second, cin, cout = _ROUTES[from_repr][to_repr][from_convention][to_convention]
    except Exception:  # noqa: BLE001 - not seen yet, unhashable or hostile: _route() decides
        first, second, cin, cout = _route(from_repr, to_repr, from_convention, to_convention)
    if degrees is not False and degrees is not True:
        degrees = flag(degrees, 'degrees')
    try:
        value = values[0]
    except Exception:  # noqa: BLE001 - no first value: not the fast path's input
        value = None
    try:
        # The fast path (see the module docstring).
        if value.__class__ is float and (values.__class__ is list
                                         or values.__class__ is tuple):
            if second is None:
                return first(values, cout, degrees)
            return second(first(values, cin, degrees), cout, degrees)
        return _convert_careful(values, from_repr, to_repr, cin, cout, degrees)
    except ConversionError:
        raise
    except Exception as exc:  # noqa: BLE001 - safety net: the contract is ConversionError only
        raise ConversionError('cannot convert %s %s to %s: %s: %s'
                              % (from_repr, describe(values), to_repr, type(exc).__name__, exc)
                              ) from exc


# _ROUTES[from_repr][to_repr][from_convention][to_convention] = (first, second, cin, cout),
# filled by _route() as combinations are first used (nested dicts of str keys look up faster
# than one dict of 4-tuples); only valid names get in, and at most _MAX_ROUTES.
# The fast path returns second(first(values, cin, degrees), cout, degrees): the two hooks, or
# for quaternion -> Euler first(values, cout, degrees), the generated function, alone.
_ROUTES = {}
_MAX_ROUTES = 4096
_route_count = 0


def _route(from_repr, to_repr, from_convention, to_convention):
    """Look the names up (ConversionError for a bad one) and return the route."""
    to_unit, from_unit, cin, cout = _parse(from_repr, to_repr, from_convention, to_convention)
    if to_unit is _QUATERNION_IN and from_unit is _EULER_OUT:
        route = (FROM_RAW_QUATERNION[cout.index], None, cin, cout)
    else:
        route = (to_unit, from_unit, cin, cout)
    global _route_count
    if _route_count < _MAX_ROUTES:
        by_from = _ROUTES.setdefault(from_repr, {}).setdefault(to_repr, {})
        by_from.setdefault(from_convention, {})[to_convention] = route
        _route_count += 1
    return route


def _parse(from_repr, to_repr, from_convention, to_convention):
    """Look the names up like convert() does, raising ConversionError for a bad one."""
    return (_representation(from_repr, _TO_UNIT), _representation(to_repr, _FROM_UNIT),
            parse_convention(from_convention), parse_convention(to_convention))


def _representation(name, table):
    try:
        found = table.get(name)
    except Exception:  # noqa: BLE001 - unhashable or hostile objects are unknown names
        found = None
    if found is None:
        raise ConversionError('unknown representation %s; accepted: %s'
                              % (describe(name), ', '.join(REPRESENTATIONS)))
    return found


def _convert_careful(values, from_repr, to_repr, cin, cout, degrees):
    """Convert anything but the fast path's input: a batch, or one rotation of any kind."""
    if _is_batch(values, from_repr):
        return _convert_rows(values, from_repr, to_repr, cin, cout, degrees)
    vals = clean(values, _COUNT[from_repr], from_repr)
    if from_repr == 'quaternion' and to_repr == 'euler':  # the fused route, as the fast path
        return FROM_RAW_QUATERNION[cout.index](vals, cout, degrees)
    return _FROM_UNIT[to_repr](_TO_UNIT[from_repr](vals, cin, degrees), cout, degrees)


def _is_batch(values, rep):
    """Tell a 2-D batch from one rotation; raise for arrays of other dimensions."""
    if isinstance(values, np.ndarray):
        if values.ndim == 2:
            return True
        if values.ndim != 1:
            count = _COUNT[rep]
            raise ConversionError('%s expects one rotation of %d values or an (N, %d) array, got '
                                  'an array of shape %s' % (rep, count, count, values.shape))
        return False
    if isinstance(values, (list, tuple)) and values:
        first = values[0]
        return isinstance(first, (list, tuple)) or (
            isinstance(first, np.ndarray) and first.ndim > 0)
    return False


def _convert_rows(values, from_repr, to_repr, cin, cout, degrees):
    arr = rows(values, _COUNT[from_repr], from_repr)
    if from_repr == 'quaternion' and to_repr == 'euler':  # fused, as the one-rotation route
        return euler.from_quaternion_rows(arr, cout, degrees)
    to_rows = _MODULES[from_repr][1].to_unit_quaternion_rows
    from_rows = _MODULES[to_repr][1].from_unit_quaternion_rows
    count = len(arr)
    if count <= CHUNK:
        return np.ascontiguousarray(from_rows(to_rows(arr, cin, degrees), cout, degrees),
                                    dtype=float)
    out = np.empty((count, _COUNT[to_repr]))
    try:
        for start in range(0, count, CHUNK):
            stop = start + CHUNK
            out[start:stop] = from_rows(to_rows(arr[start:stop], cin, degrees), cout, degrees)
    except ConversionError:
        from_rows(to_rows(arr, cin, degrees), cout, degrees)  # again, whole: global row numbers
        raise
    return out


def _single_route(from_repr, to_repr, from_convention, to_convention):
    """Return the cached route of convert() for these names (ConversionError for a bad one)."""
    try:
        return _ROUTES[from_repr][to_repr][from_convention][to_convention]
    except Exception:  # noqa: BLE001 - not seen yet, unhashable or hostile: _route() decides
        return _route(from_repr, to_repr, from_convention, to_convention)


def _plain(values, count, what):
    """Return values if the fast path may take them (first value a plain float), else clean."""
    if (values.__class__ is list or values.__class__ is tuple) and values \
            and values[0].__class__ is float:
        return values
    return clean(values, count, what)


def to_quaternion(values, from_repr, *, convention=None, degrees=False):
    """
    Convert one rotation to its canonical unit quaternion (x, y, z, w); pure :mod:`math`.

    Raise ConversionError for bad input, like :func:`convert`.

    >>> to_quaternion([0.0, 0.0, 180.0], 'euler', degrees=True)
    (0.0, 0.0, 1.0, 6.123233995736766e-17)

    """
    to_unit, _, cin, _ = _single_route(from_repr, 'quaternion', convention, None)
    if degrees is not False and degrees is not True:
        degrees = flag(degrees, 'degrees')
    try:
        q = to_unit(_plain(values, _COUNT[from_repr], from_repr), cin, degrees)
    except ConversionError:
        raise
    except Exception as exc:  # noqa: BLE001 - safety net: the contract is ConversionError only
        raise ConversionError('cannot convert %s %s: %s' % (from_repr, describe(values), exc)
                              ) from exc
    if q.__class__ is tuple and q is not values:  # only a tuple made here (see _last_unit)
        global _last_unit
        _last_unit = q
    return q


# The last result of to_quaternion(): a canonical unit quaternion of plain floats, in a tuple this
# module made (immutable). from_quaternion() given this very object uses it as it is, without its
# input check and normalisation (the node converts each message once to a quaternion, then to
# every output). Another thread replacing it only makes the identity test fail, never a result
# wrong. Anything else, equal or not, is checked and normalised.
_last_unit = None


def from_quaternion(q, to_repr, *, convention=None, degrees=False):
    """
    Convert one quaternion (x, y, z, w) of any non-zero norm to ``to_repr``; pure :mod:`math`.

    Return a list of floats, as :func:`convert` does for one rotation. Raise ConversionError for
    bad input (a zero quaternion, ...). The tuple just returned by :func:`to_quaternion` is used
    as it is (it is canonical and unit to rounding, see ``_last_unit``).

    >>> from_quaternion([0.0, 0.0, 0.0, 2.0], 'axis_angle')
    [1.0, 0.0, 0.0, 0.0]

    """
    # Called per output and message by the node: the route lookup and the input check are
    # inlined (each function call costs about 50 ns); quaternion.to_unit_quaternion checks and
    # cleans its input itself, only the generated quaternion -> Euler route needs a plain first
    # float (see the module docstring).
    try:
        first, second, cin, cout = _ROUTES['quaternion'][to_repr][None][convention]
    except Exception:  # noqa: BLE001 - not seen yet, unhashable or hostile: _route() decides
        first, second, cin, cout = _route('quaternion', to_repr, None, convention)
    if degrees is not False and degrees is not True:
        degrees = flag(degrees, 'degrees')
    try:
        if q is _last_unit:  # to_quaternion's last result: nothing to check (see _last_unit)
            if second is None:
                return FROM_UNIT_QUATERNION[cout.index](q, degrees)
            return second(q, cout, degrees)
        if second is not None:
            return second(first(q, cin, degrees), cout, degrees)
        if not ((q.__class__ is tuple or q.__class__ is list) and q and q[0].__class__ is float):
            q = clean(q, 4, 'quaternion')
        return first(q, cout, degrees)
    except ConversionError:
        raise
    except Exception as exc:  # noqa: BLE001 - safety net: the contract is ConversionError only
        raise ConversionError('cannot convert quaternion %s: %s' % (describe(q), exc)) from exc
