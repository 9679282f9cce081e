"""
Input validation shared by every public function: numbers, arrays of numbers and flags.

One rule decides what counts as a number, for one rotation and for every row of a batch alike:

- a value is a *real number* when it is a Python ``int``, ``float`` or ``bool``, any other
  :class:`numbers.Real` (numpy integer and floating scalars, ``fractions.Fraction``), a numpy
  bool, or a 0-d numpy array of bool, integer or floating dtype;
- an array (a batch, or one rotation given as an ndarray) is accepted when numpy's dtype is
  bool, integer or floating, or when its dtype is ``object`` and every element is a real number;
- the values must convert to finite float64 numbers.

Everything else (strings, even numeric ones; bytes; complex; None; nested sequences;
``decimal.Decimal``) is refused with a :class:`ConversionError` naming the value.

"""

import math
import numbers

import numpy as np

from rot_convert.core.errors import ConversionError, describe

_NUMERIC_KINDS = 'biuf'
_NOT_SEQUENCES = (str, bytes, bytearray, set, frozenset, dict)


def is_real_number(item):
    """
    Tell whether one value counts as a real number (the rule in the module docstring).

    >>> [is_real_number(v) for v in (1, 2.5, True, '1.0', 1j, None)]
    [True, True, True, False, False, False]

    """
    if isinstance(item, (numbers.Real, np.bool_)):
        return True
    return (isinstance(item, np.ndarray) and item.ndim == 0
            and item.dtype.kind in _NUMERIC_KINDS)


def flag(value, name):
    """
    Return a flag as a plain bool: only True, False and numpy bools are accepted.

    A string such as ``'false'`` is refused rather than read by its truthiness.

    >>> flag(True, 'degrees'), flag(np.False_, 'degrees')
    (True, False)

    """
    if value is True or value is False:
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    raise ConversionError('%s must be True or False, got %s' % (name, describe(value)))


def clean(values, count, what):
    """
    Validate one rotation given as a flat sequence of ``count`` real, finite numbers.

    Return a tuple of plain floats. Raise ConversionError naming the problem (wrong count,
    non-numeric entry, nesting, non-finite entry).

    >>> clean([0, 0.5, True], 3, 'euler')
    (0.0, 0.5, 1.0)

    """
    if isinstance(values, np.ndarray):
        return tuple(_array_rows(values, count, what, ndim=1).tolist())
    if isinstance(values, _NOT_SEQUENCES) or values is None:
        raise ConversionError(
            '%s expects a sequence of %d numbers, got %s' % (what, count, describe(values)))
    try:
        items = list(values)
    except Exception:  # noqa: BLE001 - len()/iter() of hostile objects
        raise ConversionError(
            '%s expects a sequence of %d numbers, got %s' % (what, count, describe(values))
        ) from None
    if len(items) != count:
        raise ConversionError('%s expects %d values, got %d' % (what, count, len(items)))
    out = []
    for index, item in enumerate(items):
        if not is_real_number(item):
            raise ConversionError('%s value %d is not a real number: %s'
                                  % (what, index, describe(item)))
        try:
            number = float(item)
        except (TypeError, ValueError, OverflowError):
            raise ConversionError('%s value %d cannot be converted to float: %s'
                                  % (what, index, describe(item))) from None
        if not math.isfinite(number):
            raise ConversionError('%s value %d is not finite: %r' % (what, index, number))
        out.append(number)
    return tuple(out)


def float_array(values, what, expected='numbers'):
    """
    Return values of any shape as a finite float64 ndarray, or raise ConversionError.

    ``expected`` says what the values should be, for the message.

    >>> float_array([[1, 2], [3, 4.5]], 'points').tolist()
    [[1.0, 2.0], [3.0, 4.5]]

    """
    try:
        arr = _float64(values)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ConversionError('%s must be %s (%s)' % (what, expected, exc)) from None
    if not np.isfinite(arr).all():
        raise ConversionError('%s contains non-finite values' % what)
    return arr


def _float64(values):
    """Apply the array rule of the module docstring; raise TypeError/ValueError if it fails."""
    arr = np.asarray(values)
    kind = arr.dtype.kind
    if kind == 'O':
        for item in arr.ravel():
            if not is_real_number(item):
                raise TypeError('%s is not a real number' % describe(item))
    elif kind not in _NUMERIC_KINDS:  # strings (even numeric ones), complex, dates, ...
        raise TypeError('dtype %s is not numeric' % arr.dtype)
    return arr.astype(float, copy=False)


def _array_rows(values, count, what, ndim):
    try:
        arr = _float64(values)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ConversionError('%s: values must be one flat sequence of %d numbers or an (N, %d) '
                              'array of numbers (%s)' % (what, count, count, exc)) from None
    if arr.ndim != ndim:
        raise ConversionError('%s expects one rotation of %d values or an (N, %d) array, got an '
                              'array of shape %s' % (what, count, count, arr.shape))
    if arr.shape[-1] != count:
        if ndim == 1:
            raise ConversionError('%s expects %d values, got %d' % (what, count, arr.shape[0]))
        raise ConversionError('%s expects %d values per row, got %d (array shape %s)'
                              % (what, count, arr.shape[1], arr.shape))
    finite = np.isfinite(arr)
    if not finite.all():
        if ndim == 1:
            index = int(np.flatnonzero(~finite)[0])
            raise ConversionError('%s value %d is not finite: %r' % (what, index, arr[index]))
        row = int(np.flatnonzero(~finite.all(axis=1))[0])
        raise ConversionError('%s row %d has non-finite values: %s' % (what, row, arr[row]))
    return arr


def rows(values, count, what):
    """
    Return a batch as a finite float (N, count) array, or raise ConversionError.

    >>> rows([[0, 0, 0, 1]], 4, 'quaternion').tolist()
    [[0.0, 0.0, 0.0, 1.0]]

    """
    return _array_rows(values, count, what, ndim=2)
