"""
Assertions shared by the tests: same rotation, valid result, and the batch-versus-single bound.

Each ``assert_*`` raises AssertionError with a message naming the row and what is wrong. Results
are compared with oracles from :mod:`rot_convert.testing.oracles`, never with rot_convert itself.
Only numpy is imported here; scipy is loaded by the oracle functions when first used.

The numeric contract between the two paths of ``convert()``: row i of a batch and row i converted
alone agree within :data:`ROWS_MATCH_ULP` ulp of max(the row's largest |component|, unit), where
the unit is pi for angles in radians (Euler angles, a rotation vector, the axis-angle angle), 180
when degrees are asked for, and 1 for unitless values (quaternion, matrix, Gibbs vector, MRP,
the axis). It holds for every finite input, near gimbal lock too, with no dependence on
conditioning: both paths evaluate the same expressions in the same order (the normalisation
too: sqrt of the ordered sum of squares, never ``hypot``), and the only functions whose results
may differ between them, numpy's ``arctan2`` and ``arctan`` (numpy's own SIMD code on AVX-512
CPUs, one ulp off libm on a few percent of arguments), act on the last step only, where an ulp of
an angle stays an ulp. Where numpy uses libm (CPUs without AVX-512), the paths agree bit for bit.
"""

import math

import numpy as np

from rot_convert.testing import oracles
from rot_convert.testing.samples import angle_groups, is_proper, VALUE_COUNT

#: Bound of the batch-versus-single contract, in ulp of the row's largest component.
ROWS_MATCH_ULP = 4
#: Default tolerance of unit norms (quaternion, axis) in results of ordinary input.
UNIT_TOL = 4e-16
#: Default relative slack on the closed norm bounds (rotation vector <= pi, MRP <= 1).
NORM_SLACK = 4e-16


def _rows(values, width=None):
    arr = np.asarray(values, dtype=float)
    if arr.ndim == 1:
        arr = arr.reshape(1, -1)
    if width is not None:
        assert arr.shape[1] == width, 'expected %d values per row, got %d' % (width, arr.shape[1])
    return arr


def canonical(q):
    """
    Return quaternion(s) x, y, z, w with the canonical sign.

    Canonical: w > 0, or w = 0 and the first non-zero component positive. Accepts one quaternion
    or (N, 4) rows; returns float arrays (no negative zeros).
    """
    arr = np.array(q, dtype=float)
    rows = arr.reshape(-1, 4)
    for row in rows:
        lead = row[3] if row[3] != 0.0 else next((v for v in row[:3] if v != 0.0), 0.0)
        if lead < 0.0:
            row *= -1.0
    return rows.reshape(arr.shape) + 0.0  # + 0.0 turns -0.0 into 0.0


def quaternion_distance(p, q):
    """Return min(|p - q|, |p + q|) (max norm): 0 for q and -q, the same rotation."""
    p, q = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    return float(min(np.abs(p - q).max(), np.abs(p + q).max()))


def same_quaternion(p, q, tol=1e-9):
    """Return whether quaternions p and q are one rotation (q or -q) to `tol` per component."""
    return quaternion_distance(p, q) <= tol


def rotation_error(rep, values, truth, convention=None, degrees=False):
    """
    Return the Frobenius norm of (matrix of `values`) - `truth`, per row.

    `truth` is a 3x3 matrix, (N, 3, 3) matrices or a scipy Rotation; the matrix of `values` comes
    from the oracle. Returns a float for one row, an (N,) array for rows.
    """
    if hasattr(truth, 'as_matrix'):
        truth = truth.as_matrix()
    got = oracles.matrix_of(rep, values, convention, degrees)
    err = np.linalg.norm(np.reshape(got - truth, (-1, 9)), axis=1)
    return float(err[0]) if np.ndim(values) == 1 else err


def assert_same_rotation(rep, values, truth, convention=None, degrees=False, tol=1e-12):
    """Assert `values` (one row or rows) describe the rotation(s) `truth` to `tol` (Frobenius)."""
    err = np.atleast_1d(rotation_error(rep, values, truth, convention, degrees))
    worst = int(np.argmax(err))
    assert err[worst] <= tol, '%s row %d: matrix error %.3g > %.3g; values %r' % (
        rep, worst, err[worst], tol, _rows(values)[worst].tolist())


