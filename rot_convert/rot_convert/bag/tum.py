"""
``--tum FILE``: one trajectory in the TUM format, as evo and the TUM RGB-D benchmark read it.

One line per pose, space-separated: ``t x y z qx qy qz qw``. ``t`` is the header stamp in
seconds with 9 decimals (exact to the nanosecond; the receive time where the type has no
header), ``x y z`` the position (metres) and ``qx qy qz qw`` the recorded orientation,
normalised (its sign as recorded). Rows with an invalid orientation are left out.

A TUM file holds one trajectory: the rows must all be one series (one topic, one frame pair,
one field; choose with ``--topic``, ``--frames`` and ``--field``), and of a type with a position
(a pose, a transform, odometry); otherwise the run stops with a message naming the series.
"""

import math

import numpy as np

from rot_convert.bag.source import BagError

_NS = 1_000_000_000


class TumTable:
    """Writes the rows of one series as TUM lines."""

    def __init__(self, stream):
        self.stream = stream
        self.series = None
        self.lines = 0

    def write(self, block, values, locks, problems):
        """Write one block's valid rows (``values`` are not used: TUM takes quaternions)."""
        quaternions = block.quaternion_array()
        positions = block.positions.array()
        lines = []
        for i, row in enumerate(block.meta):
            key = row.series
            if self.series is None:
                self.series = key
            elif key != self.series:
                raise BagError(f'--tum writes one trajectory, but the rows hold two series: '
                               f'{_name(self.series)} and {_name(key)}; choose one with '
                               '--topic, --frames or --field')
            if problems[i] is not None:
                continue
            x, y, z = positions[i].tolist()
            if math.isnan(x):
                raise BagError(f'--tum: {_name(key)} has no position (only poses, transforms '
                               'and odometry have one)')
            # + 0.0 turns -0.0 into 0.0, as in the other tables.
            qx, qy, qz, qw = (quaternions[i] / np.linalg.norm(quaternions[i]) + 0.0).tolist()
            stamp = row.stamp_ns if row.sec is not None else row.receive_ns
            seconds, nanos = divmod(stamp, _NS)
            lines.append(f'{seconds}.{nanos:09d} {x + 0.0!r} {y + 0.0!r} {z + 0.0!r} '
                         f'{qx!r} {qy!r} {qz!r} {qw!r}')
        if lines:
            self.lines += len(lines)
            self.stream.write('\n'.join(lines) + '\n')

    def close(self):
        """Flush the output."""
        self.stream.flush()


def _name(key):
    topic, frame, child, field = key
    frames = f' {frame}->{child}' if child is not None else (f' ({frame})' if frame else '')
    return f'{topic}{frames} {field}'
