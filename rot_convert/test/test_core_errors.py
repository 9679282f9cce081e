"""Bad input: every case raises ConversionError with a message naming the problem, nothing else."""

import decimal
import fractions
import itertools
import math
import warnings

from hypothesis import given, HealthCheck, settings
from hypothesis import strategies as st
import numpy as np
import pytest

import rot_convert as rc
from rot_convert import (
    CONVENTIONS,
    ConversionError,
    convert,
    from_quaternion,
    REPRESENTATIONS,
    to_quaternion,
)
from rot_convert.testing import oracles, samples
from rot_convert.testing.asserts import assert_in_range, assert_rows_match_single, same_quaternion

COUNT = samples.VALUE_COUNT
IDENTITY = samples.IDENTITY


def test_is_value_error():
    assert issubclass(ConversionError, ValueError)


@pytest.mark.parametrize('rep', REPRESENTATIONS)
@pytest.mark.parametrize('bad', [math.nan, math.inf, -math.inf])
def test_non_finite(rep, bad):
    for index in range(COUNT[rep]):
        values = list(IDENTITY[rep])
        values[index] = bad
        with pytest.raises(ConversionError, match='value %d is not finite' % index):
            convert(values, rep, 'quaternion')
        with pytest.raises(ConversionError, match='row 1 has non-finite'):
            convert([IDENTITY[rep], values], rep, 'quaternion')


@pytest.mark.parametrize('rep', REPRESENTATIONS)
def test_wrong_count(rep):
    n = COUNT[rep]
    for got in (0, 1, n - 1, n + 1):
        if got == n:
            continue
        with pytest.raises(ConversionError, match='%s expects %d values, got %d' % (rep, n, got)):
            convert([0.5] * got, rep, 'quaternion')
    with pytest.raises(ConversionError, match='expects %d values per row, got %d' % (n, n + 1)):
        convert(np.zeros((2, n + 1)), rep, 'quaternion')


def test_zero_quaternion():
    with pytest.raises(ConversionError, match='zero quaternion'):
        convert([0.0, 0.0, 0.0, 0.0], 'quaternion', 'euler')
    with pytest.raises(ConversionError, match='zero quaternion'):
        convert([-0.0, 0.0, -0.0, 0.0], 'quaternion', 'euler')
    with pytest.raises(ConversionError, match='zero quaternion.*row 1'):
        convert([[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0]], 'quaternion', 'euler')


def test_matrix_not_orthonormal():
    with pytest.raises(ConversionError, match=r'orthonormal: \|\|R\^T R - I\|\| = 5\.2 > 1e-06'):
        convert([2.0, 0, 0, 0, 2.0, 0, 0, 0, 2.0], 'matrix', 'quaternion')
    with pytest.raises(ConversionError, match='not orthonormal'):
        convert([1.0, 1e-5, 0, 0, 1.0, 0, 0, 0, 1.0], 'matrix', 'quaternion')
    # Within tolerance: accepted.
    convert([1.0, 1e-7, 0, 0, 1.0, 0, 0, 0, 1.0], 'matrix', 'quaternion')
    with pytest.raises(ConversionError, match='row 1 is not orthonormal'):
        convert([IDENTITY['matrix'], [0.0] * 9], 'matrix', 'quaternion')


def test_matrix_reflection():
    with pytest.raises(ConversionError, match='det = -1 <= 0'):
        convert([-1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0], 'matrix', 'quaternion')
    with pytest.raises(ConversionError, match='row 0 has det = -1'):
        convert([[1.0, 0, 0, 0, 1.0, 0, 0, 0, -1.0]], 'matrix', 'quaternion')


def test_rodrigues_of_half_turn():
    for q in ([1.0, 0.0, 0.0, 0.0], [0.0, 0.6, 0.8, 1e-13], [0.0, 0.0, 1.0, -1e-17]):
        with pytest.raises(ConversionError, match='180-degree rotation is not representable'):
            convert(q, 'quaternion', 'rodrigues')
    with pytest.raises(ConversionError, match='row 1: .*180-degree'):
        convert([[0.0, 0.0, 0.0, 1.0], [0.0, 1.0, 0.0, 0.0]], 'quaternion', 'rodrigues')
    with pytest.raises(ConversionError, match='180-degree'):
        convert([0.0, 0.0, math.pi], 'rotation_vector', 'rodrigues')


