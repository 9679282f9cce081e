"""
Reliability of the core's convert() under hostile input (issue 7, "Hostile input: the library").

Hypothesis throws arbitrary floats (NaN, +-inf, subnormals, 1e308, -0.0), arbitrary lengths and
nesting (empty, None, strings, 3-D), and arbitrary strings for representations and conventions at
convert(). The properties: only ConversionError ever escapes, and every success is finite and a
valid rotation (unit canonical quaternion, orthonormal det +1 matrix, Euler angles, rotation
vector, MRP and axis-angle in range). The batch path must agree with the single path row by row,
as convert()'s docstring promises.
"""

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from reliability_util import check_result, quaternions_close

from rot_convert import CONVENTIONS, REPRESENTATIONS, ConversionError, convert, parse_convention

COUNT = {'quaternion': 4, 'matrix': 9, 'euler': 3, 'rodrigues': 3, 'rotation_vector': 3,
         'mrp': 3, 'axis_angle': 4}

EDGE = [0.0, -0.0, 1.0, -1.0, 0.5, math.pi, -math.pi, math.pi / 2, 2 * math.pi, 180.0, 90.0,
        1e308, -1e308, 1.7976931348623157e308, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-160,
        1e160, 1e-16, math.nan, math.inf, -math.inf]

any_float = st.one_of(st.sampled_from(EDGE), st.floats(allow_nan=True, allow_infinity=True,
                                                        allow_subnormal=True))
finite_float = st.one_of(st.sampled_from([v for v in EDGE if math.isfinite(v)]),
                         st.floats(allow_nan=False, allow_infinity=False, allow_subnormal=True))
# Anything that might end up in a value list.
any_item = st.one_of(
    any_float, any_float, st.integers(-10, 10), st.integers(min_value=10 ** 300),
    st.booleans(), st.none(), st.text(max_size=4), st.just('1.0'), st.complex_numbers(),
    st.builds(np.float64, finite_float), st.builds(np.float32, st.floats(width=32)),
    st.lists(any_float, max_size=3))

hostile_text = st.one_of(
    st.text(max_size=20), st.text(min_size=1000, max_size=3000),
    st.sampled_from(['', ' ', 'QUATERNION', 'quaternion ', 'Euler', 'sxyz\x00', 'sxyzz', 'xYz',
                     'rpy ', 'YPR', '\u00e9uler', '\U0001f600', 'x' * 10000, 'matrix\n']))
representation = st.one_of(st.sampled_from(REPRESENTATIONS), st.sampled_from(REPRESENTATIONS),
                           hostile_text, st.none(), st.integers(), st.binary(max_size=8),
                           st.builds(list))
convention = st.one_of(st.none(), st.just(''), st.sampled_from(CONVENTIONS),
                       st.sampled_from(CONVENTIONS), hostile_text, st.integers(),
                       st.binary(max_size=8), st.builds(list), st.just(math.nan))

values_any = st.recursive(
    st.one_of(any_item, st.lists(any_item, max_size=12)),
    lambda children: st.one_of(st.lists(children, max_size=5),
                               st.tuples(children, children)),
    max_leaves=40)


def _proper(conv):
    return parse_convention(conv if conv is not None else '').proper


def _check_success(out, to_repr, to_convention, degrees, batch):
    if batch:
        arr = np.asarray(out)
        assert arr.ndim == 2 and arr.shape[1] == COUNT[to_repr], arr.shape
        rows = arr.tolist()
    else:
        assert isinstance(out, list), type(out)
        assert all(type(v) is float for v in out), [type(v) for v in out]
        rows = [out]
    proper = _proper(to_convention) if to_repr == 'euler' else False
    for row in rows:
        check_result(to_repr, row, proper=proper, degrees=degrees)


