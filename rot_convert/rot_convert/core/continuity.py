"""
Continuous values over time: no jumps at +-180 degrees, no quaternion sign flips, smooth locks.

:func:`continuous` takes an (N, k) time series in one representation and returns an (N, k)
array in which row i is the *same rotation* as input row i, chosen among all its equivalent
values to be nearest (Euclidean distance of the rows) the previous output row, or ``previous``
for the first row. :class:`ContinuityState` keeps that one row between calls, for streams; one
row at a time takes a pure-:mod:`math` path with the same candidates and choices (microseconds
per row).

Equivalent values per representation (turn = 2 pi, or 360 with ``degrees=True``):

- ``quaternion``: q and -q. Output rows are unit quaternions with dot(q_i, q_(i-1)) >= 0; the
  first row is canonical (w >= 0) unless ``previous`` is given.
- ``euler``: both Euler solutions, (a, b, c) and (a + pi, pi - b, c + pi) for Tait-Bryan or
  (a + pi, -b, c + pi) for proper Euler, each angle plus any multiple of a turn. The middle angle
  may leave its principal range (pitch continuing past 90 degrees) and the first and third grow
  without bound (ten turns of yaw give 3600 degrees).
- ``rotation_vector``: (theta + k turn) n for every integer k, n = v / |v|; a spin past 180
  degrees keeps going, and a zero vector becomes the nearest multiple of a turn along the
  previous output's direction.
- ``mrp``: p or its shadow -p / |p|^2 (p = 0 has no shadow).
- ``axis_angle``: (n, theta) or (-n, -theta), the angle plus any multiple of a turn. Output axes
  are unit vectors. An identity row (angle a multiple of a turn) keeps the previous output's
  axis; the first row keeps its own (no look-ahead, so that a stream and one array agree).
- ``matrix`` and ``rodrigues`` are unique for a rotation: validated and returned as they are.

For quaternions, Euler angles (away from exact locks) and axis-angles the equivalences are
isometries, so no output step is larger than the input's raw step. For rotation vectors and MRPs
they are not: the output is still the nearest candidate, but a step can exceed the raw one (an
MRP spin must come back from the shadow near infinity to p = 0 at each full turn).

Outputs grow without bound, up to 2^40 (about 1.1e12, where floats are 2.4e-4 apart): beyond
that a row cannot be continued (ConversionError; start afresh).

Without ``previous``, the first row is returned as given (normalised for quaternions and axes).
Units are those of the input (``degrees`` as in :func:`rot_convert.convert`); the distance that
picks the nearest axis-angle is measured with the angle in radians, so the choice does not depend
on the unit.

**Vectorised: how the choice is made in one pass.** The choice for row i depends on the output of
row i-1, but in most representations only through a *discrete state*: which of two candidates was
chosen (Euler solution, MRP or its shadow, axis sign). With all candidates computed vectorised, the
distances between every candidate of row i-1 and of row i (2 x 2 per row, with the periodic
components wrapped into half a turn; only 2 where the second candidate is an isometric image of the
first, as for Euler angles and axis-angles) say which candidate each previous choice leads to. That
map {0, 1} -> {0, 1} is a constant, the identity or a swap; the chosen index then follows from the
last constant map before row i and the parity of swaps since (``cumsum`` and
``maximum.accumulate``). Multiples of a turn are unwrapped with a ``cumsum`` of the wrapped steps,
and each output is then written as its candidate plus an integer number of turns, so rounding does
not accumulate. That guess measures steps between raw candidates, while the definition measures
from the previous *output* (candidate plus turns), whose rounding can differ at a near tie; so
Euler and axis-angle outputs are then checked against the definition for all rows in one vectorised
pass, with the one-row path's operations in the same order, and re-guessed from the first row that
differs (one more pass per such row; smooth data needs only the check). The array path and
:meth:`ContinuityState.step` of one row therefore choose the same candidates. Quaternion signs are
the cumulative product of sign(dot) of consecutive rows. Rotation vectors solve t_i = theta_i +
turn round((c_i t_(i-1) - theta_i) / turn), c_i = n_i . n_(i-1): this is solved exactly as a linear
recurrence when c_i = +-1 (a fixed axis); for turning axes the guess is checked row by row in one
vectorised pass and re-solved from the first row it got wrong (one pass for smooth data; unrelated
random rows need more, and after 64 a plain loop finishes).

**At an exact lock** (the Euler middle angle within :data:`EXACT_LOCK_TOLERANCE` = 1e-14 rad of
a lock, tested as |cos b| for Tait-Bryan and |sin b| for proper Euler) the rotation fixes only
a + s c, with s = eps sign(sin b) for Tait-Bryan (eps the sign of the convention's intrinsic axis
permutation) and s = sign(cos b) for proper Euler, so its values form a one-parameter family. The
output is the point of that family nearest the previous output (its orthogonal projection; the
middle angle is the input's, unwrapped). Exact-lock rows are the only rows handled one at a time
(one short Python step each, measured below); rows near but not at the lock are ordinary rows
with two solutions. After a lock row has moved along its family, the next output step may exceed
the input's raw step (the family is not an isometric copy of the input).

**At 180 degrees** nothing is special: a quaternion with w = 0 takes the sign nearest the
previous row, yaw continues to 181 degrees and beyond, a rotation vector's norm grows past pi
and an MRP of norm 1 takes p or -p, whichever is nearer. A step of exactly half a turn between
two samples is ambiguous (both neighbours are equally near): equal distances keep the input's
own candidate (its Euler solution, axis sign, p), and an angle step of exactly half a turn is
taken forwards, +half a turn (the number of turns is the nearest integer with halves rounded
down, ceil(x - 1/2), which unlike round-half-to-even does not depend on the turns already made).

"""