def test_axis_angle_zero_axis():
    with pytest.raises(ConversionError, match='zero axis'):
        convert([0.0, 0.0, 0.0, 1.0], 'axis_angle', 'quaternion')
    with pytest.raises(ConversionError, match='row 0: axis_angle has a zero axis'):
        convert([[0.0, 0.0, 0.0, 0.0]], 'axis_angle', 'quaternion')


@pytest.mark.parametrize('bad', ['quat', 'Quaternion', '', None, 3, ['euler'], b'matrix',
                                 'rotvec', '\u03b8'])
def test_unknown_representation(bad):
    with pytest.raises(ConversionError, match='unknown representation.*accepted: quaternion'):
        convert([0.0, 0.0, 0.0, 1.0], bad, 'euler')
    with pytest.raises(ConversionError, match='unknown representation'):
        convert([0.0, 0.0, 0.0, 1.0], 'quaternion', bad)
    with pytest.raises(ConversionError, match='unknown representation'):
        to_quaternion([0.0, 0.0, 0.0, 1.0], bad)
    with pytest.raises(ConversionError, match='unknown representation'):
        from_quaternion([0.0, 0.0, 0.0, 1.0], bad)


@pytest.mark.parametrize('bad', ['xYz', 'sxyzz', 'SXYZ', 'rpy ', 12, ['sxyz'], 'xxz'])
def test_unknown_convention(bad):
    with pytest.raises(ConversionError, match='unknown Euler convention.*accepted: sxyz'):
        convert([0.0, 0.0, 0.0], 'euler', 'quaternion', from_convention=bad)
    with pytest.raises(ConversionError, match='unknown Euler convention'):
        convert([0.0, 0.0, 0.0, 1.0], 'quaternion', 'euler', to_convention=bad)
    with pytest.raises(ConversionError, match='unknown Euler convention'):
        convert([0.0, 0.0, 0.0, 1.0], 'quaternion', 'matrix', to_convention=bad)


@pytest.mark.parametrize('bad', [['a', 0.0, 0.0, 1.0], [0.0, None, 0.0, 1.0], [0, 0, 1j, 1],
                                 [0.0, 0.0, 0.0, '1'], [{}, 0, 0, 1],
                                 [0.0, 0.0, 0.0, b'1']])
def test_non_numeric(bad):
    with pytest.raises(ConversionError, match='is not a real number'):
        convert(bad, 'quaternion', 'euler')


@pytest.mark.parametrize('bad', [None, 'abcd', '0.0, 0.0, 0.0, 1.0', 3.0, {'x': 1}, object(),
                                 b'\x00\x01\x02\x03', {1.0, 2.0, 3.0, 4.0}])
def test_not_a_sequence(bad):
    with pytest.raises(ConversionError, match='quaternion'):
        convert(bad, 'quaternion', 'euler')


def test_wrong_nesting():
    with pytest.raises(ConversionError, match='value 1 is not a real number'):
        convert([0.0, [0.0], 0.0, 1.0], 'quaternion', 'euler')
    with pytest.raises(ConversionError, match='shape'):
        convert(np.zeros((2, 2, 4)), 'quaternion', 'euler')
    with pytest.raises(ConversionError, match='one flat sequence|shape'):
        convert([[0.0, 0.0, 0.0, 1.0], [0.0, 1.0]], 'quaternion', 'euler')
    with pytest.raises(ConversionError, match='expects 4 values per row, got 0'):
        convert([[]], 'quaternion', 'euler')
    with pytest.raises(ConversionError, match='shape'):
        convert([[[0.0, 0.0, 0.0, 1.0]]], 'quaternion', 'euler')
    with pytest.raises(ConversionError, match='expects 9 values per row, got 3'):
        convert([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]], 'matrix', 'quaternion')
    with pytest.raises(ConversionError, match='numbers'):
        convert([['a', 'b', 'c', 'd']], 'quaternion', 'euler')
    with pytest.raises(ConversionError, match='or an .N, 4. array, got an array of shape'):
        convert(np.zeros((1, 1, 1)), 'quaternion', 'euler')
    with pytest.raises(ConversionError, match='numbers'):
        convert(np.array(['a', 'b', 'c', 'd']), 'quaternion', 'euler')


def test_bad_degrees_flag():
    with pytest.raises(ConversionError, match='degrees'):
        convert([0.0, 0.0, 0.0], 'euler', 'euler', degrees=np.array([1, 2]))


