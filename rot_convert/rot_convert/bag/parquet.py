"""
Converted rows as Arrow record batches: ``--parquet`` and :func:`rot_convert.bag.convert_bag`.

The columns are those of the CSV table (:mod:`rot_convert.bag.table`) with a ``bag`` column
first, typed:

- ``bag``, ``topic``, ``frame_id``, ``child_frame_id``, ``field``, ``problem``: strings,
  dictionary-encoded (``child_frame_id`` and ``problem`` are null where the CSV cell is empty);
- ``receive_time_ns``, ``stamp_ns``: int64 nanoseconds since the epoch (``stamp_ns`` null
  without a header);
- ``x_m``, ``y_m``, ``z_m`` (``--with-position``) and the values: float64 (null for a row with
  a problem, as the CSV cells are empty; a position is NaN where the type has none);
- ``gimbal_lock`` (Euler only): bool, null for a row with a problem.

pyarrow is an optional dependency of the bag tool (``pip install pyarrow``): :func:`require`
says so when it is missing.
"""

import numpy as np

from rot_convert.bag.positions import POSITION_NAMES
from rot_convert.bag.source import BagError

#: Rows gathered before a Parquet row group is written (bounds memory; about 10 MB of columns).
ROW_GROUP = 65536
_NS = 1_000_000_000


def require(option='--parquet'):
    """Return the pyarrow module; BagError (exit 2) naming ``pip install pyarrow`` if absent."""
    try:
        import pyarrow
        import pyarrow.parquet  # noqa: F401 - the Parquet writer is a separate module
    except ImportError:
        raise BagError(f'{option} needs pyarrow, which is not installed: pip install pyarrow '
                       '(pinned in requirements/tools.txt)') from None
    return pyarrow


def schema(names, euler, positions=False):
    """Return the Arrow schema of the rows (value ``names``, gimbal_lock for Euler)."""
    pa = require()
    text = pa.dictionary(pa.int32(), pa.string())
    fields = [pa.field('bag', text, nullable=False), pa.field('topic', text, nullable=False),
              pa.field('receive_time_ns', pa.int64(), nullable=False),
              pa.field('stamp_ns', pa.int64()), pa.field('frame_id', text, nullable=False),
              pa.field('child_frame_id', text), pa.field('field', text, nullable=False)]
    value_names = [*(POSITION_NAMES if positions else ()), *names]
    fields += [pa.field(name, pa.float64()) for name in value_names]
    if euler:
        fields.append(pa.field('gimbal_lock', pa.bool_()))
    fields.append(pa.field('problem', text))
    return pa.schema(fields)


class Batches:
    """Turns converted blocks into record batches of :func:`schema`; :meth:`batch`."""

    def __init__(self, bag_name, names, euler, positions=False):
        self.pa = require()
        self.bag_name = str(bag_name)
        self.names = list(names)
        self.euler = euler
        self.positions = positions
        self.schema = schema(names, euler, positions)

    def _text(self, values, nullable):
        pa = self.pa
        array = pa.array(values, pa.string())
        if not nullable and array.null_count:
            raise ValueError('a text column holds a null')
        return array.dictionary_encode()

    def batch(self, block, values, problems, locks):
        """
        Return the record batch of one converted block.

        ``values`` (N, k): the positions (with ``positions``) then the values, per row.
        """
        pa = self.pa
        count = len(block.meta)
        if count:  # the fields of rot_convert.bag.blocks.Row, in its order
            topics, receive, secs, nanos, frames, children, fields = zip(*block.meta, strict=True)
        else:
            topics = receive = secs = nanos = frames = children = fields = ()
        stamps = [None if s is None else s * _NS + n for s, n in zip(secs, nanos, strict=True)]
        bad = np.array([p is not None for p in problems], dtype=bool)
        columns = [pa.DictionaryArray.from_arrays(pa.array(np.zeros(count, np.int32)),
                                                  pa.array([self.bag_name])),
                   self._text(topics, False), pa.array(receive, pa.int64()),
                   pa.array(stamps, pa.int64()), self._text(frames, False),
                   self._text(children, True), self._text(fields, False)]
        for column in np.asarray(values, dtype=float).reshape(count, -1).T:
            columns.append(pa.array(column, pa.float64(), mask=bad))
        if self.euler:
            columns.append(pa.array(np.asarray(locks, dtype=bool), pa.bool_(), mask=bad))
        columns.append(self._text(list(problems), True))
        return pa.RecordBatch.from_arrays(columns, schema=self.schema)


class ParquetTable:
    """``--parquet FILE``: the rows as one Parquet file, a row group per :data:`ROW_GROUP`."""

    def __init__(self, path, bag_name, names, euler, positions=False):
        self.batches = Batches(bag_name, names, euler, positions)
        self.pending = []
        self.rows = 0
        import pyarrow.parquet as pq
        self.writer = pq.ParquetWriter(str(path), self.batches.schema, compression='zstd')

    def write(self, block, values, locks, problems):
        """Add one converted block; write a row group when enough rows are gathered."""
        self.pending.append(self.batches.batch(block, values, problems, locks))
        self.rows += len(block.meta)
        if self.rows >= ROW_GROUP:
            self._flush()

    def _flush(self):
        if self.pending:
            pa = self.batches.pa
            self.writer.write_table(pa.Table.from_batches(self.pending), row_group_size=None)
        self.pending = []
        self.rows = 0

    def close(self):
        """Write what is left and the file's footer."""
        if self.writer is not None:
            self._flush()
            self.writer.close()
            self.writer = None


class ArrowTable:
    """The rows kept in memory as record batches (:func:`rot_convert.bag.convert_bag`)."""

    def __init__(self, bag_name, names, euler, positions=False):
        self.batches = Batches(bag_name, names, euler, positions)
        self.kept = []

    def write(self, block, values, locks, problems):
        """Keep one converted block."""
        self.kept.append(self.batches.batch(block, values, problems, locks))

    def close(self):
        """Nothing to flush."""

    def table(self):
        """Return every row as one pyarrow Table."""
        return self.batches.pa.Table.from_batches(self.kept, schema=self.batches.schema)