import math

import numpy as np

# The public core API, looked up when called (this module is imported by the package itself).
import rot_convert.core as core
from rot_convert.core import representations
from rot_convert.core.quaternion import canonical

#: Radians from an Euler lock within which a row is treated as exactly at the lock.
EXACT_LOCK_TOLERANCE = 1e-14

# Input angles (or rotation-vector norms) beyond this, in the input's unit, are first reduced to
# their canonical values: adding half a turn to them would lose digits.
_REDUCE_ABOVE = 65536.0
_MAX_PASSES = 64
# Outputs (angles, rotation-vector components) must stay below this: beyond it the spacing of
# floats exceeds 2.4e-4 (rad or degrees), and the values no longer resolve the rotation well.
_LARGEST = 2.0 ** 40
_LOCK_OFF = math.sin(EXACT_LOCK_TOLERANCE)
_CHUNK = 8192  # rows per chunk of the distance passes (temporaries stay in the CPU cache)
_IDENTITY = [0.0, 0.0, 0.0, 1.0]


def _record(representation):
    """Return the registry record; ConversionError for an unknown or non-continuable one."""
    record = representations.get(representation)
    if record.continuity is None:
        raise core.ConversionError(
            'continuous: representation %r has no continuity kind (its record in '
            'rot_convert.core.representations sets continuity=None; one of %s is needed)'
            % (record.name, ', '.join(representations.CONTINUITY_KINDS)))
    return record


def _nearest(y):
    """Return the integer nearest ``y`` (as floats), halves rounded down: ceil(y - 1/2)."""
    return np.ceil(y - 0.5)


def _wrap(x, turn):
    """Return x minus the nearest multiple of ``turn``: in (-turn / 2, turn / 2]."""
    return x - turn * _nearest(x / turn)


def _distance(prev, cur, periodic, turn, weight):
    """
    Return a distance of each row of ``cur`` from the same row of ``prev``, for comparisons.

    ``periodic`` (a slice) selects the components taken modulo ``turn``, and ``weight`` scales
    them: then the squared distance is returned. With ``periodic`` None (MRPs, whose shadows are
    unbounded) the plain distance is returned, by :func:`_norms` where the squares overflow;
    :func:`_row_distance` does the same operations for one row.
    """
    diff = cur - prev
    if periodic is not None:
        part = diff[:, periodic]  # a view: wrapped in place
        part -= turn * _nearest(part / turn)
        if weight != 1.0:
            part *= weight
        return np.einsum('ij,ij->i', diff, diff)
    with np.errstate(over='ignore'):
        squared = np.einsum('ij,ij->i', diff, diff)
    distance = np.sqrt(squared)
    over = np.isinf(squared)
    if over.any():
        distance[over] = _norms(diff[over])
    return distance


def _row_distance(dx, dy, dz):
    """Return the distance of one 3-vector difference, as :func:`_distance` does for MRPs."""
    squared = dx * dx + dy * dy + dz * dz
    return math.sqrt(squared) if squared < math.inf else _norm1(dx, dy, dz)