@pytest.mark.parametrize('rep', REPRESENTATIONS)
def test_huge_values_never_overflow(rep):
    # 1e308-sized inputs: finite results or a ConversionError, never inf/nan or another error.
    for big in (1e308, -1.7e308, 5e307):
        for index in range(COUNT[rep]):
            values = list(IDENTITY[rep])
            values[index] = big
            for degrees in (False, True):
                try:
                    out = convert(values, rep, 'quaternion', degrees=degrees)
                except ConversionError:
                    assert rep == 'matrix'
                    continue
                assert np.isfinite(out).all() and abs(math.hypot(*out) - 1.0) < 1e-15
                for target in REPRESENTATIONS:
                    try:
                        res = convert(values, rep, target, degrees=degrees)
                    except ConversionError as exc:
                        assert target == 'rodrigues' and '180' in str(exc)
                        continue
                    assert np.isfinite(res).all()
        batch = np.array([IDENTITY[rep], [big] * COUNT[rep]])
        try:
            out = convert(batch, rep, 'quaternion')
        except ConversionError:
            assert rep in ('matrix',)
            continue
        assert np.isfinite(out).all()
        assert np.allclose(np.linalg.norm(out, axis=1), 1.0, atol=1e-15)


@pytest.mark.parametrize('rep', REPRESENTATIONS)
def test_subnormal_and_negative_zero(rep):
    for special in (5e-324, -5e-324, 2.5e-310, -0.0):
        values = list(IDENTITY[rep])
        values[0] = special if rep != 'axis_angle' else values[0]
        values[-1] = values[-1] + special
        try:
            out = convert(values, rep, 'quaternion')
        except ConversionError as exc:
            assert 'zero' in str(exc) or 'orthonormal' in str(exc)
            continue
        assert np.isfinite(out).all()
    assert convert([5e-324, 0.0, 0.0, 0.0], 'quaternion', 'quaternion') == [1.0, 0.0, 0.0, 0.0]
    assert convert([0.0, 0.0, 0.0, 5e-324], 'quaternion', 'quaternion') == [0.0, 0.0, 0.0, 1.0]
    assert convert([1e-320, 0.0, 0.0], 'rotation_vector', 'rotation_vector')[0] == \
        pytest.approx(1e-320, rel=1e-3)


@pytest.mark.parametrize('w', [5e-324, -5e-324, 0.0, -0.0])
@pytest.mark.parametrize('xyz, unit', [
    ((0.0, -3.0, 0.5), (0.0, 3.0 / math.sqrt(9.25), -0.5 / math.sqrt(9.25))),
    ((0.0, 0.0, 2.0 * math.pi), (0.0, 0.0, 1.0)),
    ((-4.0, 3.0, 0.0), (0.8, -0.6, 0.0)),
])
def test_w_that_underflows_when_normalised_gets_the_w_zero_sign_rule(xyz, unit, w):
    """
    The result has w = 0 and its first non-zero value > 0: w / |q| rounds to 0 (|q| > 2 here).

    Both paths used to pick the sign from the input's w before dividing (found by hypothesis):
    (0, -3, 0.5, 5e-324) became (0, -0.986, 0.164, 0), which is not the canonical sign.
    """
    q = [*xyz, w]
    want = [*unit, 0.0]
    for out in (convert(q, 'quaternion', 'quaternion'),
                convert(np.array([q]), 'quaternion', 'quaternion')[0].tolist()):
        assert out == pytest.approx(want, rel=1e-15, abs=0.0), (q, out)
        assert math.copysign(1.0, out[3]) == 1.0, (q, out)  # +0.0, as canonical() gives


