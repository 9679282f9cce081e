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

``--parquet DIR --partition topic`` (:class:`ParquetDataset`) writes a Hive-partitioned
dataset instead: bag ``NAME``'s rows of topic ``T`` go to ``DIR/topic=E/NAME.parquet``, where
``E`` is ``T`` percent-encoded (:func:`partition_name`: every byte but ASCII letters, digits and
``-._~``, so ``/imu/data`` is ``topic=%2Fimu%2Fdata``), the files without the ``topic`` column,
which the directory names hold. Hive readers decode it back exactly (pyarrow's and pandas'
``partitioning='hive'``, DuckDB's ``hive_partitioning``).

pyarrow is an optional dependency of the bag tool (``pip install pyarrow``): :func:`require`
says so when it is missing.
"""

from pathlib import Path
from urllib.parse import quote

import numpy as np

from rot_convert.bag.positions import POSITION_NAMES
from rot_convert.bag.source import BagError

#: Rows gathered before a Parquet row group is written (bounds memory: about 1 MB of columns).
ROW_GROUP = 16384
_NS = 1_000_000_000
#: The column ``--partition`` splits the rows by (the only one offered).
PARTITION = 'topic'


def require(option='--parquet'):
    """Return the pyarrow module; BagError (exit 2) naming ``pip install pyarrow`` if absent."""
    try:
        import pyarrow
    except ImportError:
        raise BagError(f'{option} needs pyarrow, which is not installed: pip install pyarrow '
                       '(pinned in requirements/tools.txt)') from None
    return pyarrow


def _writer(path, schema):
    """
    Return a Parquet writer of ``schema`` to the file ``path``: zstd, format 2.6.

    The text columns (dictionary arrays) are written dictionary-encoded, the numbers plain: a
    dictionary tried on float64 values and ns times, nearly all distinct, costs CPU and a hash
    table per column until the writer gives it up.

    It is the Cython writer that ``pyarrow.parquet.ParquetWriter`` wraps, given the same
    settings: ``import pyarrow.parquet`` also loads ``pyarrow.fs`` and its S3, GCS, Azure and
    HDFS modules, about 8 MiB resident per process, which a local file does not need. That class
    is private to pyarrow (checked with the pinned version): any other pyarrow whose private
    module lacks it gets the public writer, with the same settings.
    """
    pa = require()
    try:
        from pyarrow._parquet import ParquetWriter
    except ImportError:
        from pyarrow.parquet import ParquetWriter
    text = [f.name for f in schema if pa.types.is_dictionary(f.type)]
    return ParquetWriter(str(path), schema, version='2.6', compression='zstd',
                         use_dictionary=text, write_statistics=True,
                         writer_engine_version='V2', data_page_version='1.0')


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
        self.dictionaries = {}

    def _text(self, name, values):
        """Return the dictionary array of a text column (None = null)."""
        pa = self.pa
        dictionary = self.dictionaries.setdefault(name, _Dictionary(pa))
        codes = dictionary.codes(values)
        valid = codes >= 0
        codes[~valid] = 0
        return pa.DictionaryArray.from_arrays(self._numbers(pa.int32(), codes, valid),
                                              dictionary.array())

    def _numbers(self, kind, values, valid=None, length=None):
        """
        Return the Arrow array of a numpy column, with a validity mask (True = not null).

        ``length``: the number of values, for bit-packed booleans.

        Built from the array's buffer: pa.array() on a numpy array would import pandas (when it
        is installed) to check for pandas types, costing half a second and 40 MB per process.
        """
        pa = self.pa
        data = np.ascontiguousarray(values)
        bits = None
        if valid is not None and not valid.all():
            bits = pa.py_buffer(np.packbits(valid, bitorder='little'))
        return pa.Array.from_buffers(kind, len(data) if length is None else length,
                                     [bits, pa.py_buffer(data)])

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
        # The common cases (every row stamped, no problem) are told by C-speed scans.
        if None not in secs:
            stamped = None
            stamps = np.array(secs, np.int64) * _NS + np.array(nanos, np.int64)
        else:
            stamped = np.array([s is not None for s in secs], dtype=bool)
            stamps = np.array([0 if s is None else s * _NS + n
                               for s, n in zip(secs, nanos, strict=True)], np.int64)
        good = None if problems.count(None) == count else np.array(
            [p is None for p in problems], dtype=bool)
        numbers = self._numbers
        text = self._text
        columns = [text('bag', (self.bag_name,) * count), text('topic', topics),
                   numbers(pa.int64(), np.array(receive, np.int64)),
                   numbers(pa.int64(), stamps, stamped), text('frame_id', frames),
                   text('child_frame_id', children), text('field', fields)]
        for column in np.asarray(values, dtype=float).reshape(count, -1).T:
            columns.append(numbers(pa.float64(), column, good))
        if self.euler:
            lock_bits = np.packbits(np.asarray(locks, dtype=bool), bitorder='little')
            columns.append(numbers(pa.bool_(), lock_bits, good, length=count))
        columns.append(text('problem', tuple(problems)))
        return pa.RecordBatch.from_arrays(columns, schema=self.schema)


class _Dictionary:
    """The distinct values of one text column, in order of appearance, and their codes."""

    def __init__(self, pa):
        self.pa = pa
        self.index = {None: -1}
        self.values = []
        self.built = None

    def codes(self, column):
        """Return the int32 codes of ``column``'s values (-1 for None), adding new ones."""
        index = self.index
        if column and column.count(column[0]) == len(column) and column[0] in index:
            return np.full(len(column), index[column[0]], np.int32)  # one value (C-speed test)
        try:
            return np.array([index[v] for v in column], np.int32)
        except KeyError:
            for value in column:
                if value not in index:
                    index[value] = len(self.values)
                    self.values.append(value)
                    self.built = None
            return np.array([index[v] for v in column], np.int32)

    def array(self):
        """Return the values as an Arrow string array, made from buffers (see _numbers)."""
        if self.built is None:
            pa = self.pa
            data = [v.encode('utf-8') for v in self.values]
            offsets = np.zeros(len(data) + 1, np.int32)
            np.cumsum([len(d) for d in data], out=offsets[1:])
            buffers = [None, pa.py_buffer(offsets), pa.py_buffer(b''.join(data))]
            self.built = pa.Array.from_buffers(pa.string(), len(data), buffers)
        return self.built


