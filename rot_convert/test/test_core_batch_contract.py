"""
The batch-versus-single contract over 1e6 rows: every pair, both units, near-lock rows included.

Row i of ``convert(batch, ...)`` and ``convert(row_i, ...)`` agree within ROWS_MATCH_ULP ulp of
max(the row's largest |component|, unit) (rot_convert.testing.asserts). Run also with
``ROT_CONVERT_TEST_VMATH=perturb``, where the array path's arctan2 and arctan are one ulp off on
10 % of their results (rot_convert.testing.vmath). 49 pairs x 2 units x ROWS rows = 1e6 rows
per run; a quaternion is the source of every input, so inputs of every kind are exercised: random
rotations of random norm, the hard set (half turns, tiny angles, axes), rotations near and at
gimbal lock of both the input and the output convention, and Euler inputs beyond pi.
"""

import itertools
import math

import numpy as np
import pytest

from rot_convert import convert, REPRESENTATIONS
from rot_convert.testing import samples
from rot_convert.testing.asserts import assert_rows_match_single
from rot_convert.testing.samples import TF_SPELLINGS

PAIRS = list(itertools.product(REPRESENTATIONS, REPRESENTATIONS))
#: Rows per pair and unit before the half turns are dropped for rodrigues (>= 1e6 in all).
ROWS = 10600
assert len(PAIRS) * 2 * ROWS >= 1_035_000


def _quaternions(seed, cin, cout):
    """Return ROWS quaternions: a third near or at the lock of cin or cout, the rest mixed."""
    rng = np.random.default_rng(seed)
    parts = [samples.hard_quaternions(), samples.near_half_turn_quaternions(20, seed=seed)]
    for spelling in (cin, cout):
        distances = samples.LOCK_DISTANCES + tuple(k * 1e-16 for k in range(1, 40)) + (0.0,)
        angles, _ = samples.near_lock_euler(spelling, distances, per_distance=22, seed=rng)
        parts.append(convert(angles, 'euler', 'quaternion', from_convention=spelling))
    rest = ROWS - sum(len(p) for p in parts)
    parts.append(samples.random_quaternions(rest, rng))
    q = np.vstack(parts)[:ROWS]
    return q * rng.uniform(0.25, 4.0, (len(q), 1))  # any norm


@pytest.mark.parametrize('degrees', [False, True])
@pytest.mark.parametrize('rep_from,rep_to', PAIRS)
def test_batch_matches_single_rows(rep_from, rep_to, degrees):
    index = PAIRS.index((rep_from, rep_to))
    cin = TF_SPELLINGS[index % 24]
    cout = TF_SPELLINGS[(7 * index + 5) % 24]
    q = _quaternions(index + 100 * degrees, cin, cout)
    if rep_from == 'rodrigues':  # no Gibbs vector of a half turn
        q = q[np.abs(q[:, 3]) >= 1e-12 * np.linalg.norm(q, axis=1)]
    values = convert(q, 'quaternion', rep_from, to_convention=cin, degrees=degrees)
    if rep_from == 'euler':  # angles beyond pi too: whole turns added, exactly
        turn = 360.0 if degrees else 2 * math.pi
        values = values + turn * np.random.default_rng(index).integers(-3, 4, values.shape)
    if rep_from == 'quaternion':
        values = q
    if rep_to == 'rodrigues':
        w = np.abs(convert(values, rep_from, 'quaternion', from_convention=cin,
                           degrees=degrees)[:, 3])
        values = values[w >= 1e-11]
    batch = convert(values, rep_from, rep_to, from_convention=cin, to_convention=cout,
                    degrees=degrees)
    singles = [convert(row, rep_from, rep_to, from_convention=cin, to_convention=cout,
                       degrees=degrees) for row in values.tolist()]
    assert len(singles) > 0.75 * ROWS
    assert_rows_match_single(batch, singles, rep_to, degrees)
    TOTAL.append(len(singles))


TOTAL = []


def test_at_least_a_million_rows():
    # Counted over the runs above (pytest runs this file in order: it is last).
    assert sum(TOTAL) >= 1_000_000 or len(TOTAL) < 2 * len(PAIRS)


@pytest.mark.parametrize('degrees', [False, True])
def test_issue_22_near_lock_row(degrees):
    # 42 ulp apart on a CPU without AVX-512 before issue 22 (the normalisation differed).
    q = [-42.58387876541031, -9.283101082885933, -9.549351099912393, 42.85812956463646]
    for spelling in TF_SPELLINGS:
        batch = convert(np.array([q]), 'quaternion', 'euler', to_convention=spelling,
                        degrees=degrees)
        single = convert(q, 'quaternion', 'euler', to_convention=spelling, degrees=degrees)
        assert_rows_match_single(batch, [single], 'euler', degrees)


@pytest.mark.parametrize('degrees', [False, True])
def test_exact_locks_next_to_rows_of_extreme_norm(degrees):
    # A row whose squares overflow or underflow (redone on the careful route) made the lock
    # test of its whole chunk NaN, so the exact-lock rows beside it were not snapped.
    extreme = np.array([[1e-200, 0.0, 0.0, 1e-201], [1e200, 3e199, 0.0, -1e199]])
    for spelling in TF_SPELLINGS:
        angles, _ = samples.near_lock_euler(spelling, (0.0, 1e-16), per_distance=20, seed=5)
        q = np.vstack([convert(angles, 'euler', 'quaternion', from_convention=spelling),
                       extreme])
        batch = convert(q, 'quaternion', 'euler', to_convention=spelling, degrees=degrees)
        singles = [convert(row, 'quaternion', 'euler', to_convention=spelling,
                           degrees=degrees) for row in q.tolist()]
        assert_rows_match_single(batch, singles, 'euler', degrees)