@pytest.mark.parametrize('rep', ['quaternion', 'rodrigues', 'rotation_vector', 'mrp'])
@pytest.mark.parametrize('t', [5e-324, 3e-320, 2.5e-310, 1e-200, 1e-160])
def test_tiny_rotation_has_a_unit_axis(rep, t):
    """
    (0, t, t) and (3t, 4t, 0) are exact; their axes are (0, 1, 1) / sqrt(2) and (0.6, 0.8, 0).

    A subnormal |xyz| keeps fewer than 53 bits (|(0, 5e-324, 5e-324)| rounds to 5e-324), so
    dividing by it gave the axis (0, 1, 1), found by hypothesis in CI.
    """
    if rep == 'rotation_vector' and t == 5e-324:
        # The quaternion's xyz is v / 2, and 5e-324 / 2 rounds (to even) to 0: the identity.
        assert convert([0.0, t, t], rep, 'axis_angle') == [1.0, 0.0, 0.0, 0.0]
        return
    w = [1.0] if rep == 'quaternion' else []
    rows = [[0.0, t, t] + w, [3 * t, 4 * t, 0.0] + w]
    axes = [[0.0, math.sqrt(0.5), math.sqrt(0.5)], [0.6, 0.8, 0.0]]
    # The angle is 2|xyz| (quaternion), 4|xyz| (MRP), |xyz| (rotation vector) or 2|xyz| (Gibbs).
    factor = {'quaternion': 2.0, 'rodrigues': 2.0, 'rotation_vector': 1.0, 'mrp': 4.0}[rep]
    norms = [math.sqrt(2.0) * t, 5.0 * t]
    batch = convert(np.array(rows), rep, 'axis_angle')
    for n, (row, axis, norm) in enumerate(zip(rows, axes, norms, strict=True)):
        for out in (convert(row, rep, 'axis_angle'), batch[n].tolist()):
            assert out[:3] == pytest.approx(axis, rel=1e-15, abs=1e-16), (row, out)
            # A few ulps: |xyz| and atan2 each round once (atan2 may be 1 ulp off on SIMD math,
            # as the perturbation mode makes it), and the angle is twice atan2. A subnormal
            # angle has steps of 5e-324, so there the tolerance is 8 of them.
            tol = max(1e-15 * factor * norm, 8 * 5e-324)
            assert abs(out[3] - factor * norm) <= tol, (row, out)


# ---------------------------------------------------------------------------------------------
# Huge values together, and batches against their rows.

@pytest.mark.parametrize('spelling', [p + s for s in ('xyz', 'zyx', 'xyx', 'zxz', 'yzy')
                                      for p in 'sr'])
@pytest.mark.parametrize('rep', REPRESENTATIONS)
def test_all_huge_values_together(rep, spelling):
    # Several huge entries at once (e.g. a = c = 1e308: a + c would overflow).
    for big in (1e308, -1.7976931348623157e308):
        for pattern in itertools.product((big, 0.5), repeat=COUNT[rep]):
            if rep == 'matrix' and 0.5 in pattern:
                continue
            values = list(pattern)
            for degrees in (False, True):
                try:
                    single = convert(values, rep, 'euler', from_convention=spelling,
                                     to_convention=spelling, degrees=degrees)
                except ConversionError:
                    with pytest.raises(ConversionError):
                        convert([values], rep, 'euler', from_convention=spelling,
                                to_convention=spelling, degrees=degrees)
                    continue
                assert all(math.isfinite(v) for v in single)
                batch = convert([values], rep, 'euler', from_convention=spelling,
                                to_convention=spelling, degrees=degrees)
                assert_rows_match_single(batch, [single], 'euler', degrees)


# Found by the hostile-input tests: numpy's asarray(dtype=float) parsed numeric strings in batches.
@pytest.mark.parametrize('rows', [[['1.0', 0.0, 0.0]], [[0.0, 0.0, '1.0']], [['0', '0', '0']],
                                  [['0', '0', '0', '1']], [[1.0, 10 ** 309, 0.0]],
                                  [[1.0, 1j, 0.0]], [[1.0, None, 0.0]],
                                  np.array([['1', '2', '3']])], ids=repr)
def test_batch_refuses_what_a_single_rotation_refuses(rows):
    rep = 'quaternion' if len(rows[0]) == 4 else 'euler'
    with pytest.raises(ConversionError):
        convert(list(rows[0]), rep, 'quaternion')
    with pytest.raises(ConversionError, match='numbers|shape'):
        convert(rows, rep, 'quaternion')


def test_batch_accepts_what_a_single_rotation_accepts():
    rows = [[0.5, True, 0], [np.float64(0.2), 1, 0.0], [0.1, np.float32(0.25), 2]]
    out = convert(rows, 'euler', 'quaternion')
    assert_rows_match_single(
        out, [convert([float(v) for v in row], 'euler', 'quaternion') for row in rows],
        'quaternion')


# ---------------------------------------------------------------------------------------------
# Hostile input (issue 7): hypothesis throws arbitrary floats (NaN, +-inf, subnormals, 1e308,
# -0.0), lengths and nesting (empty, None, strings, 3-D) and arbitrary names at convert(). Only
# ConversionError ever escapes; every success is a finite, valid, in-range rotation (the shared
# range checker, with tolerances for extreme input); a batch agrees with its rows.

ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True)
SCALARS = st.one_of(ANY_FLOAT, st.integers(min_value=-10**400, max_value=10**400), st.text(),
                    st.none(), st.booleans(), st.complex_numbers(), st.binary(max_size=4))