def _attempt(values, from_repr, to_repr, from_convention, to_convention, degrees):
    """convert(); return its result or the ConversionError. Anything else fails the test."""
    try:
        return convert(values, from_repr, to_repr, from_convention=from_convention,
                       to_convention=to_convention, degrees=degrees)
    except ConversionError as exc:
        assert str(exc), 'ConversionError without a message'
        return exc


SETTINGS = settings(max_examples=700, suppress_health_check=list(HealthCheck))


@SETTINGS
@given(values=values_any, from_repr=representation, to_repr=representation,
       from_convention=convention, to_convention=convention, degrees=st.booleans())
def test_only_conversion_error_escapes_for_anything(values, from_repr, to_repr, from_convention,
                                                     to_convention, degrees):
    out = _attempt(values, from_repr, to_repr, from_convention, to_convention, degrees)
    if not isinstance(out, ConversionError):
        _check_success(out, to_repr, to_convention, degrees, isinstance(out, np.ndarray))


@st.composite
def single_case(draw, item=any_float):
    from_repr = draw(st.sampled_from(REPRESENTATIONS))
    count = COUNT[from_repr]
    length = draw(st.one_of(st.just(count), st.just(count), st.integers(0, 12)))
    values = draw(st.lists(item, min_size=length, max_size=length))
    container = draw(st.sampled_from(['list', 'tuple', 'array']))
    if container == 'tuple':
        values = tuple(values)
    elif container == 'array':
        try:
            values = np.asarray(values, dtype=float)
        except (TypeError, ValueError, OverflowError):
            pass
    return values, from_repr


@SETTINGS
@given(case=single_case(), to_repr=st.sampled_from(REPRESENTATIONS),
       from_convention=st.sampled_from(CONVENTIONS), to_convention=st.sampled_from(CONVENTIONS),
       degrees=st.booleans())
def test_single_rotation_of_edge_floats_is_valid_or_rejected(case, to_repr, from_convention,
                                                             to_convention, degrees):
    values, from_repr = case
    out = _attempt(values, from_repr, to_repr, from_convention, to_convention, degrees)
    if isinstance(out, ConversionError):
        return
    flat = [float(v) for v in values]
    assert len(flat) == COUNT[from_repr], 'accepted %d values for %s' % (len(flat), from_repr)
    assert all(math.isfinite(v) for v in flat), 'accepted non-finite input %r' % (flat,)
    _check_success(out, to_repr, to_convention, degrees, batch=False)
    # The result names the same rotation as the input (round trip through the quaternion hub).
    q_in = convert(values, from_repr, 'quaternion', from_convention=from_convention,
                   degrees=degrees)
    q_out = convert(out, to_repr, 'quaternion', from_convention=to_convention, degrees=degrees)
    check_result('quaternion', q_in)
    if to_repr != 'rodrigues':  # a huge Gibbs vector near 180 degrees loses digits
        assert quaternions_close(q_in, q_out, 1e-6), (q_in, q_out)


@SETTINGS
@given(case=single_case(), to_repr=st.sampled_from(REPRESENTATIONS),
       to_convention=st.sampled_from(CONVENTIONS), degrees=st.booleans())
def test_finite_values_of_the_right_count_mostly_convert(case, to_repr, to_convention, degrees):
    """Finite input of the right count fails only for the documented reasons."""
    values, from_repr = case
    flat = [float(v) for v in values]
    if len(flat) != COUNT[from_repr] or not all(math.isfinite(v) for v in flat):
        return
    out = _attempt(values, from_repr, to_repr, None, to_convention, degrees)
    if isinstance(out, ConversionError):
        text = str(out)
        assert any(word in text for word in ('zero', 'orthonormal', 'det', '180')), text
    else:
        _check_success(out, to_repr, to_convention, degrees, batch=False)