def _choose_state(cand0, cand1, start, periodic, turn, weight, mirror):
    """
    Return the index (0 or 1) of the candidate chosen in each row, nearest the previous choice.

    ``cand0`` and ``cand1`` are (N, k); ``start`` a (k,) row or None (then row 0 takes
    candidate 0). Ties keep candidate 0. ``mirror``: cand1 is an isometric image of cand0 (the
    second Euler solution, the negated axis-angle), so the distances from candidate 1 equal
    those from candidate 0 with the roles swapped and are not computed again.
    """
    count = len(cand0)
    if start is None:
        first = 0
    else:
        start = start[None, :]
        first = int(_distance(start, cand1[:1], periodic, turn, weight)[0]
                    < _distance(start, cand0[:1], periodic, turn, weight)[0])
    if count == 1:
        return np.array([first])
    # The candidate chosen in row i + 1 after candidate 0 (after0) or 1 (after1) in row i,
    # computed in chunks that keep the temporaries in the CPU cache.
    after0 = np.empty(count - 1, dtype=bool)
    after1 = np.empty(count - 1, dtype=bool)
    for begin in range(0, count - 1, _CHUNK):
        end = min(begin + _CHUNK, count - 1)
        p0, p1 = cand0[begin:end], cand1[begin:end]
        n0, n1 = cand0[begin + 1:end + 1], cand1[begin + 1:end + 1]
        same = _distance(p0, n0, periodic, turn, weight)
        cross = _distance(p0, n1, periodic, turn, weight)
        np.less(cross, same, out=after0[begin:end])
        if mirror:
            np.less(same, cross, out=after1[begin:end])
        else:
            np.less(_distance(p1, n1, periodic, turn, weight),
                    _distance(p1, n0, periodic, turn, weight), out=after1[begin:end])
    const = after0 == after1  # otherwise the identity (after0 = 0) or a swap (after0 = 1)
    rows = np.arange(count)
    reset = np.ones(count, dtype=bool)
    reset[1:] = const
    value = np.empty(count, dtype=np.int64)
    value[0] = first
    value[1:] = after0
    flip = np.zeros(count, dtype=np.int64)
    flip[1:] = after0 & ~const
    parity = np.cumsum(flip)
    last = np.maximum.accumulate(np.where(reset, rows, 0))
    return (value[last] + parity - parity[last]) % 2


def _unwrap(rows, start, periodic, turn):
    """Shift periodic components by whole turns to follow ``start``, then each previous row."""
    if periodic is None:
        return rows
    out = rows.copy()
    sub = rows[:, periodic]
    track = np.empty_like(sub)
    if start is None:
        track[0] = sub[0]
    else:
        track[0] = start[periodic] + _wrap(sub[0] - start[periodic], turn)
    track[1:] = track[0] + np.cumsum(_wrap(np.diff(sub, axis=0), turn), axis=0)
    # Each output is its candidate plus whole turns: the cumsum's rounding does not accumulate.
    out[:, periodic] = sub + turn * np.round((track - sub) / turn)
    return out


def _pick(cand0, cand1, start, periodic=None, turn=1.0, weight=1.0, mirror=False):
    """Choose one candidate per row (nearest the previous output) and unwrap it."""
    state = _choose_state(cand0, cand1, start, periodic, turn, weight, mirror)
    chosen = np.where(state[:, None] == 1, cand1, cand0)
    return _unwrap(chosen, start, periodic, turn)


def _quaternion(q, start):
    if start is None:
        # Canonical after normalisation, as the one-row path's quaternion is: the batch path
        # chooses the sign before, which differs where w underflows to 0 (w = -5e-324).
        q[0] = canonical(*q[0].tolist())
    dots = np.einsum('ij,ij->i', q[1:], q[:-1])
    signs = np.ones(len(q))
    signs[1:] = np.where(dots < 0.0, -1.0, 1.0)
    if start is not None and float(np.dot(q[0], start)) < 0.0:
        signs[0] = -1.0
    return q * np.cumprod(signs)[:, None]


def _euler(arr, conv, start, turn):
    half = 0.5 * turn
    second = np.empty_like(arr)
    second[:, 0] = arr[:, 0] + half
    second[:, 1] = -arr[:, 1] if conv.proper else half - arr[:, 1]
    second[:, 2] = arr[:, 2] + half
    b = arr[:, 1] * (2.0 * math.pi / turn)
    off = np.abs(np.sin(b)) if conv.proper else np.abs(np.cos(b))
    lock = off <= _LOCK_OFF
    sigma = np.sign(np.cos(b)) if conv.proper else conv.eps * np.sign(np.sin(b))

    def guess(begin, start):
        return _euler_guess(arr[begin:], second[begin:], np.flatnonzero(lock[begin:]),
                            sigma[begin:], start, turn)

    def after(begin, prev):
        end = begin + len(prev)
        return _euler_after(arr[begin:end], second[begin:end], prev, lock[begin:end],
                            sigma[begin:end], turn)

    return _settle(guess(0, start), start, guess, after)


