"""
Convert one block of recorded quaternions through the core's (N, k) array path.

A block is up to :data:`BLOCK_MESSAGES` messages' worth of rows. Rows whose quaternion is no
orientation (a NaN or infinite component, all zeros, or an Imu marked by REP 145) are *marked
invalid*: they keep their place with NaN values and a reason, and are never given to the core.
Everything else is converted in one ``convert(array, 'quaternion', ...)`` call; only when the
core still refuses the block (a quaternion too small to normalise, say) is it converted again
row by row, so the one bad row gets the core's own message and the others their values.
"""

import math

import numpy as np

from rot_convert import (
    ContinuityState,
    ConversionError,
    convert,
    GIMBAL_LOCK_TOLERANCE,
    parse_convention,
)

#: Messages read before a block is converted and written (bounds memory; see bench/bag_speed.py).
BLOCK_MESSAGES = 8192

#: Value names per representation (the core's order), without units.
_NAMES = {
    'quaternion': ('x', 'y', 'z', 'w'),
    'matrix': tuple(f'r{i}{j}' for i in range(3) for j in range(3)),
    'rodrigues': ('gx', 'gy', 'gz'),
    'rotation_vector': ('vx', 'vy', 'vz'),
    'mrp': ('px', 'py', 'pz'),
    'axis_angle': ('ax', 'ay', 'az', 'angle'),
}
#: Value names that carry an angle unit (everything else is unitless).
_ANGULAR = {'rotation_vector': {'vx', 'vy', 'vz'}, 'axis_angle': {'angle'}}
#: ROS names of the angles of the two conventions ROS uses (REP 103).
_ROS_ANGLES = {'sxyz': ('roll', 'pitch', 'yaw'), 'rzyx': ('yaw', 'pitch', 'roll')}


def value_names(representation, convention=None, degrees=False):
    """
    Return the column names of ``representation``'s values, with units (``roll_deg``).

    Euler angles are named roll/pitch/yaw for ``sxyz`` and ``rzyx``, otherwise after their
    position and axis (``a_z_rad``, ``b_x_rad``, ``c_z_rad`` for ``rzxz``).
    """
    unit = '_deg' if degrees else '_rad'
    if representation == 'euler':
        conv = parse_convention(convention)
        if conv.name in _ROS_ANGLES:
            return tuple(name + unit for name in _ROS_ANGLES[conv.name])
        axes = conv.name[1:]
        return tuple(f'{pos}_{axis}{unit}' for pos, axis in zip('abc', axes, strict=True))
    angular = _ANGULAR.get(representation, set())
    return tuple(name + (unit if name in angular else '') for name in _NAMES[representation])


def problems_of(quaternions):
    """Return a list with, per (x, y, z, w) row, why it is no orientation, or None."""
    finite = np.isfinite(quaternions).all(axis=1)
    zero = ~np.any(quaternions != 0.0, axis=1)
    reasons = [None] * len(quaternions)
    for i in np.flatnonzero(~finite).tolist():
        reasons[i] = 'non-finite quaternion component'
    for i in np.flatnonzero(zero & finite).tolist():
        reasons[i] = 'zero quaternion'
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


class Block:
    """
    The rows read from up to :data:`BLOCK_MESSAGES` messages, before conversion.

    ``meta``: per row ``(topic, receive ns, stamp sec or None, stamp nanosec or None,
    frame_id, field label)``; ``quaternions``: the rows' x, y, z, w, flat; ``problems``: per row
    a reason it is no orientation (REP 145) or None; ``messages`` (only for ``--write``): per
    message ``(connection, receive ns, raw bytes, first row, end row)``. :meth:`clear` empties
    the lists in place, so functions bound to them stay valid.
    """

    def __init__(self):
        self.meta = []
        self.quaternions = []
        self.problems = []
        self.messages = []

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


class Continuity:
    """
    ``--continuous``: each series' values continuous over time, across blocks.

    A series is one (topic, field path with indices) pair, e.g. ``/imu`` ``orientation`` or
    ``/targets`` ``poses[2].orientation``; each has its own
    :class:`rot_convert.ContinuityState`. As in the node, a series starts afresh when its
    frame_id changes or its header stamp goes backwards (a bag of two runs, a re-initialised
    sensor). Invalid rows are skipped: the series continues from the last valid row.
    """

    def __init__(self, representation, convention=None, degrees=False):
        self.representation = representation
        self.convention = convention
        self.degrees = degrees
        self.states = {}
        self.last = {}

    def apply(self, meta, values, problems):
        """Replace the valid rows of ``values`` (in place) by their continuous values."""
        series = {}
        for i, (row, problem) in enumerate(zip(meta, problems, strict=True)):
            if problem is None:
                series.setdefault((row[0], row[5]), []).append(i)
        for key, rows in series.items():
            state = self.states.get(key)
            if state is None:
                state = self.states[key] = ContinuityState(
                    self.representation, convention=self.convention, degrees=self.degrees)
            # Split the rows where the series restarts; continue each piece in one call.
            pieces = []
            last = self.last.get(key)
            start = 0
            for n, i in enumerate(rows):
                _, _, sec, nanosec, frame, _ = meta[i]
                stamp = None if sec is None else sec * 1_000_000_000 + nanosec
                if last is not None and (frame != last[0] or (
                        stamp is not None and last[1] is not None and stamp < last[1])):
                    pieces.append((start, n))
                    start = n
                last = (frame, stamp)
            pieces.append((start, len(rows)))
            self.last[key] = last
            for number, (begin, end) in enumerate(pieces):
                if number:
                    state.reset()
                index = rows[begin:end]
                if index:
                    values[index] = state.step(values[index])
