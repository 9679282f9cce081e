"""Property tests (hypothesis) over all 24 conventions and all representation pairs."""

import itertools
import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from rot_convert import (
    CONVENTIONS,
    ConversionError,
    convert,
    REPRESENTATIONS,
    to_quaternion,
)
from rot_convert.testing import oracles
from rot_convert.testing.asserts import assert_in_range, assert_rows_match_single

UNIT = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False)
QUATS = st.tuples(UNIT, UNIT, UNIT, UNIT).filter(lambda q: math.hypot(*q) > 1e-3)
ANGLE = st.floats(min_value=-4 * math.pi, max_value=4 * math.pi, allow_nan=False)
SPELLINGS = st.sampled_from(CONVENTIONS)
PAIRS = list(itertools.product(REPRESENTATIONS, REPRESENTATIONS))


def values_for(rep, q, conv, degrees):
    # Input values produced by convert itself from a quaternion; the check below is against
    # scipy's matrix of that quaternion, so any inconsistency between legs shows.
    return convert(list(q), 'quaternion', rep, to_convention=conv, degrees=degrees)


@pytest.mark.parametrize('rep_from,rep_to', PAIRS)
@settings(max_examples=25)
@given(q=QUATS, cin=SPELLINGS, cout=SPELLINGS, degrees=st.booleans())
def test_any_pair_preserves_the_rotation(rep_from, rep_to, q, cin, cout, degrees):
    try:
        values = values_for(rep_from, q, cin, degrees)
    except ConversionError:  # rodrigues of a half turn
        assert rep_from == 'rodrigues'
        return
    try:
        out = convert(values, rep_from, rep_to, from_convention=cin, to_convention=cout,
                      degrees=degrees)
    except ConversionError:
        assert rep_to == 'rodrigues'
        return
    m = np.reshape(convert(out, rep_to, 'matrix', from_convention=cout, degrees=degrees), (3, 3))
    assert np.linalg.norm(m - oracles.matrix_of('quaternion', q)) <= 1e-12
    assert all(type(v) is float and math.isfinite(v) for v in out)


@settings(max_examples=300)
@given(a=ANGLE, b=ANGLE, c=ANGLE, spelling=SPELLINGS, degrees=st.booleans())
def test_euler_round_trip_every_convention(a, b, c, spelling, degrees):
    angles = [math.degrees(v) for v in (a, b, c)] if degrees else [a, b, c]
    q = to_quaternion(angles, 'euler', convention=spelling, degrees=degrees)
    back = convert(list(q), 'quaternion', 'euler', to_convention=spelling, degrees=degrees)
    truth = oracles.euler_matrix(angles, spelling, degrees)
    got = oracles.euler_matrix(back, spelling, degrees)
    assert np.linalg.norm(got - truth) <= 1e-12
    assert_in_range('euler', back, spelling, degrees)
    again = convert(back, 'euler', 'euler', from_convention=spelling, to_convention=spelling,
                    degrees=degrees)
    assert np.allclose(again, back, rtol=0, atol=1e-12 * (57.3 if degrees else 1.0)) or \
        np.linalg.norm(oracles.euler_matrix(again, spelling, degrees) - truth) <= 1e-12


@settings(max_examples=100)
@given(qs=st.lists(QUATS, min_size=1, max_size=6), rep=st.sampled_from(REPRESENTATIONS),
       spelling=SPELLINGS, degrees=st.booleans())
def test_batch_equals_row_by_row(qs, rep, spelling, degrees):
    batch = convert(np.array(qs), 'quaternion', rep, to_convention=spelling, degrees=degrees) \
        if rep != 'rodrigues' or all(abs(q[3]) / math.hypot(*q) >= 1e-12 for q in qs) else None
    if batch is None:
        return
    rows = [convert(list(q), 'quaternion', rep, to_convention=spelling, degrees=degrees)
            for q in qs]
    assert_rows_match_single(batch, rows, rep, degrees)
    back = convert(batch, rep, 'quaternion', from_convention=spelling, degrees=degrees)
    rows_back = [convert(r, rep, 'quaternion', from_convention=spelling, degrees=degrees)
                 for r in batch.tolist()]
    assert_rows_match_single(back, rows_back, 'quaternion')


@settings(max_examples=200)
@given(q=QUATS)
def test_quaternion_output_is_canonical_unit(q):
    out = convert(list(q), 'quaternion', 'quaternion')
    assert_in_range('quaternion', out, unit_tol=4.5e-16)  # unit, canonical sign
    assert np.allclose(oracles.matrix_of('quaternion', out), oracles.matrix_of('quaternion', q),
                       atol=1e-15)
