"""Bad input: every case raises ConversionError with a message naming the problem, nothing else."""

import decimal
import fractions
import itertools
import math
import warnings

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

import rot_convert as rc
from rot_convert import (
    REPRESENTATIONS,
    ConversionError,
    convert,
    from_quaternion,
    to_quaternion,
)

COUNT = {'quaternion': 4, 'matrix': 9, 'euler': 3, 'rodrigues': 3, 'rotation_vector': 3,
         'mrp': 3, 'axis_angle': 4}
IDENTITY = {'quaternion': [0.0, 0.0, 0.0, 1.0], 'matrix': [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0],
            'euler': [0.0, 0.0, 0.0], 'rodrigues': [0.0, 0.0, 0.0],
            'rotation_vector': [0.0, 0.0, 0.0], 'mrp': [0.0, 0.0, 0.0],
            'axis_angle': [1.0, 0.0, 0.0, 0.0]}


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


# ---------------------------------------------------------------------------------------------
# Hostile inputs: only ConversionError (or a finite result) ever comes out.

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


@settings(max_examples=400)
@given(values=VALUES, from_repr=NAMES, to_repr=NAMES, cin=CONVENTION_TEXT, cout=CONVENTION_TEXT,
       degrees=st.one_of(st.booleans(), st.none(), st.integers()))
def test_hostile_inputs_only_raise_conversion_error(values, from_repr, to_repr, cin, cout,
                                                    degrees):
    try:
        out = convert(values, from_repr, to_repr, from_convention=cin, to_convention=cout,
                      degrees=degrees)
    except ConversionError:
        return
    assert np.isfinite(np.asarray(out, dtype=float)).all()


@settings(max_examples=300)
@given(rep=st.sampled_from(REPRESENTATIONS),
       values=st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=3, max_size=9),
       degrees=st.booleans())
def test_hostile_floats_all_pairs(rep, values, degrees):
    for target in REPRESENTATIONS:
        try:
            out = convert(values, rep, target, degrees=degrees, to_convention='rzxz')
        except ConversionError:
            continue
        assert len(values) == COUNT[rep]
        assert all(type(v) is float and math.isfinite(v) for v in out)


@settings(max_examples=150)
@given(rep=st.sampled_from(REPRESENTATIONS),
       rows=st.lists(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=3,
                              max_size=9), min_size=1, max_size=4))
def test_hostile_batches(rep, rows):
    try:
        out = convert(rows, rep, 'euler', to_convention='ZYX')
    except ConversionError:
        return
    assert out.shape == (len(rows), 3) and np.isfinite(out).all()


def _rows_close(batch, single, half=None):
    """Batch vs single within 4 ulp of each row's largest component (issue 11's contract)."""
    batch, single = np.atleast_2d(batch), np.atleast_2d(np.asarray(single, dtype=float))
    diff = np.abs(batch - single)
    if half is not None:  # +-pi (or +-180) wrap is the same angle
        diff = np.minimum(diff, np.abs(diff - 2 * half))
    scale = np.maximum(1.0, np.abs(single).max(axis=1, keepdims=True))
    return bool(np.all(diff <= 4 * np.spacing(scale)))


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
                assert _rows_close(batch, single, 180.0 if degrees else math.pi)


@pytest.mark.parametrize('rows', [[['1.0', 0.0, 0.0]], [[0.0, 0.0, '1.0']], [['0', '0', '0']],
                                  [[1.0, 10 ** 309, 0.0]], [[1.0, 1j, 0.0]],
                                  [[1.0, None, 0.0]], np.array([['1', '2', '3']])], ids=repr)
def test_batch_refuses_what_a_single_rotation_refuses(rows):
    with pytest.raises(ConversionError):
        convert(list(rows[0]), 'euler', 'quaternion')
    with pytest.raises(ConversionError, match='numbers|shape'):
        convert(rows, 'euler', 'quaternion')


def test_batch_accepts_what_a_single_rotation_accepts():
    rows = [[0.5, True, 0], [np.float64(0.2), 1, 0.0], [0.1, np.float32(0.25), 2]]
    out = convert(rows, 'euler', 'quaternion')
    for row, got in zip(rows, out, strict=True):
        assert np.array_equal(got, convert([float(v) for v in row], 'euler', 'quaternion'))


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
    'quaternion_slerp': (rc.quaternion_slerp, (QUAT, QUAT, ANY)),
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