def _euler_guess(arr, second, locks, sigma, start, turn):
    """Return the vectorised choice of the Euler candidates; exact-lock rows one at a time."""
    every = slice(0, 3)
    if not locks.size:
        return _pick(arr, second, start, every, turn, mirror=True)
    # Split at exact-lock rows: each one is projected onto its family, then the rows after it
    # continue from the projection.
    out = np.empty_like(arr)
    begin = 0
    for row in locks.tolist():
        if begin < row:
            out[begin:row] = _pick(arr[begin:row], second[begin:row], start, every, turn,
                                   mirror=True)
            start = out[row - 1]
        out[row] = arr[row] if start is None else _euler_after(
            arr[row:row + 1], second[row:row + 1], start[None, :], np.array([True]),
            sigma[row:row + 1], turn)[0]
        start = out[row]
        begin = row + 1
    if begin < len(arr):
        out[begin:] = _pick(arr[begin:], second[begin:], start, every, turn, mirror=True)
    return out


def _euler_after(arr, second, prev, lock, sigma, turn):
    """
    Return each row's output after the output ``prev`` of the row before, by the definition.

    The nearest of both solutions and their whole turns, or at an exact lock (``lock``) the
    point nearest ``prev`` on the family a + sigma c = const (mod turn). The operations and
    their order are those of :func:`_row_euler`, so both give the same bits.
    """
    k_own = _nearest((arr - prev) / turn)
    k_other = _nearest((second - prev) / turn)
    own = arr - prev - turn * k_own
    other = second - prev - turn * k_other
    d_own = own[:, 0] * own[:, 0] + own[:, 1] * own[:, 1] + own[:, 2] * own[:, 2]
    d_other = other[:, 0] * other[:, 0] + other[:, 1] * other[:, 1] + other[:, 2] * other[:, 2]
    out = np.where((d_other < d_own)[:, None], second - turn * k_other, arr - turn * k_own)
    if lock.any():
        rows = np.flatnonzero(lock)
        (a, b, c), (pa, pb, pc), s = arr[rows].T, prev[rows].T, sigma[rows]
        delta = _wrap(pa + s * pc - (a + s * c), turn)
        out[rows, 0] = pa - 0.5 * delta
        out[rows, 1] = pb + _wrap(b - pb, turn)
        out[rows, 2] = pc - 0.5 * s * delta
    return out


def _fill(keep, values, default):
    """Replace rows where ``keep`` is False by the last kept row before them (or ``default``)."""
    if keep.all():
        return values
    rows = np.arange(len(values))
    last = np.maximum.accumulate(np.where(keep, rows, -1))
    padded = np.vstack([values, default[None, :]])
    return padded[last]  # index -1 picks the default row


def _norms(v):
    """Return row norms of ``v`` without overflow or underflow."""
    big = np.max(np.abs(v), axis=1)
    safe = np.where(big > 0.0, big, 1.0)
    u = v / safe[:, None]
    return big * np.sqrt(u[:, 0] * u[:, 0] + u[:, 1] * u[:, 1] + u[:, 2] * u[:, 2])


def _norm1(x, y, z):
    """Return the norm of one 3-vector (one float; the operations of :func:`_norms`)."""
    big = max(abs(x), abs(y), abs(z))
    if big == 0.0:
        return 0.0
    x, y, z = x / big, y / big, z / big
    return big * math.sqrt(x * x + y * y + z * z)


def _axis_angle(arr, start, turn):
    axis = arr[:, :3] / _norms(arr[:, :3])[:, None]
    angle = arr[:, 3]
    identity = _wrap(angle, turn) == 0.0
    if start is not None:
        start = np.concatenate([start[:3] / _norms(start[None, :3])[0], start[3:]])
    keep = ~identity
    if start is None:  # the first row keeps its own axis, and leading identity rows with it
        keep[0] = True
        default = axis[0]
    else:
        default = start[:3]
    axis = _fill(keep, axis, default)
    cand = np.empty((len(arr), 4))
    cand[:, :3] = axis
    cand[:, 3] = angle
    weight = 2.0 * math.pi / turn

    def guess(begin, start):
        return _pick(cand[begin:], -cand[begin:], start, slice(3, 4), turn, weight, mirror=True)

    def after(begin, prev):
        return _axis_angle_after(cand[begin:begin + len(prev)], identity[begin:begin + len(prev)],
                                 prev, turn)

    return _settle(guess(0, start), start, guess, after)


def _axis_angle_after(cand, identity, prev, turn):
    """Return each row's output after the output ``prev`` (the operations of _row_axis_angle)."""
    axis = np.where(identity[:, None], prev[:, :3], cand[:, :3])
    angle, pangle = cand[:, 3], prev[:, 3]
    weight = 2.0 * math.pi / turn
    d = weight * _wrap(angle - pangle, turn)
    e = weight * _wrap(-angle - pangle, turn)
    u, v = axis - prev[:, :3], axis + prev[:, :3]
    own = u[:, 0] * u[:, 0] + u[:, 1] * u[:, 1] + u[:, 2] * u[:, 2] + d * d
    other = v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1] + v[:, 2] * v[:, 2] + e * e
    flip = np.where(other < own, -1.0, 1.0)
    out = np.empty_like(cand)
    out[:, :3] = axis * flip[:, None]
    angle = angle * flip
    out[:, 3] = angle - turn * _nearest((angle - pangle) / turn)
    return out