@st.composite
def batch_case(draw, item=any_float):
    from_repr = draw(st.sampled_from(REPRESENTATIONS))
    count = COUNT[from_repr]
    rows = draw(st.integers(0, 6))
    width = draw(st.one_of(st.just(count), st.just(count), st.integers(0, 10)))
    values = draw(st.lists(st.lists(item, min_size=width, max_size=width),
                           min_size=rows, max_size=rows))
    if draw(st.booleans()):
        try:
            values = np.asarray(values, dtype=float).reshape(rows, width)
        except (TypeError, ValueError, OverflowError):
            pass
    return values, from_repr


def _single_outcomes(rows, from_repr, to_repr, from_convention, to_convention, degrees):
    return [_attempt(list(r) if isinstance(r, np.ndarray) else r, from_repr, to_repr,
                     from_convention, to_convention, degrees) for r in rows]


@SETTINGS
@given(case=batch_case(), to_repr=st.sampled_from(REPRESENTATIONS),
       from_convention=st.sampled_from(CONVENTIONS), to_convention=st.sampled_from(CONVENTIONS),
       degrees=st.booleans())
def test_batch_of_edge_floats_agrees_with_single_rows(case, to_repr, from_convention,
                                                      to_convention, degrees):
    values, from_repr = case
    out = _attempt(values, from_repr, to_repr, from_convention, to_convention, degrees)
    if len(values) == 0:
        return  # an empty list is not a batch; an empty (0, k) array may be
    singles = _single_outcomes(values, from_repr, to_repr, from_convention, to_convention,
                               degrees)
    failed = [s for s in singles if isinstance(s, ConversionError)]
    if isinstance(out, ConversionError):
        assert failed, 'batch refused (%s) but every row converts alone' % out
        return
    _check_success(out, to_repr, to_convention, degrees, batch=True)
    assert not failed, 'batch accepted rows that fail alone: %s' % failed[0]
    proper = to_repr == 'euler' and _proper(to_convention)
    for row, single in zip(np.asarray(out).tolist(), singles, strict=True):
        q_b = convert(row, to_repr, 'quaternion', from_convention=to_convention,
                      degrees=degrees)
        q_s = convert(single, to_repr, 'quaternion', from_convention=to_convention,
                      degrees=degrees)
        if to_repr != 'rodrigues':
            assert quaternions_close(q_b, q_s, 1e-6), (row, single, proper)


mixed_item = st.one_of(any_float, st.integers(-3, 3), st.booleans(), st.just('1.0'),
                       st.builds(np.float64, finite_float))
# Numeric strings in a batch are a known, separately tested core bug (see below).
mixed_number = st.one_of(any_float, st.integers(-3, 3), st.booleans(),
                         st.builds(np.float64, finite_float), st.integers(min_value=10 ** 309))


@SETTINGS
@given(case=single_case(item=mixed_item), to_repr=st.sampled_from(REPRESENTATIONS))
def test_single_outcome_does_not_depend_on_the_first_items_type(case, to_repr):
    """
    The same numbers give the same answer whether the first one is a float or a numpy float.

    convert() takes a fast path when values[0] is a plain float; the slow path validates with
    quaternion.clean(). Both must accept and reject the same inputs.
    """
    values, from_repr = case
    if isinstance(values, np.ndarray) or len(values) == 0 or type(values[0]) is not float:
        return
    twin = [np.float64(values[0])] + list(values[1:])
    a = _attempt(list(values), from_repr, to_repr, None, None, False)
    b = _attempt(twin, from_repr, to_repr, None, None, False)
    assert isinstance(a, ConversionError) == isinstance(b, ConversionError), (values, a, b)


@SETTINGS
@given(case=batch_case(item=mixed_number), to_repr=st.sampled_from(REPRESENTATIONS))
def test_batch_of_mixed_items_agrees_with_single_rows(case, to_repr):
    """Bools, ints, numpy floats and huge ints in a batch: accepted or refused as row by row."""
    values, from_repr = case
    if len(values) == 0:
        return
    out = _attempt(values, from_repr, to_repr, None, None, False)
    singles = _single_outcomes(values, from_repr, to_repr, None, None, False)
    failed = [s for s in singles if isinstance(s, ConversionError)]
    assert isinstance(out, ConversionError) == bool(failed), (values, out, failed[:1])


