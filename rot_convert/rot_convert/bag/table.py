"""
Write converted rows as CSV or JSON Lines, block by block (memory does not grow with the bag).

Columns, in order (the CSV header line, and the keys of every JSON object):

``topic``, ``receive_time_s`` (the bag's receive time, seconds since the epoch, exact to the
nanosecond: 9 decimals), ``stamp_s`` (the nearest header's stamp, the same way; empty / null
without a header), ``frame_id``, ``field`` (the field path with indices,
``poses[2].orientation``), the values with their units (``roll_deg``, ``pitch_deg``,
``yaw_deg``; see :func:`rot_convert.bag.blocks.value_names`), ``gimbal_lock`` (Euler output
only: ``true`` / ``false``), and ``problem``: empty for a converted row; for an orientation
that could not be converted (NaN, infinite or zero quaternion, REP 145 "no orientation"), the
reason, with the values left empty (CSV) or null (JSON).
"""

import csv
import json

_NS = 1_000_000_000


def seconds_text(sec, nanosec):
    """Return ``sec + nanosec * 1e-9`` as exact decimal text with 9 decimals."""
    total = sec * _NS + nanosec
    sign = '-' if total < 0 else ''
    whole, frac = divmod(abs(total), _NS)
    return f'{sign}{whole}.{frac:09d}'


def columns(names, euler):
    """Return the column names for value ``names`` (with the gimbal_lock column for Euler)."""
    return ['topic', 'receive_time_s', 'stamp_s', 'frame_id', 'field', *names,
            *(['gimbal_lock'] if euler else []), 'problem']


class _Rows:
    """Turns one converted block into per-row text fields."""

    @staticmethod
    def fields(block, values, locks, problems):
        """Yield ``(topic, receive, stamp, frame, field, values or None, lock, problem)``."""
        value_rows = values.tolist()
        lock_rows = locks.tolist() if locks is not None else [None] * len(value_rows)
        for meta, vals, lock, problem in zip(block.meta, value_rows, lock_rows, problems,
                                             strict=True):
            topic, receive_ns, sec, nanosec, frame, label = meta
            receive = f'{receive_ns // _NS}.{receive_ns % _NS:09d}'
            stamp = None if sec is None else seconds_text(sec, nanosec)
            if problem is not None:
                yield topic, receive, stamp, frame, label, None, None, problem
            else:
                yield topic, receive, stamp, frame, label, vals, lock, None


class CsvTable:
    """CSV output: a header line, then one row per orientation."""

    def __init__(self, stream, names, euler):
        self.stream = stream
        self.euler = euler
        self.width = len(names)
        self.writer = csv.writer(stream, lineterminator='\n')
        self.writer.writerow(columns(names, euler))

    def write(self, block, values, locks, problems):
        """Write one converted block."""
        empty = [''] * self.width
        rows = []
        for topic, receive, stamp, frame, label, vals, lock, problem in _Rows.fields(
                block, values, locks, problems):
            lock_column = ([] if not self.euler else
                           [''] if lock is None else ['true' if lock else 'false'])
            rows.append([topic, receive, '' if stamp is None else stamp, frame, label,
                         *(empty if vals is None else vals), *lock_column, problem or ''])
        self.writer.writerows(rows)

    def close(self):
        """Flush the output."""
        self.stream.flush()


class JsonTable:
    """JSON Lines output: one object per orientation, keys as the CSV columns."""

    def __init__(self, stream, names, euler):
        self.stream = stream
        self.names = names
        self.euler = euler

    def write(self, block, values, locks, problems):
        """Write one converted block."""
        lines = []
        dumps = json.dumps
        for topic, receive, stamp, frame, label, vals, lock, problem in _Rows.fields(
                block, values, locks, problems):
            # Times are written as exact decimal literals (valid JSON numbers).
            head = (f'{{"topic": {dumps(topic)}, "receive_time_s": {receive}, '
                    f'"stamp_s": {"null" if stamp is None else stamp}, '
                    f'"frame_id": {dumps(frame)}, "field": {dumps(label)}')
            if vals is None:
                body = dict.fromkeys(self.names)
            else:
                body = dict(zip(self.names, vals, strict=True))
            if self.euler:
                body['gimbal_lock'] = lock
            body['problem'] = problem
            lines.append(head + ', ' + dumps(body)[1:])
        if lines:
            self.stream.write('\n'.join(lines) + '\n')

    def close(self):
        """Flush the output."""
        self.stream.flush()
