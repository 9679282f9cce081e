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

There is one fast path, for one rotation given as a list or tuple whose first value is a plain
float: one lookup of the four names (nested dicts) gives the functions to call (the two
hooks, composed). Each hook checks that all its values are plain finite floats (``__class__ is
float``, see docs/speed.md) and cleans anything else itself
(:func:`rot_convert.core.inputs.clean`), so the fast path gives exactly what the careful path
gives, including its errors. For quaternion -> Euler, the commonest pair, that function is the
generated one, which needs no normalisation (its equations are homogeneous in q); batches of that
pair take its array form, :func:`rot_convert.core.euler.from_quaternion_rows`. Everything else
takes :func:`_convert_careful`.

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
        return _convert_careful(values, from_repr, to_repr, (first, second, cin, cout), degrees)
    except ConversionError:
        raise
    except Exception as exc:  # noqa: BLE001 - safety net: the contract is ConversionError only
        raise ConversionError('cannot convert %s %s to %s: %s: %s'
                              % (from_repr, describe(values), to_repr, type(exc).__name__, exc)
                              ) from exc


# _ROUTES[from_repr][to_repr][from_convention][to_convention] = (first, second, cin, cout),
# filled by _route() as combinations are first used; only valid names get in, and at most
# _MAX_ROUTES. The lookup is written out in convert(), to_quaternion() and from_quaternion()
# (each a function call or one dict of 4-tuples would cost more, see docs/speed.md); _route()
# is the one place a route is made.
# The fast path returns second(first(values, cin, degrees), cout, degrees): the two hooks, or
# for quaternion -> Euler first(values, cout, degrees), the generated function, alone.
_ROUTES = {}
_MAX_ROUTES = 4096
_route_count = 0


def _route(from_repr, to_repr, from_convention, to_convention):
    """Look the names up (ConversionError for a bad one) and return the route."""
    to_unit = representations.hooks(representations.get(from_repr).name).to_unit_quaternion
    from_unit = representations.hooks(representations.get(to_repr).name).from_unit_quaternion
    cin, cout = parse_convention(from_convention), parse_convention(to_convention)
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


def _forget_routes():
    """Empty the route cache (a route may name a representation no longer registered)."""
    global _route_count
    _ROUTES.clear()
    _route_count = 0


representations.on_change(_forget_routes)


def _convert_careful(values, from_repr, to_repr, route, degrees):
    """Convert anything but the fast path's input: a batch, or one rotation of any kind."""
    if _is_batch(values, from_repr):
        return _convert_rows(values, from_repr, to_repr, route[2], route[3], degrees)
    first, second, cin, cout = route
    vals = clean(values, representations.get(from_repr).count, from_repr)
    if second is None:  # the fused quaternion -> Euler route, as the fast path
        return first(vals, cout, degrees)
    return second(first(vals, cin, degrees), cout, degrees)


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


def _plain(values, what):
    """Return values if the fast path may take them (first value a plain float), else clean."""
    if (values.__class__ is list or values.__class__ is tuple) and values \
            and values[0].__class__ is float:
        return values
    return clean(values, representations.get(what).count, what)


def to_quaternion(values, from_repr, *, convention=None, degrees=False):
    """
    Convert one rotation to its canonical unit quaternion (x, y, z, w); pure :mod:`math`.

    Return a tuple of plain floats (which :func:`from_canonical_quaternion` takes as it is).
    Raise ConversionError for bad input, like :func:`convert`.

    >>> to_quaternion([0.0, 0.0, 180.0], 'euler', degrees=True)
    (0.0, 0.0, 1.0, 6.123233995736766e-17)

    """
    try:
        to_unit, _, cin, _ = _ROUTES[from_repr]['quaternion'][convention][None]
    except Exception:  # noqa: BLE001 - not seen yet, unhashable or hostile: _route() decides
        to_unit, _, cin, _ = _route(from_repr, 'quaternion', convention, None)
    if degrees is not False and degrees is not True:
        degrees = flag(degrees, 'degrees')
    try:
        return to_unit(_plain(values, from_repr), cin, degrees)
    except ConversionError:
        raise
    except Exception as exc:  # noqa: BLE001 - safety net: the contract is ConversionError only
        raise ConversionError('cannot convert %s %s: %s' % (from_repr, describe(values), exc)
                              ) from exc


def from_quaternion(q, to_repr, *, convention=None, degrees=False):
    """
    Convert one quaternion (x, y, z, w) of any non-zero norm to ``to_repr``; pure :mod:`math`.

    Return a list of floats, as :func:`convert` does for one rotation. Raise ConversionError for
    bad input (a zero quaternion, ...). For a quaternion from :func:`to_quaternion`,
    :func:`from_canonical_quaternion` skips the check and the normalisation.

    >>> from_quaternion([0.0, 0.0, 0.0, 2.0], 'axis_angle')
    [1.0, 0.0, 0.0, 0.0]

    """
    # Called per output and message: the route lookup and the input check are inlined (a
    # function call costs as much as either); quaternion.to_unit_quaternion checks and cleans its
    # input itself, only the generated quaternion -> Euler route needs a plain first float (see
    # the module docstring).
    try:
        first, second, cin, cout = _ROUTES['quaternion'][to_repr][None][convention]
    except Exception:  # noqa: BLE001 - not seen yet, unhashable or hostile: _route() decides
        first, second, cin, cout = _route('quaternion', to_repr, None, convention)
    if degrees is not False and degrees is not True:
        degrees = flag(degrees, 'degrees')
    try:
        if second is not None:
            return second(first(q, cin, degrees), cout, degrees)
        if not ((q.__class__ is tuple or q.__class__ is list) and q and q[0].__class__ is float):
            q = clean(q, 4, 'quaternion')
        return first(q, cout, degrees)
    except ConversionError:
        raise
    except Exception as exc:  # noqa: BLE001 - safety net: the contract is ConversionError only
        raise ConversionError('cannot convert quaternion %s: %s' % (describe(q), exc)) from exc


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
    try:
        _, second, _, cout = _ROUTES['quaternion'][to_repr][None][convention]
    except Exception:  # noqa: BLE001 - not seen yet, unhashable or hostile: _route() decides
        _, second, _, cout = _route('quaternion', to_repr, None, convention)
    if degrees is not False and degrees is not True:
        degrees = flag(degrees, 'degrees')
    try:
        if second is None:
            return FROM_UNIT_QUATERNION[cout.index](q, degrees)
        return second(q, cout, degrees)
    except Exception as exc:  # noqa: BLE001 - safety net: the contract is ConversionError only
        raise ConversionError('cannot convert quaternion %s: %s' % (describe(q), exc)) from exc