@settings(max_examples=600, suppress_health_check=list(HealthCheck))
@given(from_repr=representation, to_repr=representation, from_convention=convention,
       to_convention=convention)
def test_arbitrary_names_are_accepted_only_when_listed(from_repr, to_repr, from_convention,
                                                       to_convention):
    values = [0.1, 0.2, 0.3, 0.9, 0.0, 0.0, 0.0, 0.0, 0.0]
    ok_names = from_repr in REPRESENTATIONS if isinstance(from_repr, str) else False
    ok_names = ok_names and isinstance(to_repr, str) and to_repr in REPRESENTATIONS
    ok_conv = all(c is None or (isinstance(c, str) and (c == '' or c in CONVENTIONS))
                  for c in (from_convention, to_convention))
    if ok_names:
        values = values[:COUNT[from_repr]]
        if from_repr == 'matrix':
            values = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    out = _attempt(values, from_repr, to_repr, from_convention, to_convention, False)
    if ok_names and ok_conv:
        assert not isinstance(out, ConversionError), out
        _check_success(out, to_repr, to_convention, False, batch=False)
    else:
        assert isinstance(out, ConversionError), 'accepted %r' % (
            (from_repr, to_repr, from_convention, to_convention),)


@pytest.mark.parametrize('values', [
    None, '', 'abcd', b'\x00\x01\x02\x03', [], [[]], [[[]]], (), {}, set(), [None] * 4,
    ['1', '0', '0', '0'], [[1.0, 0.0, 0.0, 0.0], [1.0, 0.0]], [[[1.0, 0.0, 0.0, 0.0]]],
    np.zeros((2, 2, 4)), np.zeros(0), np.array(['a', 'b', 'c', 'd']), np.array([1j, 0, 0, 1]),
    [1.0, 0.0, 0.0, math.nan], [1.0, 0.0, 0.0, math.inf], [0.0, 0.0, 0.0, 0.0],
    [-0.0, -0.0, -0.0, -0.0], [5e-324, 0.0, 0.0, 0.0], [1e308, 1e308, 1e308, 1e308],
    [1.0, [0.0], 0.0, 0.0], [1.0, 0.0, 0.0, 10 ** 400], iter([1.0, 0.0, 0.0, 0.0]),
], ids=repr)
@pytest.mark.parametrize('to_repr', REPRESENTATIONS)
def test_quaternion_edge_inputs(values, to_repr):
    out = _attempt(values, 'quaternion', to_repr, None, None, False)
    if not isinstance(out, ConversionError):
        _check_success(out, to_repr, None, False, isinstance(out, np.ndarray))


PROPER = [c for c in CONVENTIONS if len(c) == 4 and parse_convention(c).proper]


# Found by this suite: 0.5 * (a + c) overflowed to inf and math.cos(inf) raised ValueError.
@pytest.mark.parametrize('convention', PROPER)
def test_proper_euler_with_huge_first_and_third_angle(convention):
    out = _attempt([1e308, 0.0, 1e308], 'euler', 'quaternion', convention, None, False)
    if not isinstance(out, ConversionError):
        check_result('quaternion', out)


# Found by this suite: numpy's asarray(dtype=float) parsed numeric strings in batches.
@pytest.mark.parametrize('rows', [[['1.0', 0.0, 0.0]], [[0.0, 0.0, '1.0']],
                                  [['0', '0', '0', '1']]], ids=repr)
def test_batch_refuses_strings_like_a_single_rotation(rows):
    rep = 'quaternion' if len(rows[0]) == 4 else 'euler'
    with pytest.raises(ConversionError):
        convert(rows[0], rep, 'quaternion')
    with pytest.raises(ConversionError):
        convert(rows, rep, 'quaternion')