def _settle(out, start, guess, after):
    """
    Return ``out`` with every row checked against the definition, and re-guessed where wrong.

    The vectorised guess chooses from the steps between raw candidates; the definition (and the
    one-row path) measures from the previous *output*, whose rounding can differ at a near tie.
    ``after(begin, prev)`` gives rows begin.. by the definition after the outputs ``prev``;
    ``guess(begin, start)`` the vectorised guess of rows begin.. continuing from ``start``. One
    pass when the guess is right; from the first wrong row the guess is redone.
    """
    first = 0 if start is not None else 1
    for _ in range(_MAX_PASSES):
        if first >= len(out):
            return out
        prev = np.vstack([start[None, :], out[:-1]]) if first == 0 else out[first - 1:-1]
        want = after(first, prev)
        wrong = np.flatnonzero((want != out[first:]).any(axis=1))
        if not wrong.size:
            return out
        row = first + int(wrong[0])
        out[row] = want[wrong[0]]
        if row + 1 < len(out):
            out[row + 1:] = guess(row + 1, out[row])
        first = row + 1
    for row in range(max(first, 1), len(out)):  # still unsettled: finish one row at a time
        out[row] = after(row, out[row - 1:row])[0]
    return out


def _mrp(arr, start):
    norm = _norms(arr)
    shadow = arr.copy()  # p = 0 has no shadow: both candidates are p
    some = norm > 0.0
    if some.any():
        sub, size = arr[some], norm[some][:, None]
        shadow[some] = -(sub / size) / size
    lost = ~np.isfinite(shadow).all(axis=1)
    shadow[lost] = arr[lost]
    return _pick(arr, shadow, start)


def _rotation_vector(arr, start, turn):
    theta = _norms(arr)
    nonzero = theta > 0.0
    axis = np.zeros_like(arr)
    axis[nonzero] = arr[nonzero] / theta[nonzero][:, None]
    if start is not None:
        start_t = float(_norms(start[None, :])[0])
        start_n = start / start_t if start_t > 0.0 else np.array([1.0, 0.0, 0.0])
    else:
        start_t, start_n = 0.0, np.array([1.0, 0.0, 0.0])
    axis = _fill(nonzero, axis, start_n)
    prev_axis = np.vstack([start_n[None, :], axis[:-1]])
    cosine = np.einsum('ij,ij->i', axis, prev_axis)
    turns = _turns(theta, cosine, start_t, start is not None, turn)
    length = theta + turn * turns
    out = axis * length[:, None]
    keep = nonzero & (turns == 0.0)
    out[keep] = arr[keep]  # k = 0: the input itself, bit for bit
    return out


def _turns(theta, cosine, start_t, has_start, turn):
    """Solve k_i = round((c_i (theta_(i-1) + turn k_(i-1)) - theta_i) / turn) for all rows."""
    count = len(theta)
    prev_theta = np.concatenate([[start_t], theta[:-1]])
    local = _nearest((cosine * prev_theta - theta) / turn)
    sign = np.where(cosine < 0.0, -1.0, 1.0)
    if not has_start:
        local[0], sign[0] = 0.0, 1.0
    turns = _linear(local, sign, 0.0)
    begin = 0
    for _ in range(_MAX_PASSES):
        prev_t = np.concatenate([[start_t], (theta + turn * turns)[:-1]])
        check = _nearest((cosine * prev_t - theta) / turn)
        if not has_start:
            check[0] = 0.0
        wrong = np.flatnonzero(check[begin:] != turns[begin:])
        if not wrong.size:
            return turns
        begin += int(wrong[0])
        turns[begin] = check[begin]
        if begin + 1 < count:
            turns[begin + 1:] = _linear(local[begin + 1:], sign[begin + 1:], turns[begin])
    prev = theta[begin] + turn * turns[begin]  # still unsettled: finish one row at a time
    for row in range(begin + 1, count):
        turns[row] = _nearest1((cosine[row] * prev - theta[row]) / turn)
        prev = theta[row] + turn * turns[row]
    return turns


def _linear(local, sign, before):
    """Solve k_i = sign_i k_(i-1) + local_i (exact where c_i = sign_i), k_(-1) = ``before``."""
    lead = np.cumprod(sign)
    return lead * (before + np.cumsum(local * lead))


