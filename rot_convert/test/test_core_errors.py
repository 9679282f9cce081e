"""Bad input: every case raises ConversionError with a message naming the problem, nothing else."""

import itertools
import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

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
