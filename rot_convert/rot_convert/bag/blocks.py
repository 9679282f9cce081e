"""
Convert one block of recorded quaternions through the core's (N, k) array path.

A block is up to :data:`BLOCK_MESSAGES` messages' worth of rows. Rows whose quaternion is no
orientation (a NaN or infinite component, all zeros, or an Imu marked by REP 145) are *marked
invalid*: they keep their place with NaN values and a reason, and are never given to the core.
Everything else is converted in one ``convert(array, 'quaternion', ...)`` call; only when the
core still refuses the block (a quaternion too small to normalise, say) is it converted again
row by row, so the one bad row gets the core's own message and the others their values.
"""

from fnmatch import fnmatchcase
import math
from typing import NamedTuple

import numpy as np

from rot_convert import (
    ContinuityState,
    ConversionError,
    convert,
    GIMBAL_LOCK_TOLERANCE,
    parse_convention,
)
from rot_convert.core import representations
from rot_convert.orientations.reader import NON_FINITE, NS, ZERO
from rot_convert.orientations.series import series_key, SeriesState

#: Messages read before a block is converted and written (bounds memory; see bench/bag_speed.py).
BLOCK_MESSAGES = 8192


def value_names(representation, convention=None, degrees=False):
    """
    Return the column names of ``representation``'s values, with units (``roll_deg``).

    Euler angles are named roll/pitch/yaw for ``sxyz`` and ``rzyx``, otherwise after their
    position and axis (``a_z_rad``, ``b_x_rad``, ``c_z_rad`` for ``rzxz``); the names come from
    the representation's record (:func:`rot_convert.core.representations.value_names`).
    """
    return representations.value_names(representation, convention, degrees)


def problems_of(quaternions):
    """
    Return a list with, per (x, y, z, w) row, why it is no orientation, or None.

    The array form of :func:`rot_convert.orientations.reader.quaternion_problem` (its words).
    """
    finite = np.isfinite(quaternions).all(axis=1)
    zero = ~np.any(quaternions != 0.0, axis=1)
    reasons = [None] * len(quaternions)
    for i in np.flatnonzero(~finite).tolist():
        reasons[i] = NON_FINITE
    for i in np.flatnonzero(zero & finite).tolist():
        reasons[i] = ZERO
    return reasons


def gimbal_lock_mask(angles, convention, degrees=False, tolerance=GIMBAL_LOCK_TOLERANCE):
    """
    Return a boolean array: which rows of Euler ``angles`` (N, 3) are at gimbal lock.

    The vectorised form of :func:`rot_convert.is_gimbal_lock` (same criterion: the middle
    angle within ``tolerance`` radians of the lock, |cos b| or |sin b| <= sin(tolerance)).
    NaN rows are not at lock.
    """
    conv = parse_convention(convention)
    middle = np.asarray(angles, dtype=float)[:, 1]
    if degrees:
        middle = np.radians(middle)
    off = np.abs(np.sin(middle)) if conv.proper else np.abs(np.cos(middle))
    with np.errstate(invalid='ignore'):
        return off <= math.sin(min(tolerance, 0.5 * math.pi))


def convert_block(quaternions, problems, representation, convention=None, degrees=False):
    """
    Convert (N, 4) quaternions to ``representation``; return an (N, k) array.

    ``problems`` (a list, one entry per row, None for a good row) is updated in place with the
    core's message for rows the core refuses; rows with a problem come out as NaN.
    """
    count = len(value_names(representation, convention))
    out = np.full((len(quaternions), count), np.nan)
    good = np.array([p is None for p in problems], dtype=bool)
    if not good.any():
        return out
    options = {'to_convention': convention, 'degrees': degrees}
    try:
        # + 0.0 turns -0.0 into 0.0 (CSV readers and plots show no sign on zero).
        out[good] = convert(quaternions[good], 'quaternion', representation, **options) + 0.0
    except ConversionError:
        # Some row the checks above let through is still refused: find it row by row.
        for i in np.flatnonzero(good).tolist():
            try:
                out[i] = convert(quaternions[i].tolist(), 'quaternion', representation,
                                 **options)
            except ConversionError as exc:
                problems[i] = str(exc)
    return out


class Row(NamedTuple):
    """
    One orientation read from a bag, before conversion (one item of :attr:`Block.meta`).

    ``topic``; ``receive_ns``: the bag's receive time, integer nanoseconds since the epoch;
    ``sec``, ``nanosec``: the stamp of the nearest header as recorded (None, None without a
    header; see :attr:`stamp_ns`); ``frame_id``: that header's frame_id ('' without one);
    ``child_frame_id``: the child frame of a transform (``TransformStamped``, so every /tf
    element, and ``nav_msgs/Odometry``), None for every other type; ``field``: the field path
    with indices, ``poses[2].orientation``. :attr:`series` names the row's series.
    """

    topic: str
    receive_ns: int
    sec: int | None
    nanosec: int | None
    frame_id: str
    child_frame_id: str | None
    field: str

    @property
    def stamp_ns(self):
        """Return the header stamp as integer nanoseconds since the epoch, or None."""
        return None if self.sec is None else self.sec * NS + self.nanosec

    @property
    def series(self):
        """Return the row's series key: :func:`rot_convert.orientations.series.series_key`."""
        return series_key(self.topic, self.frame_id, self.child_frame_id, self.field)