VALUES = st.one_of(
    SCALARS,
    st.lists(SCALARS, max_size=10),
    st.lists(ANY_FLOAT, min_size=3, max_size=9),
    st.lists(st.lists(ANY_FLOAT, min_size=3, max_size=4), max_size=3),
    st.lists(st.lists(SCALARS, max_size=4), max_size=3),
    st.tuples(ANY_FLOAT, ANY_FLOAT, ANY_FLOAT),
    st.dictionaries(st.text(max_size=3), ANY_FLOAT, max_size=3),
)
NAMES = st.one_of(st.sampled_from(REPRESENTATIONS), st.text(max_size=12), st.none(),
                  st.integers())
CONVENTION_TEXT = st.one_of(st.none(), st.sampled_from(['sxyz', 'ZYX', 'rpy', 'zxz', '']),
                            st.text(max_size=6), st.integers(), st.lists(st.text(), max_size=2))
#: Result tolerances for extreme input (subnormal and 1e308-sized values lose digits).
HOSTILE_TOLERANCES = {'unit_tol': 1e-9, 'norm_slack': 1e-12}

any_float = st.one_of(st.sampled_from(samples.EDGE_FLOATS),
                      st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True))
finite_float = st.one_of(
    st.sampled_from([v for v in samples.EDGE_FLOATS if math.isfinite(v)]),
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
    return oracles.is_proper_convention(conv)


def _check_success(out, to_repr, to_convention, degrees, batch):
    if batch:
        arr = np.asarray(out)
        assert arr.ndim == 2 and arr.shape[1] == COUNT[to_repr], arr.shape
    else:
        assert isinstance(out, list), type(out)
        assert all(type(v) is float for v in out), [type(v) for v in out]
        arr = np.asarray(out)
    proper = _proper(to_convention) if to_repr == 'euler' else False
    assert_in_range(to_repr, arr, proper=proper, degrees=degrees, **HOSTILE_TOLERANCES)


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
@given(values=st.one_of(values_any, VALUES), from_repr=st.one_of(representation, NAMES),
       to_repr=st.one_of(representation, NAMES),
       from_convention=st.one_of(convention, CONVENTION_TEXT),
       to_convention=st.one_of(convention, CONVENTION_TEXT),
       degrees=st.one_of(st.booleans(), st.none(), st.integers()))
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
    assert_in_range('quaternion', q_in, **HOSTILE_TOLERANCES)
    if to_repr != 'rodrigues':  # a huge Gibbs vector near 180 degrees loses digits
        assert same_quaternion(q_in, q_out, 1e-6), (q_in, q_out)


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
            assert same_quaternion(q_b, q_s, 1e-6), (row, single, proper)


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


PROPER = [c for c in samples.TF_SPELLINGS if samples.is_proper(c)]


# Found by this suite: 0.5 * (a + c) overflowed to inf and math.cos(inf) raised ValueError.
@pytest.mark.parametrize('convention', PROPER)
def test_proper_euler_with_huge_first_and_third_angle(convention):
    out = _attempt([1e308, 0.0, 1e308], 'euler', 'quaternion', convention, None, False)
    if not isinstance(out, ConversionError):
        assert_in_range('quaternion', out, **HOSTILE_TOLERANCES)


# ---------------------------------------------------------------------------------------------
# Issue 12: every flag validated, one acceptance rule, the contract for every public function.

BAD_FLAGS = ['false', 'true', 'False', '', 0, 1, 1.0, None, [], np.array(True), np.array([1])]


@pytest.mark.parametrize('bad', BAD_FLAGS, ids=repr)
def test_degrees_accepts_only_bools(bad):
    # 12.1: a YAML or CLI string 'false' must not flip units by its truthiness.
    calls = [
        lambda d: convert([0.0, 0.0, 90.0], 'euler', 'quaternion', degrees=d),
        lambda d: convert([[0.0, 0.0, 90.0]], 'euler', 'quaternion', degrees=d),
        lambda d: to_quaternion([0.0, 0.0, 90.0], 'euler', degrees=d),
        lambda d: from_quaternion([0.0, 0.0, 0.0, 1.0], 'euler', degrees=d),
        lambda d: rc.is_gimbal_lock([0.0, 90.0, 0.0], 'sxyz', degrees=d),
        lambda d: rc.euler_second_solution([0.0, 30.0, 0.0], 'sxyz', degrees=d),
        lambda d: rc.quaternion_angle([0, 0, 0, 1.0], [0, 0, 1.0, 1.0], degrees=d),
    ]
    for call in calls:
        with pytest.raises(ConversionError, match='degrees must be True or False, got '):
            call(bad)


@pytest.mark.parametrize('spelling', [None, 'sxyz', 'rzxz', 'ZYX', 'syzy'])
def test_fast_path_wrong_count_messages(spelling):
    # The fast path (plain floats) must give the careful path's messages, not an internal error.
    for rep, count in COUNT.items():
        for size in (count - 1, count + 1):
            for target in ('euler', 'quaternion', 'matrix'):
                with pytest.raises(ConversionError,
                                   match='^%s expects %d values, got %d$' % (rep, count, size)):
                    convert([0.5] * size, rep, target, to_convention=spelling)


def test_degrees_numpy_bools_are_bools():
    for flag in (np.True_, np.False_):
        assert convert([0.0, 0.0, 90.0], 'euler', 'quaternion', degrees=flag) == \
            convert([0.0, 0.0, 90.0], 'euler', 'quaternion', degrees=bool(flag))
        assert rc.quaternion_angle([0, 0, 0, 1.0], [0, 0, 1.0, 1.0], degrees=flag) == \
            rc.quaternion_angle([0, 0, 0, 1.0], [0, 0, 1.0, 1.0], degrees=bool(flag))


def test_issue_12_4_bools_and_objects_alike_alone_and_in_a_batch():
    # Each of these was refused alone but accepted in a batch before; now one rule decides.
    rows = [np.array([False, False, False, True]), np.array([0.0, 0.0, 0.0, 1], dtype=object),
            [np.True_, np.False_, np.False_, np.True_]]
    for row in rows:
        single = convert(row, 'quaternion', 'euler')
        batch = convert(np.stack([row, row]), 'quaternion', 'euler')
        assert isinstance(single, list) and batch.shape == (2, 3)
        assert np.allclose(batch, [single, single], atol=1e-15)


# Everything a rotation component might be: numbers of every kind and things that are not.
ELEMENTS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=64),
    st.integers(min_value=-10 ** 320, max_value=10 ** 320),
    st.booleans(),
    st.builds(np.bool_, st.booleans()),
    st.builds(np.float32, st.floats(-1e4, 1e4, width=32)),
    st.builds(np.float64, st.floats(allow_nan=True, allow_infinity=True)),
    st.builds(np.int64, st.integers(-2 ** 63, 2 ** 63 - 1)),
    st.builds(np.array, st.floats(-10.0, 10.0)),
    st.builds(fractions.Fraction, st.integers(-10, 10), st.integers(1, 10)),
    st.builds(decimal.Decimal, st.integers(-10, 10)),
    st.sampled_from(['1.0', '', 'a', b'1', None, 1j, complex(1, 0), [0.5], (), {}]),
)


