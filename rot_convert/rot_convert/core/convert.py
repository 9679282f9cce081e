"""
convert(): any of the seven representations to any other, through the unit-quaternion hub.

One rotation (a flat sequence) takes a pure-:mod:`math` path and returns a list of floats; an
(N, k) array-like takes a numpy-vectorised path and returns an (N, m) array whose row i equals
converting row i alone.

"""

import numbers

import numpy as np

from rot_convert.core import axis_angle, euler, gibbs, matrix, mrp, quaternion, rotvec
from rot_convert.core.conventions import _DEFAULT, _TABLE, _show, parse_convention
from rot_convert.core.errors import ConversionError

#: The seven representation names, in the order of the docs table.
REPRESENTATIONS = (
    'quaternion', 'matrix', 'euler', 'rodrigues', 'rotation_vector', 'mrp', 'axis_angle')

# name -> (values in, values out, module)
_REPR = {
    'quaternion': (4, quaternion),
    'matrix': (9, matrix),
    'euler': (3, euler),
    'rodrigues': (3, gibbs),
    'rotation_vector': (3, rotvec),
    'mrp': (3, mrp),
    'axis_angle': (4, axis_angle),
}
_TO_Q = {name: mod.to_quat for name, (_, mod) in _REPR.items()}
_FROM_Q = {name: mod.from_quat for name, (_, mod) in _REPR.items()}
_COUNT = {name: count for name, (count, _) in _REPR.items()}
_QUAT_IN = quaternion.to_quat
_EULER_OUT = euler.from_quat
_FROM_RAW = euler.FROM_RAW
_FROM_UNIT = euler.FROM_UNIT
# spelling -> the specialised raw quaternion -> Euler function (None and '' = the default).
_RAW_BY_SPELLING = {spelling: _FROM_RAW[conv.index] for spelling, conv in _TABLE.items()}
_RAW_BY_SPELLING[''] = _RAW_DEFAULT = _FROM_RAW[_DEFAULT.index]


def _representation(name, table):
    try:
        found = table.get(name)
    except TypeError:
        found = None
    if found is None:
        raise ConversionError('unknown representation %s; accepted: %s'
                              % (_show(name), ', '.join(REPRESENTATIONS)))
    return found


def _convention(spelling, rep):
    """Parse a convention for representation ``rep``; validated always, used only for euler."""
    if spelling is None:
        return _DEFAULT
    try:
        conv = _TABLE.get(spelling)
    except Exception:  # noqa: BLE001 - unhashable or hostile objects
        conv = None
    if conv is None:
        conv = parse_convention(spelling)
    return conv


def _to_array(values, count, what):
    """Convert a batch to a finite float (N, count) array, or raise ConversionError."""
    try:
        arr = np.asarray(values)
        kind = arr.dtype.kind
        if kind == 'O':  # mixed objects: numbers only, as clean() demands of a single rotation
            for item in arr.ravel():
                if not isinstance(item, numbers.Real):
                    raise TypeError('%s is not a real number' % _show(item))
        elif kind not in 'fiub':  # strings (even numeric ones), complex, dates, ...
            raise TypeError('dtype %s is not numeric' % arr.dtype)
        arr = arr.astype(float, copy=False)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ConversionError('%s: values must be one flat sequence of %d numbers or an (N, %d) '
                              'array of numbers (%s)' % (what, count, count, exc)) from None
    if arr.ndim != 2:
        raise ConversionError('%s expects one rotation of %d values or an (N, %d) array, got an '
                              'array of shape %s' % (what, count, count, arr.shape))
    if arr.shape[1] != count:
        raise ConversionError('%s expects %d values per row, got %d (array shape %s)'
                              % (what, count, arr.shape[1], arr.shape))
    finite = np.isfinite(arr)
    if not finite.all():
        row = int(np.flatnonzero(~finite.all(axis=1))[0])
        raise ConversionError('%s row %d has non-finite values: %s' % (what, row, arr[row]))
    return arr