def continuous(values, representation, *, convention=None, degrees=False, previous=None):
    """
    Return a time series of rotations as continuous values, row i the same rotation as input row i.

    Parameters
    ----------
    values : (N, k) array-like
        N rotations in ``representation`` (k values each), in time order.
    representation : str
        One of :data:`rot_convert.REPRESENTATIONS`.
    convention : str or None
        Euler convention (any accepted spelling; None = ``sxyz``); validated for the others.
    degrees : bool
        Euler angles, rotation-vector magnitude and axis-angle angle in degrees, in and out.
    previous : sequence of k floats or None
        The output row to continue from (the last row of the previous block of a stream); the
        first row is then chosen nearest it. None: the first row is returned as given
        (quaternions canonical and unit, axes unit).

    Returns
    -------
    numpy.ndarray
        (N, k) float array; each row is nearest the previous output row among the values of its
        rotation (see the module docstring for the candidates and the algorithm).

    Raises
    ------
    ConversionError
        For every bad input (as :func:`rot_convert.convert` does), including a ``previous`` that
        is not one valid rotation in the same representation.

    Examples
    --------
    >>> continuous([[170.0, 0, 0], [-170.0, 0, 0]], 'euler', degrees=True).tolist()
    [[170.0, 0.0, 0.0], [190.0, 0.0, 0.0]]

    """
    record = _record(representation)
    count = record.count
    conv = core.parse_convention(convention)
    if not (isinstance(values, np.ndarray) and values.ndim == 2
            or isinstance(values, (list, tuple)) and values
            and isinstance(values[0], (list, tuple, np.ndarray))):
        if isinstance(values, (list, tuple)) and not values:
            values = np.empty((0, count))
        else:
            raise core.ConversionError('continuous expects an (N, %d) array of %s rows, got %s'
                                       % (count, representation, _describe(values)))
    if len(values) == 0:
        if np.shape(values)[1:] != (count,) and np.ndim(values) == 2:
            raise core.ConversionError('continuous expects an (N, %d) array of %s rows, got %s'
                                       % (count, representation, _describe(values)))
        return np.empty((0, count))
    # Validates every row (and the convention and flag); raises ConversionError naming the row.
    quats = core.convert(values, representation, 'quaternion', from_convention=convention,
                         degrees=degrees)
    degrees = bool(degrees)
    arr = np.array(values, dtype=float)
    start = None if previous is None else _start(previous, representation, convention, degrees)
    turn = 360.0 if degrees else 2.0 * math.pi
    if record.angles:
        arr = _reduce(arr, quats, record, convention, degrees)
    with np.errstate(over='ignore', invalid='ignore', divide='ignore'):
        out = _ROWS_BY_KIND[record.continuity](arr, quats, conv, start, turn)
    _check_size(out, record, arr)
    return out


# Continuity kind -> the array algorithm: (rows, their unit quaternions, convention, start row
# or None, turn) -> continuous rows. 'unique': one value per rotation (matrix, rodrigues).
_ROWS_BY_KIND = {
    'sign': lambda arr, quats, conv, start, turn: _quaternion(quats, start),
    'euler': lambda arr, quats, conv, start, turn: _euler(arr, conv, start, turn),
    'rotation_vector': lambda arr, quats, conv, start, turn: _rotation_vector(arr, start, turn),
    'axis_angle': lambda arr, quats, conv, start, turn: _axis_angle(arr, start, turn),
    'mrp': lambda arr, quats, conv, start, turn: _mrp(arr, start),
    'unique': lambda arr, quats, conv, start, turn: arr,
}


def _check_size(out, record, rows):
    """Raise ConversionError where an output is not finite or too large to resolve its turn."""
    if record.angles:  # angles grow by turns: bounded; other values are only finite
        sizes = np.abs(out[:, list(record.angles)])
    else:
        sizes = np.where(np.isfinite(out), 0.0, np.inf)
    with np.errstate(invalid='ignore'):
        bad = ~(sizes <= _LARGEST)
    if bad.any():
        row = int(np.flatnonzero(bad.any(axis=1))[0])
        raise core.ConversionError(
            'continuous: row %d %s cannot be continued from the previous row: the values would '
            'exceed %g, where floats no longer resolve a turn (start afresh: previous=None or '
            'reset())' % (row, np.asarray(rows)[row].tolist(), _LARGEST))


def _start(previous, representation, convention, degrees):
    """Validate ``previous`` as one row of the representation; return it as floats."""
    if isinstance(previous, np.ndarray) and previous.ndim != 1 or isinstance(
            previous, (list, tuple)) and previous and isinstance(previous[0], (list, tuple)):
        raise core.ConversionError('previous must be one %s row, got %s'
                                   % (representation, _describe(previous)))
    try:
        core.convert(previous, representation, 'quaternion', from_convention=convention,
                     degrees=degrees)
    except core.ConversionError as exc:
        raise core.ConversionError('previous: %s' % exc) from None
    return np.array(previous, dtype=float)  # a quaternion's sign matters: not canonicalised