class ParquetTable:
    """``--parquet FILE`` (the command only): one Parquet file, a row group per ROW_GROUP rows."""

    def __init__(self, path, bag_name, names, euler, positions=False):
        self.batches = Batches(bag_name, names, euler, positions)
        self.pending = []
        self.rows = 0
        self.writer = _writer(path, self.batches.schema)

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

    def abandon(self):
        """Close the file unfinished (it is deleted next)."""
        if self.writer is not None:
            self.writer.close()
            self.writer = None


def partition_name(topic):
    """Return the Hive directory name of ``topic``'s rows: ``topic=`` and it percent-encoded."""
    return f'{PARTITION}={quote(topic, safe="")}'


class ParquetDataset:
    """
    ``--parquet DIR --partition topic`` (the command only): one Parquet file per topic.

    ``folder``: where ``topic=E/file_name`` files are made (the command's temporary folder).
    Row groups are written when ROW_GROUP rows are gathered over all topics, so memory does not
    grow with the number of topics.
    """

    def __init__(self, folder, file_name, bag_name, names, euler, positions=False):
        self.batches = Batches(bag_name, names, euler, positions)
        whole = self.batches.schema
        self.topic_index = whole.get_field_index(PARTITION)
        self.schema = whole.remove(self.topic_index)
        self.folder = Path(folder)
        self.file_name = file_name
        self.writers = {}  # topic -> its ParquetWriter
        self.pending = {}  # topic -> record batches not yet written
        self.rows = 0

    def write(self, block, values, locks, problems):
        """Add one converted block, split by topic; write row groups when enough are gathered."""
        count = len(block.meta)
        if not count:
            return
        batch = self.batches.batch(block, values, problems, locks)
        topics = batch.column(self.topic_index)
        batch = batch.remove_column(self.topic_index)
        codes = topics.indices.to_numpy()
        first = codes[0]
        if (codes == first).all():
            self._add(topics.dictionary[first].as_py(), batch)
        else:
            pa = self.batches.pa
            order = np.argsort(codes, kind='stable')  # each topic's rows together, in order
            batch = batch.take(pa.Array.from_buffers(pa.int64(), count,
                                                     [None, pa.py_buffer(order)]))
            sorted_codes = codes[order]
            starts = np.flatnonzero(np.diff(sorted_codes)) + 1
            bounds = [0, *starts.tolist(), count]
            for begin, end in zip(bounds, bounds[1:], strict=False):
                code = sorted_codes[begin]
                self._add(topics.dictionary[code].as_py(), batch.slice(begin, end - begin))
        self.rows += count
        if self.rows >= ROW_GROUP:
            self._flush()

    def _add(self, topic, batch):
        self.pending.setdefault(topic, []).append(batch)

    def _flush(self):
        pa = self.batches.pa
        for topic, batches in self.pending.items():
            writer = self.writers.get(topic)
            if writer is None:
                folder = self.folder / partition_name(topic)
                folder.mkdir(exist_ok=True)
                writer = self.writers[topic] = _writer(folder / self.file_name, self.schema)
            writer.write_table(pa.Table.from_batches(batches), row_group_size=None)
        self.pending = {}
        self.rows = 0

    def close(self):
        """Write what is left and every file's footer."""
        self._flush()
        self.abandon()

    def abandon(self):
        """Close every file (unfinished after an error: they are deleted next)."""
        writers, self.writers = self.writers, {}
        for writer in writers.values():
            writer.close()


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