def _single_values(values, count, what):
    """Turn an ndarray or other sequence of one rotation into a tuple of floats."""
    if isinstance(values, np.ndarray):
        if values.ndim != 1:
            raise ConversionError('%s expects %d values, got an array of shape %s'
                                  % (what, count, values.shape))
        if values.dtype.kind not in 'fiu':
            raise ConversionError('%s values must be numbers, got dtype %s' % (what, values.dtype))
        values = values.tolist()
    return quaternion.clean(values, count, what)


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

    Returns
    -------
    list of float or numpy.ndarray
        A list for one rotation; an (N, m) float array for a batch. Always finite.

    Raises
    ------
    ConversionError
        For every bad input (and no other exception type).

    """
    try:
        # Hot pair first: one quaternion of plain floats -> Euler, fused and specialised. Any
        # surprise (odd values, spelling, a norm needing rescaling) falls through to the
        # general path below, which gives the same result or the right error.
        if (from_convention is None and (degrees is False or degrees is True)
                and to_repr == 'euler' and from_repr == 'quaternion'
                and (type(values) is list or type(values) is tuple)):
            if to_convention is None:
                return _RAW_DEFAULT(values, degrees)
            fused = _RAW_BY_SPELLING.get(to_convention)
            if fused is not None:
                return fused(values, degrees)
    except Exception:  # noqa: BLE001 - see above
        pass
    try:
        to_q = _TO_Q[from_repr]
        from_q = _FROM_Q[to_repr]
    except Exception:  # noqa: BLE001 - KeyError, unhashable, hostile objects
        to_q = _representation(from_repr, _TO_Q)
        from_q = _representation(to_repr, _FROM_Q)
    if from_convention is None:
        cin = _DEFAULT
    else:
        cin = _TABLE.get(from_convention) if type(from_convention) is str else None
        if cin is None:
            cin = parse_convention(from_convention)
    if to_convention is None:
        cout = _DEFAULT
    else:
        cout = _TABLE.get(to_convention) if type(to_convention) is str else None
        if cout is None:
            cout = parse_convention(to_convention)
    if degrees is not False and degrees is not True:
        degrees = _flag(degrees)
    try:
        # Fast path: one rotation as a list or tuple of plain floats.
        if type(values[0]) is float and (type(values) is list or type(values) is tuple):
            if from_q is _EULER_OUT:
                if to_q is _QUAT_IN:  # the hot pair, fused (bit for bit the same result)
                    return _FROM_RAW[cout.index](values, degrees)
                return _FROM_UNIT[cout.index](to_q(values, cin, degrees), degrees)
            return from_q(to_q(values, cin, degrees), cout, degrees)
    except ConversionError:
        raise
    except Exception:  # noqa: BLE001 - anything odd in the values: take the careful path
        pass
    try:
        if _is_batch(values, from_repr):
            return _convert_batch(values, from_repr, to_repr, cin, cout, degrees)
        vals = _single_values(values, _COUNT[from_repr], from_repr)
        return from_q(to_q(vals, cin, degrees), cout, degrees)
    except ConversionError:
        raise
    except Exception as exc:  # noqa: BLE001 - safety net: the contract is ConversionError only
        raise ConversionError('cannot convert %s %s to %s: %s: %s'
                              % (from_repr, _show(values), to_repr, type(exc).__name__, exc)
                              ) from exc


def _flag(degrees):
    try:
        return bool(degrees)
    except Exception:  # noqa: BLE001
        raise ConversionError('degrees must be True or False, got %s' % _show(degrees)) from None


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
        return isinstance(values[0], (list, tuple, np.ndarray))
    return False


#: Rows per chunk on the array path: keeps every temporary in the CPU cache (the elementwise
#: passes are memory-bound otherwise); results do not depend on it.
CHUNK = 8192


def _convert_batch(values, from_repr, to_repr, cin, cout, degrees):
    arr = _to_array(values, _COUNT[from_repr], from_repr)
    to_b = _REPR[from_repr][1].to_quat_batch
    from_b = _REPR[to_repr][1].from_quat_batch
    count = len(arr)
    if count <= CHUNK:
        return np.ascontiguousarray(from_b(to_b(arr, cin, degrees), cout, degrees), dtype=float)
    out = np.empty((count, _COUNT[to_repr]))
    try:
        for start in range(0, count, CHUNK):
            stop = start + CHUNK
            out[start:stop] = from_b(to_b(arr[start:stop], cin, degrees), cout, degrees)
    except ConversionError:
        from_b(to_b(arr, cin, degrees), cout, degrees)  # again, whole: global row numbers
        raise
    return out


def to_quaternion(values, from_repr, *, convention=None, degrees=False):
    """
    Convert one rotation to its canonical unit quaternion (x, y, z, w); pure :mod:`math`.

    Raises ConversionError for bad input, like :func:`convert`.

    """
    to_q = _representation(from_repr, _TO_Q)
    conv = _convention(convention, from_repr)
    degrees = _flag(degrees)
    if not (type(values) in (list, tuple) and values and type(values[0]) is float):
        values = _single_values(values, _COUNT[from_repr], from_repr)
    try:
        return to_q(values, conv, degrees)
    except ConversionError:
        raise
    except Exception:  # noqa: BLE001
        return to_q(quaternion.clean(values, _COUNT[from_repr], from_repr), conv, degrees)


def from_quaternion(q, to_repr, *, convention=None, degrees=False):
    """
    Convert one unit quaternion (x, y, z, w), assumed canonical (as from to_quaternion).

    Returns a list of floats in ``to_repr``; pure :mod:`math`.

    """
    from_q = _representation(to_repr, _FROM_Q)
    conv = _convention(convention, to_repr)
    if not (type(q) is tuple and len(q) == 4):
        q = quaternion.clean(q, 4, 'quaternion')
    return from_q(q, conv, _flag(degrees))