class FrameSelection:
    """
    ``--frames PARENT:CHILD ...``: which transforms to keep, by frame names or globs.

    A transform (a row with a child_frame_id) is kept when its frame_id and child_frame_id match
    the two sides of at least one pattern (:func:`fnmatch.fnmatchcase`: ``*``, ``?``, ``[...]``,
    case-sensitive, as frame names are); rows without a child_frame_id are not transforms and
    are not affected. :meth:`unmatched` names the patterns that matched no transform.
    """

    def __init__(self, patterns):
        self.patterns = [parse_frame_pattern(p) for p in patterns]
        self.matched = set()
        self.seen = {}

    def selects(self, parent, child):
        """Return whether the transform ``parent`` -> ``child`` is kept."""
        pair = (parent, child)
        kept = self.seen.get(pair)
        if kept is None:
            hits = {i for i, (p, c) in enumerate(self.patterns)
                    if fnmatchcase(parent, p) and fnmatchcase(child, c)}
            self.matched |= hits
            kept = self.seen[pair] = bool(hits)
        return kept

    def unmatched(self):
        """Return the patterns (as given, ``PARENT:CHILD``) that matched no transform."""
        return [f'{p}:{c}' for i, (p, c) in enumerate(self.patterns) if i not in self.matched]


def parse_frame_pattern(text):
    """Return ``(parent, child)`` of a ``--frames`` pattern ``PARENT:CHILD``; ValueError if bad."""
    parent, colon, child = text.partition(':')
    if not colon or not parent or not child or ':' in child:
        raise ValueError(f'expected PARENT:CHILD (frame names or globs, e.g. odom:base_link '
                         f'or "map:*"), got {text!r}')
    return parent, child


class Block:
    """
    The rows read from up to :data:`BLOCK_MESSAGES` messages, before conversion.

    ``meta``: per row a :class:`Row`; ``quaternions``: the rows' x, y, z, w, flat;
    ``problems``: per row a reason it is no orientation (REP 145) or None; ``messages`` (only
    for ``--write``): per message ``(connection, receive ns, raw bytes, first row, end row)``;
    ``positions`` (only for ``--with-position`` and ``--tum``): the rows' positions.
    :meth:`clear` empties the lists in place, so functions bound to them stay valid.
    """

    def __init__(self):
        self.meta = []
        self.quaternions = []
        self.problems = []
        self.messages = []
        self.positions = None  # a rot_convert.bag.positions.Positions with --with-position

    def __len__(self):
        return len(self.meta)

    def quaternion_array(self):
        """Return the rows' quaternions as an (N, 4) float array."""
        return np.array(self.quaternions, dtype=float).reshape(-1, 4)

    def clear(self):
        """Forget every row and message."""
        self.meta.clear()
        self.quaternions.clear()
        self.problems.clear()
        self.messages.clear()
        if self.positions is not None:
            self.positions.clear()


class Continuity:
    """
    ``--continuous``: each series' values continuous over time, across blocks.

    A series is :attr:`Row.series`: (topic, frame_id, child_frame_id, field), e.g. ``/imu``
    ``imu_link`` ``orientation``, or ``/tf`` ``odom`` -> ``base_link`` wherever that transform
    sits in its TFMessage; each has its own :class:`rot_convert.ContinuityState` in one
    :class:`rot_convert.orientations.series.SeriesState`, the node's and echo's rule: a new frame
    is a new series, and a series starts afresh when its header stamp goes backwards (a bag of
    two runs, a re-initialised sensor). Invalid rows are skipped: the series continues from the
    last valid row.
    """

    def __init__(self, representation, convention=None, degrees=False):
        self.series = SeriesState(
            lambda key: ContinuityState(representation, convention=convention, degrees=degrees),
            limit=None)  # a bag is finite: every series is kept

    def apply(self, meta, values, problems):
        """Replace the valid rows of ``values`` (in place) by their continuous values."""
        series = {}
        for i, (row, problem) in enumerate(zip(meta, problems, strict=True)):
            if problem is None:
                series.setdefault(row.series, []).append(i)
        went_back = self.series.went_back
        for key, rows in series.items():
            state = self.series.state(key)
            # Split the rows where the series restarts; continue each piece in one call.
            starts = [n for n, i in enumerate(rows) if went_back(key, meta[i].stamp_ns)]
            pieces = zip([0, *starts], [*starts, len(rows)], strict=True)
            for number, (begin, end) in enumerate(pieces):
                if number:
                    state.reset()
                index = rows[begin:end]
                if index:
                    values[index] = state.step(values[index])