def _reduce(arr, quats, record, convention, degrees):
    """Replace rows with huge angles by their canonical values (same rotation, sane digits)."""
    huge = np.abs(arr[:, list(record.angles)]).max(axis=1) > _REDUCE_ABOVE
    if huge.any():
        arr = arr.copy()
        arr[huge] = core.convert(quats[huge], 'quaternion', record.name,
                                 to_convention=convention, degrees=degrees)
    return arr


def _describe(values):
    if isinstance(values, np.ndarray):
        return 'an array of shape %s' % (values.shape,)
    text = repr(values)
    return text if len(text) <= 60 else text[:57] + '...'


# ---------------------------------------------------------------------------------------------
# One row after a previous one, in pure math: the stream case (a node, per message). The same
# candidates and choices as the array code above, for a single row; tests compare the two.

def _row_euler(row, conv, prev, turn):
    a, b, c = row
    half = 0.5 * turn
    rad = b * (2.0 * math.pi / turn)
    pa, pb, pc = prev
    if (abs(math.sin(rad)) if conv.proper else abs(math.cos(rad))) <= _LOCK_OFF:
        sigma = math.copysign(1.0, math.cos(rad)) if conv.proper else conv.eps * math.copysign(
            1.0, math.sin(rad))
        delta = _wrap1(pa + sigma * pc - (a + sigma * c), turn)
        return [pa - 0.5 * delta, pb + _wrap1(b - pb, turn), pc - 0.5 * sigma * delta]
    # Each angle of each solution: its whole turns k from the previous angle, and the rest.
    b2 = -b if conv.proper else half - b
    a2, c2 = a + half, c + half
    ka, kb, kc = (_nearest1((a - pa) / turn), _nearest1((b - pb) / turn),
                  _nearest1((c - pc) / turn))
    la, lb, lc = (_nearest1((a2 - pa) / turn), _nearest1((b2 - pb) / turn),
                  _nearest1((c2 - pc) / turn))
    # The same operations, in the same order, as _euler_after (the array path's check).
    da, db, dc = a - pa - turn * ka, b - pb - turn * kb, c - pc - turn * kc
    ea, eb, ec = a2 - pa - turn * la, b2 - pb - turn * lb, c2 - pc - turn * lc
    if ea * ea + eb * eb + ec * ec < da * da + db * db + dc * dc:
        return [a2 - turn * la, b2 - turn * lb, c2 - turn * lc]
    return [a - turn * ka, b - turn * kb, c - turn * kc]


def _row_axis_angle(row, prev, turn):
    """Return one axis-angle row after the output ``prev`` (whose axis is already unit)."""
    ax, ay, az, angle = row
    norm = _norm1(ax, ay, az)
    ax, ay, az = ax / norm, ay / norm, az / norm
    px, py, pz, pangle = prev
    if _wrap1(angle, turn) == 0.0:  # the identity: any axis, the previous one is nearest
        ax, ay, az = px, py, pz
    weight = 2.0 * math.pi / turn
    d = weight * _wrap1(angle - pangle, turn)
    e = weight * _wrap1(-angle - pangle, turn)
    ux, uy, uz, vx, vy, vz = ax - px, ay - py, az - pz, ax + px, ay + py, az + pz
    if vx * vx + vy * vy + vz * vz + e * e < ux * ux + uy * uy + uz * uz + d * d:
        ax, ay, az, angle = -ax, -ay, -az, -angle
    return [ax, ay, az, angle - turn * _nearest1((angle - pangle) / turn)]


def _row_mrp(row, prev):
    x, y, z = row
    if not x * x + y * y + z * z > 0.0:  # p = 0 (or underflowing) has no shadow
        return list(row)
    norm = _norm1(x, y, z)
    shadow = [-(x / norm) / norm, -(y / norm) / norm, -(z / norm) / norm]  # as _mrp
    if not all(map(math.isfinite, shadow)):
        return list(row)
    px, py, pz = prev
    own = _row_distance(x - px, y - py, z - pz)
    other = _row_distance(shadow[0] - px, shadow[1] - py, shadow[2] - pz)
    return shadow if other < own else list(row)


def _row_rotation_vector(row, prev, turn):
    x, y, z = row
    theta = _norm1(x, y, z)
    start_t = _norm1(*prev)
    sx, sy, sz = (prev[0] / start_t, prev[1] / start_t, prev[2] / start_t) if start_t > 0.0 else (
        1.0, 0.0, 0.0)
    if theta > 0.0:
        nx, ny, nz = x / theta, y / theta, z / theta
    else:
        nx, ny, nz = sx, sy, sz
    cosine = nx * sx + ny * sy + nz * sz
    turns = _nearest1((cosine * start_t - theta) / turn)
    if turns == 0 and theta > 0.0:
        return list(row)
    length = theta + turn * turns
    return [nx * length, ny * length, nz * length]