@settings(max_examples=400, deadline=None)
@given(row=st.lists(ELEMENTS, min_size=3, max_size=5), rep=st.sampled_from(['euler', 'quaternion',
                                                                           'axis_angle', 'mrp']))
def test_row_accepted_alone_iff_accepted_in_a_batch(row, rep):
    # 12.4: one rule for a row alone and inside a batch (as a list of rows and as an array).
    good = list(IDENTITY[rep])

    def accepted(values):
        try:
            convert(values, rep, 'quaternion')
        except ConversionError:
            return False
        return True

    alone = accepted(row)
    assert accepted([good, row, good]) == alone
    assert accepted((tuple(good), tuple(row))) == alone
    try:
        as_array = np.array(row)
    except (ValueError, TypeError, OverflowError):
        return
    if as_array.ndim == 1:
        assert accepted(as_array) == alone
        try:
            stacked = np.array([as_array, as_array])
        except (ValueError, TypeError, OverflowError):
            return
        if stacked.ndim == 2:
            assert accepted(stacked) == alone


@pytest.mark.parametrize('tolerance', [10 ** 400, -(2 ** 2000), fractions.Fraction(10 ** 400, 3)],
                         ids=['huge int', 'huge negative int', 'huge Fraction'])
def test_is_gimbal_lock_tolerance_beyond_the_float_range(tolerance):
    # Found by the hostile-input property test: float() of a huge int raised OverflowError.
    with pytest.raises(ConversionError, match='tolerance must be a finite number'):
        rc.is_gimbal_lock([0.0, 0.0, 0.0], 'sxyz', tolerance=tolerance)