def assert_in_range(rep, values, convention=None, degrees=False, *, proper=None,
                    unit_tol=UNIT_TOL, norm_slack=NORM_SLACK):
    """
    Assert `values` (one row or rows) are a finite, valid, in-range result of `rep`.

    Ranges (docs/core.md): quaternion unit with the canonical sign; matrix orthonormal with
    det +1 (to 8 * unit_tol); Euler a, c in (-half, half], b in [0, half] (proper) or
    [-half/2, half/2] (Tait-Bryan), half = pi or 180; rotation vector norm <= half; MRP norm
    <= 1; axis-angle unit axis and angle in [0, half]. `proper` overrides the convention's.
    """
    rows = _rows(values, VALUE_COUNT[rep])
    half = 180.0 if degrees else math.pi
    for n, row in enumerate(rows):
        where = '%s row %d %r' % (rep, n, row.tolist())
        assert np.isfinite(row).all(), '%s: not finite' % where
        if rep == 'quaternion':
            norm = math.sqrt(float(row @ row))
            assert abs(norm - 1.0) <= unit_tol, '%s: norm %r is not 1' % (where, norm)
            assert np.array_equal(canonical(row), row), '%s: not the canonical sign' % where
        elif rep == 'matrix':
            m = row.reshape(3, 3)
            err = np.abs(m @ m.T - np.eye(3)).max()
            assert err <= 8 * unit_tol, '%s: not orthonormal (%.3g)' % (where, err)
            det = np.linalg.det(m)
            assert abs(det - 1.0) <= 8 * unit_tol, '%s: det %r' % (where, det)
        elif rep == 'euler':
            a, b, c = row
            is_prop = is_proper(oracles.tf_spelling(convention)) if proper is None else proper
            assert -half < a <= half, '%s: first angle out of (-%g, %g]' % (where, half, half)
            assert -half < c <= half, '%s: third angle out of (-%g, %g]' % (where, half, half)
            low, high = (0.0, half) if is_prop else (-half / 2, half / 2)
            assert low <= b <= high, '%s: middle angle out of [%g, %g]' % (where, low, high)
        elif rep == 'rotation_vector':
            norm = math.hypot(*row)
            assert norm <= half * (1 + norm_slack), '%s: norm %r > %g' % (where, norm, half)
        elif rep == 'mrp':
            norm = math.hypot(*row)
            assert norm <= 1.0 + norm_slack, '%s: norm %r > 1' % (where, norm)
        elif rep == 'axis_angle':
            norm = math.hypot(*row[:3])
            assert abs(norm - 1.0) <= unit_tol, '%s: axis norm %r is not 1' % (where, norm)
            assert 0.0 <= row[3] <= half, '%s: angle out of [0, %g]' % (where, half)


def rows_mismatch_ulp(batch, rows, rep, degrees=False):
    """
    Return, per row, max |batch - single| in ulp of the row's largest component.

    The measure is the module docstring's.
    Euler first and third angles are compared modulo a full turn (-pi and pi are one angle).
    """
    batch = _rows(batch, VALUE_COUNT[rep])
    rows = _rows(rows, VALUE_COUNT[rep])
    assert batch.shape == rows.shape, 'batch %s vs rows %s' % (batch.shape, rows.shape)
    diff = np.abs(batch - rows)
    if rep == 'euler':
        turn = 360.0 if degrees else 2 * math.pi
        diff[:, 0::2] = np.minimum(diff[:, 0::2], np.abs(diff[:, 0::2] - turn))
    ratio = np.zeros(len(rows))
    for start, stop, angular in angle_groups(rep):
        unit = (180.0 if degrees else math.pi) if angular else 1.0
        scale = np.maximum(np.abs(rows[:, start:stop]).max(axis=1, initial=0.0), unit)
        ratio = np.maximum(ratio, diff[:, start:stop].max(axis=1, initial=0.0)
                           / np.spacing(scale))
    return ratio


def assert_rows_match_single(batch, rows, rep, degrees=False, bound=ROWS_MATCH_ULP):
    """
    Assert each batch row agrees with the same row converted alone, within `bound` ulp.

    `batch` is convert()'s (N, m) result, `rows` the N single-rotation results (lists), `rep` the
    output representation. This is the whole batch-versus-single contract; see the module
    docstring for the measure.
    """
    batch_arr, rows_arr = _rows(batch), _rows(rows)
    assert np.isfinite(batch_arr).all() and np.isfinite(rows_arr).all(), 'non-finite results'
    ratio = rows_mismatch_ulp(batch_arr, rows_arr, rep, degrees)
    if ratio.size == 0:
        return
    worst = int(np.argmax(ratio))
    assert ratio[worst] <= bound, (
        '%s row %d: batch %r and single %r differ by %.3g ulp of the row > %d'
        % (rep, worst, batch_arr[worst].tolist(), rows_arr[worst].tolist(), ratio[worst],
           bound))