def _nearest1(y):
    """Return the integer nearest ``y``, halves rounded down (one float; as :func:`_nearest`)."""
    # An overflowed y (inf, nan) goes through as it is: the caller refuses non-finite rows.
    return math.ceil(y - 0.5) if math.isfinite(y) else y


def _wrap1(x, turn):
    """Return x minus the nearest multiple of ``turn`` (one float; as :func:`_wrap`)."""
    return x - turn * _nearest1(x / turn)


def _row(values, record, conv, convention, degrees, prev):
    """Return one row continuous with ``prev`` (a list of floats), or raise ConversionError."""
    representation, kind = record.name, record.continuity
    quat = core.convert(values, representation, 'quaternion', from_convention=convention,
                        degrees=degrees)  # validates; canonical unit quaternion
    if kind == 'sign':
        if prev is None:
            return list(canonical(*quat))  # after normalisation, as the array path's first row
        if sum(q * p for q, p in zip(quat, prev, strict=True)) < 0.0:
            return [-q for q in quat]
        return list(quat)
    row = [float(v) for v in values]
    if record.angles and max(abs(row[i]) for i in record.angles) > _REDUCE_ABOVE:
        row = core.convert(quat, 'quaternion', representation, to_convention=convention,
                           degrees=degrees)
    if prev is None:
        if kind == 'axis_angle':
            norm = _norm1(*row[:3])
            return [row[0] / norm, row[1] / norm, row[2] / norm, row[3]]
        return row
    turn = 360.0 if degrees else 2.0 * math.pi
    try:
        out = _ROW_BY_KIND[kind](row, conv, prev, turn)
    except (OverflowError, ValueError):  # round() of an infinity: values beyond the floats
        out = [math.inf] * len(row)
    if not all(abs(v) <= _LARGEST for v in out):  # as _check_size(), without numpy
        _check_size(np.array([out]), record, [row])
    return out


# Continuity kind -> the one-row algorithm: (row, convention, previous row, turn) -> row.
_ROW_BY_KIND = {
    'euler': _row_euler,
    'rotation_vector': lambda row, conv, prev, turn: _row_rotation_vector(row, prev, turn),
    'axis_angle': lambda row, conv, prev, turn: _row_axis_angle(row, prev, turn),
    'mrp': lambda row, conv, prev, turn: _row_mrp(row, prev),
    'unique': lambda row, conv, prev, turn: row,
}


class ContinuityState:
    """
    Continuity for a stream: remembers the last output row between calls of :meth:`step`.

    One instance per stream (for example per input topic); :meth:`reset` forgets the row, so the
    next step starts afresh (for a new frame, a restarted bag, a re-initialised sensor).

    Examples
    --------
    >>> state = ContinuityState('euler', degrees=True)
    >>> state.step([170.0, 0.0, 0.0]).tolist()
    [170.0, 0.0, 0.0]
    >>> state.step([[-170.0, 0.0, 0.0]]).tolist()
    [[190.0, 0.0, 0.0]]

    """

    def __init__(self, representation, *, convention=None, degrees=False):
        """Validate the representation, convention and flag once; start without a row."""
        self._record = _record(representation)
        core.convert(_IDENTITY, 'quaternion', representation, to_convention=convention,
                     degrees=degrees)  # validates all three as continuous() will
        self.representation = representation
        self.convention = convention
        self.degrees = bool(degrees)
        self._conv = core.parse_convention(convention)
        self._previous = None

    def step(self, values):
        """
        Return ``values`` (one row, or (N, k) rows) continuous with the previous step's output.

        One row in gives one row (1-D) out; rows in give rows out.

        """
        if isinstance(values, np.ndarray) and values.ndim == 1:
            values = values.tolist()
        if isinstance(values, (list, tuple)) and values and not isinstance(
                values[0], (list, tuple, np.ndarray)):
            # One row: the pure-math path (microseconds: what a node needs per message).
            out = _row(values, self._record, self._conv, self.convention, self.degrees,
                       self._previous)
            if not all(map(math.isfinite, out)):
                raise core.ConversionError('continuous: the row cannot be continued from the '
                                           'previous row (values overflow): %s'
                                           % _describe(values))
            self._previous = out
            return np.array(out)
        previous = None if self._previous is None else np.array(self._previous)
        out = continuous(values, self.representation, convention=self.convention,
                         degrees=self.degrees, previous=previous)
        if len(out):
            self._previous = out[-1].tolist()
        return out

    @property
    def previous(self):
        """Return the last output row (a 1-D array), or None before the first step."""
        return None if self._previous is None else np.array(self._previous)

    def reset(self):
        """Forget the previous row: the next step starts as :func:`continuous` without it."""
        self._previous = None