def test_issue_12_5_6_7_reproducers():
    with pytest.raises(ConversionError, match='zero quaternion'):
        from_quaternion([0, 0, 0, 0], 'euler')
    out = rc.quaternion_apply([0, 0, 1, 1], [1e308, 1e308, 0])
    assert out == pytest.approx([-1e308, 1e308, 0.0], rel=1e-15)
    r = rc.cayley_from_skew([[0, 1e308], [-1e308, 0]])
    assert np.isfinite(r).all() and np.allclose(r, -np.eye(2), atol=1e-15)
    # 3-D: the Gibbs vector g of a huge skew matrix stays the axis (R g = g).
    g = np.array([1e300, 2e300, -3e299])
    s = np.array([[0, -g[2], g[1]], [g[2], 0, -g[0]], [-g[1], g[0], 0]])
    r = rc.cayley_from_skew(s)
    assert np.allclose(r @ (g / 1e300), g / 1e300, atol=1e-14)
    assert np.allclose(r @ r.T, np.eye(3), atol=1e-15)
    with pytest.raises(ConversionError, match='float range'):
        rc.quaternion_apply([0, 0, 0.3826834323650898, 0.9238795325112867], [1.7e308, 1.7e308, 0])


def test_numpy_scalars_near_the_float_limit_never_warn():
    # 11.3: numpy scalars in the values must not make numpy print RuntimeWarnings.
    big = np.float64(1.7e308)
    cases = [('matrix', [big] + [np.float64(0.0)] * 8), ('quaternion', [big, big, 0.0, 1.0]),
             ('euler', [big, np.float64(-big), 0.5]), ('rotation_vector', [big, big, 1.0]),
             ('mrp', [big, big, 0.0]), ('rodrigues', [big, 1.0, 0.0]),
             ('axis_angle', [big, big, 1.0, big]), ('quaternion', [np.float64(np.inf), 0, 0, 1]),
             ('euler', [np.float64(np.nan), 0.0, 0.0])]
    # A plain float first and numpy scalars after it (the fast path's first check passes).
    cases += [(rep, [0.5] + values[1:]) for rep, values in cases]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')  # recorded, not raised: a caught error would hide it
        for rep, values in cases:
            for degrees in (False, True):
                try:
                    out = convert(values, rep, 'euler', degrees=degrees)
                except ConversionError:
                    continue
                assert all(type(v) is float and math.isfinite(v) for v in out)
    assert [str(w.message) for w in caught] == []


# Every public function beyond convert(), with strategies for each argument.
FINITE = st.floats(allow_nan=False, allow_infinity=False)
ANY = st.one_of(ANY_FLOAT, FINITE, st.integers(-10 ** 310, 10 ** 310), st.text(max_size=3),
                st.none(), st.booleans())
VEC = st.one_of(st.lists(ANY, max_size=5), st.lists(FINITE, min_size=3, max_size=3),
                st.lists(st.lists(FINITE, min_size=3, max_size=3), max_size=3), ANY)
QUAT = st.one_of(st.lists(FINITE, min_size=4, max_size=4), st.lists(ANY, max_size=5), ANY)
MAT = st.one_of(st.lists(FINITE, min_size=9, max_size=9),
                st.lists(st.lists(FINITE, min_size=3, max_size=3), min_size=3, max_size=3),
                st.lists(st.lists(FINITE, min_size=4, max_size=4), min_size=4, max_size=4),
                st.lists(st.lists(FINITE, min_size=2, max_size=2), min_size=2, max_size=2),
                st.lists(st.lists(ANY, max_size=3), max_size=3), ANY)
