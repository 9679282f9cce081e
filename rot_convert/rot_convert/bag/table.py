"""
Write converted rows as CSV or JSON Lines, block by block (memory does not grow with the bag).

Columns, in order (the CSV header line, and the keys of every JSON object):

``topic``, ``receive_time_ns`` (the bag's receive time, integer nanoseconds since the epoch),
``stamp_ns`` (the nearest header's stamp, ``sec * 10**9 + nanosec``, an integer; empty / null
without a header), ``frame_id``, ``child_frame_id`` (a transform's child frame:
``TransformStamped``, every /tf element, ``nav_msgs/Odometry``; empty / null for other types),
``field`` (the field path with indices,
``poses[2].orientation``), the values with their units (``roll_deg``, ``pitch_deg``,
``yaw_deg``; see :func:`rot_convert.bag.blocks.value_names`), ``gimbal_lock`` (Euler output
only: ``true`` / ``false``), and ``problem``: empty for a converted row; for an orientation
that could not be converted (NaN, infinite or zero quaternion, REP 145 "no orientation"), the
reason, with the values left empty (CSV) or null (JSON).

Values are written at full precision (the shortest text that reads back to the same float)
unless a number of decimals is given (``--precision``). Times are integers, the one exact form
in both formats (a JSON reader turns a decimal such as 1700000000.123456789 into a float, which
is about 240 ns off at today's epoch).
"""

import csv
import io
import json

_NS = 1_000_000_000


def columns(names, euler):
    """Return the column names for value ``names`` (with the gimbal_lock column for Euler)."""
    return ['topic', 'receive_time_ns', 'stamp_ns', 'frame_id', 'child_frame_id', 'field', *names,
            *(['gimbal_lock'] if euler else []), 'problem']


def _csv_field(text):
    """Return ``text`` as one CSV field (quoted only when it must be, as the csv module does)."""
    if not text:
        return ''
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator='\n').writerow([text])  # quotes '\n' and '\r' too
    return buffer.getvalue()[:-1]


class CsvTable:
    """
    CSV output: a header line, then one row per orientation.

    Rows are formatted with f-strings rather than csv.writer (about twice as fast); the text
    fields (topic, frame_id, field path) are quoted by the csv module, once per distinct value.
    Numbers are written as ``repr`` writes them, the shortest text that reads back exactly, or
    with ``precision`` decimals (printf's ``%.Nf``, about twice as fast to write).
    """

    def __init__(self, stream, names, euler, precision=None):
        self.stream = stream
        self.euler = euler
        self.width = len(names)
        one = '%r' if precision is None else f'%.{precision}f'
        self.value_format = ','.join([one] * len(names))
        self.quoted = {}
        stream.write(','.join(_csv_field(c) for c in columns(names, euler)) + '\n')

    def _quote(self, text):
        quoted = self.quoted.get(text)
        if quoted is None:
            quoted = self.quoted[text] = _csv_field(text)
        return quoted

    def write(self, block, values, locks, problems):
        """Write one converted block."""
        quote = self._quote
        quoted = self.quoted
        value_format = self.value_format
        empty = ',' * (self.width - 1)
        lock_text = {None: ',', True: ',true', False: ',false'} if self.euler else None
        lock_rows = locks.tolist() if locks is not None else [None] * len(block.meta)
        lines = []
        append = lines.append
        for (topic, receive_ns, sec, nanosec, frame, child, label), vals, lock, problem in zip(
                block.meta, values.tolist(), lock_rows, problems, strict=True):
            stamp = '' if sec is None else sec * _NS + nanosec
            head = (f'{quoted.get(topic) or quote(topic)},{receive_ns},{stamp},'
                    f'{quoted.get(frame) or quote(frame)},'
                    f'{"" if child is None else quoted.get(child) or quote(child)},'
                    f'{quoted.get(label) or quote(label)},')
            if problem is None:
                body = value_format % tuple(vals)
                tail = (lock_text[lock] if lock_text else '') + ','
            else:
                body = empty
                tail = (',' if lock_text else '') + ',' + quote(problem)
            append(head + body + tail)
        if lines:
            lines.append('')
            self.stream.write('\n'.join(lines))

    def close(self):
        """Flush the output."""
        self.stream.flush()


class JsonTable:
    """
    JSON Lines output: one object per orientation, keys as the CSV columns.

    Lines are formatted like the CSV rows: text fields through json.dumps once per distinct
    value, finite numbers as ``repr`` (valid JSON), times as integers.
    """

    def __init__(self, stream, names, euler, precision=None):
        self.stream = stream
        self.euler = euler
        self.precision = precision
        self.value_format = ', '.join(f'{json.dumps(name)}: %r' for name in names)
        self.empty = ', '.join(f'{json.dumps(name)}: null' for name in names)
        self.dumped = {}

    def _dump(self, text):
        dumped = self.dumped.get(text)
        if dumped is None:
            dumped = self.dumped[text] = json.dumps(text)
        return dumped

    def write(self, block, values, locks, problems):
        """Write one converted block."""
        dump = self._dump
        dumped = self.dumped
        value_format = self.value_format
        precision = self.precision
        lock_text = {None: ', "gimbal_lock": null', True: ', "gimbal_lock": true',
                     False: ', "gimbal_lock": false'} if self.euler else None
        lock_rows = locks.tolist() if locks is not None else [None] * len(block.meta)
        lines = []
        append = lines.append
        for (topic, receive_ns, sec, nanosec, frame, child, label), vals, lock, problem in zip(
                block.meta, values.tolist(), lock_rows, problems, strict=True):
            stamp = 'null' if sec is None else sec * _NS + nanosec
            head = (f'{{"topic": {dumped.get(topic) or dump(topic)}, "receive_time_ns": '
                    f'{receive_ns}, "stamp_ns": {stamp}, '
                    f'"frame_id": {dumped.get(frame) or dump(frame)}, "child_frame_id": '
                    f'{"null" if child is None else dumped.get(child) or dump(child)}, '
                    f'"field": {dumped.get(label) or dump(label)}, ')
            if problem is None:
                if precision is not None:
                    vals = [round(v, precision) + 0.0 for v in vals]
                body = value_format % tuple(vals)
                tail = (lock_text[lock] if lock_text else '') + ', "problem": null}'
            else:
                body = self.empty
                tail = (lock_text[None] if lock_text else '') + f', "problem": {dump(problem)}}}'
            append(head + body + tail)
        if lines:
            lines.append('')
            self.stream.write('\n'.join(lines))

    def close(self):
        """Flush the output."""
        self.stream.flush()