ROTATIONS = st.sampled_from([np.eye(3).tolist(), [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
                             np.diag([1.0, -1.0, -1.0]).tolist()])
TRANSFORMS = st.one_of(st.builds(lambda r, t: np.vstack([np.column_stack([r, t]), [0, 0, 0, 1]]),
                                 ROTATIONS, st.lists(FINITE, min_size=3, max_size=3)), MAT)
FLAG = st.one_of(st.booleans(), ANY)
SPELLING = st.one_of(st.sampled_from(['sxyz', 'ZYX', 'rzxz', None]), ANY)
SERIES = st.one_of(st.lists(st.lists(FINITE, min_size=3, max_size=4), max_size=4),
                   st.lists(st.lists(ANY, max_size=5), max_size=3), VEC, QUAT, ANY)
REPRESENTATION = st.one_of(st.sampled_from(REPRESENTATIONS), ANY)


def _stream(representation, convention, degrees, steps):
    """Step one ContinuityState through ``steps`` (rows or blocks); return every output value."""
    state = rc.ContinuityState(representation, convention=convention, degrees=degrees)
    outs = []
    for values in steps:
        try:
            outs.append(np.ravel(state.step(values)))
        except ConversionError:
            pass  # a refused step leaves the state as it was: the stream goes on
    return np.concatenate(outs) if outs else np.zeros(0)


# issue 22: equal quaternions with a huge t, and t whose product with the arc overflows
SLERP_ARGS = (st.one_of(QUAT, st.just([0, 0, 0, 1.0])),
              st.one_of(QUAT, st.sampled_from([[0, 0, 0, 1.0], [0, 0, 0.9, 0.1]])),
              st.one_of(ANY, st.sampled_from([1e17, 1.7e308, -1e308, 1e300])))

PUBLIC_CALLS = {
    'to_quaternion': (lambda v, r, c, d: to_quaternion(v, r, convention=c, degrees=d),
                      (VEC, st.sampled_from(REPRESENTATIONS), SPELLING, FLAG)),
    'from_quaternion': (lambda q, r, c, d: from_quaternion(q, r, convention=c, degrees=d),
                        (QUAT, st.sampled_from(REPRESENTATIONS), SPELLING, FLAG)),
    'is_gimbal_lock': (lambda v, c, d, t: rc.is_gimbal_lock(v, c, degrees=d, tolerance=t),
                       (VEC, SPELLING, FLAG, ANY)),
    'euler_second_solution': (lambda v, c, d: rc.euler_second_solution(v, c, degrees=d),
                              (VEC, SPELLING, FLAG)),
    'parse_convention': (rc.parse_convention, (SPELLING,)),
    'quaternion_multiply': (rc.quaternion_multiply, (QUAT, QUAT)),
    'quaternion_inverse': (rc.quaternion_inverse, (QUAT,)),
    'quaternion_apply': (rc.quaternion_apply, (QUAT, VEC)),
    'quaternion_slerp': (rc.quaternion_slerp, SLERP_ARGS),
    'quaternion_angle': (lambda a, b, d: rc.quaternion_angle(a, b, degrees=d), (QUAT, QUAT, FLAG)),
    'matrix_nearest_rotation': (rc.matrix_nearest_rotation, (MAT,)),
    'transform_from_rt': (rc.transform_from_rt, (MAT, VEC)),
    'transform_to_rt': (rc.transform_to_rt, (TRANSFORMS,)),
    'transform_from_pose': (rc.transform_from_pose, (VEC, QUAT)),
    'transform_to_pose': (rc.transform_to_pose, (TRANSFORMS,)),
    'transform_multiply': (rc.transform_multiply, (TRANSFORMS, TRANSFORMS)),
    'transform_inverse': (rc.transform_inverse, (TRANSFORMS,)),
    'transform_apply': (rc.transform_apply, (TRANSFORMS, VEC)),
    'cayley_from_skew': (rc.cayley_from_skew, (MAT,)),
    'cayley_to_skew': (rc.cayley_to_skew, (st.one_of(ROTATIONS, MAT),)),
    'continuous': (lambda v, r, c, d, p: rc.continuous(v, r, convention=c, degrees=d, previous=p),
                   (SERIES, REPRESENTATION, SPELLING, FLAG, st.one_of(st.none(), VEC, QUAT))),
    'ContinuityState': (_stream, (REPRESENTATION, SPELLING, FLAG,
                                  st.lists(st.one_of(SERIES, VEC, QUAT, st.lists(
                                      FINITE, min_size=3, max_size=4)), max_size=4))),
}


def _finite(out):
    if isinstance(out, (bool, rc.Convention)):
        return True
    if isinstance(out, tuple) and len(out) == 2 and not isinstance(out[0], float):
        return all(_finite(part) for part in out)
    return bool(np.isfinite(np.asarray(out, dtype=float)).all())


def test_hostile_inputs_cover_every_public_function():
    callables = {name for name in rc.__all__ if callable(getattr(rc, name))}
    assert callables - {'convert', 'Convention', 'ConversionError'} == set(PUBLIC_CALLS)


@pytest.mark.parametrize('name', sorted(PUBLIC_CALLS))
def test_hostile_inputs_every_public_function(name):
    # 12.5-7: only ConversionError, and every result finite, for every public function.
    call, strategies = PUBLIC_CALLS[name]

    @settings(max_examples=150, deadline=None, derandomize=True)
    @given(st.tuples(*strategies))
    def check(args):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter('always')
            try:
                out = call(*args)
            except ConversionError:
                out = None
        assert [str(w.message) for w in caught] == [], (name, args)
        assert out is None or _finite(out), (name, args, out)

    check()
