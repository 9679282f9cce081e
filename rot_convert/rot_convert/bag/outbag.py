"""
Write a new bag: every input message unchanged, plus the outputs the converter node publishes.

The output is a rosbag2 directory (metadata version 9, as rosbags writes it and ROS 2 Jazzy's
``ros2 bag play`` reads it). It keeps what was recorded:

- the storage the input's metadata names (``storage_identifier``; a bare file: its format),
  whatever the file names' suffixes;
- the compression: rosbag2's ``compression_mode`` ``file`` or ``message`` (zstd), and MCAP chunk
  compression (zstd or lz4) as the input's chunks have it;
- per input topic: the messages byte for byte with their receive times, and the topic's type
  name, definition text (with its comments) and type hash exactly as recorded: a topic recorded
  without hash (ROS 2 Foxy or Humble, bare MCAP files) gets none, and a topic recorded without
  definition (Foxy and Humble sqlite3) gets none either, never rosbags' Jazzy definition of that
  type (whose fields may differ: Jazzy's sensor_msgs/Range has a ``variance`` Humble's lacks);
  and its QoS profiles.

For each valid orientation the node's outputs are added at the same receive time, with rosbags'
ROS 2 Jazzy definitions:

- ``<series>/quaternion`` (geometry_msgs/msg/QuaternionStamped): canonical unit quaternion
  (w >= 0);
- ``<series>/euler`` (geometry_msgs/msg/Vector3Stamped): the three angles of ``--to-convention``
  in its order, radians or ``--degrees``;
- ``<series>/rodrigues`` (Vector3Stamped): the Gibbs vector, skipped for a rotation of 180
  degrees, which has none (as the node skips it);
- ``<series>/rotation_vector`` (Vector3Stamped): axis * angle, radians or ``--degrees``.

``<series>`` (:meth:`OutBag.series_topic`) is the topic itself for a type with one orientation
per message (``/imu/euler``); one per transform for transforms in sequences (TFMessage):
``<topic>/<parent>/<child>`` (``/tf/odom/base_link/euler``, wherever the transform sits in its
message), with each frame name made a valid topic token (:func:`frame_token`) and ``_2``,
``_3``, ... appended to a name already taken by another pair; for other types with several
orientations per message (a PoseArray) one per field path with indices:
``<topic>/poses_2/orientation``. The header is the nearest header of the orientation, copied; a
type without one gets the receive time as stamp and an empty frame_id. Invalid orientations
publish nothing (as in the node). With ``--continuous`` the quaternion, euler and
rotation_vector outputs are continuous per series, as the node's ``continuous`` parameter makes
them.
"""

from pathlib import Path
import re
import shutil

import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer, WriterError
from rosbags.rosbag2.enums import CompressionFormat, CompressionMode
from rosbags.rosbag2.storage_sqlite3 import Sqlite3Reader
from rosbags.typesys import get_typestore, Stores

from rot_convert.bag.blocks import Continuity, convert_block
from rot_convert.bag.source import BagError
from rot_convert.core.representations import takes_convention, takes_degrees
from rot_convert.orientations import topics as node_topics
from rot_convert.orientations.reader import NS

#: The node's outputs this tool writes (those without a position), in the node's order, with
#: the core representation of each; from the node's topic table.
OUTPUTS = {t.name: t.representation for t in node_topics.OUTPUTS if not t.carries_position}
_TYPES = {t.name: t.type_name for t in node_topics.OUTPUTS}
_INDEX = re.compile(r'\[(\d+)\]')
_NOT_TOKEN = re.compile(r'[^A-Za-z0-9_]')


def label_topic(label):
    """Return the topic name part of a field label: ``poses[2].orientation`` -> ``poses_2/...``."""
    return _INDEX.sub(r'_\1', label).replace('[]', '').replace('.', '/')


def frame_token(frame):
    """
    Return ``frame`` as one valid ROS topic name token.

    Leading and trailing ``/`` are dropped, every other character that is not a letter, digit
    or underscore becomes ``_`` (``robot1/base_link`` -> ``robot1_base_link``), a leading digit
    gets a ``_`` before it, and an empty name is ``_``.
    """
    text = _NOT_TOKEN.sub('_', frame.strip('/'))
    if not text:
        return '_'
    return '_' + text if text[0].isdigit() else text


class _NoHash(str):
    """An empty type hash that rosbags' writer accepts (it asserts a hash is given)."""

    def __bool__(self):
        return True


def _storages(reader):
    """Return the per-file storage readers of an open rosbags Reader (none for other readers)."""
    storage = getattr(reader, 'storage', None)
    if storage is None:
        return []
    return getattr(storage, 'storages', None) or [storage]


def recorded_storage(bag):
    """
    Return ``'sqlite3'`` or ``'mcap'``: the storage of the bag's files as its reader opened them.

    rosbags opens a rosbag2 directory's files with the plugin its metadata's
    ``storage_identifier`` names, a bare file by its format; a reader without those details
    falls back to ``bag.storage``.
    """
    parts = _storages(bag.reader)
    if not parts:
        return bag.storage
    return 'sqlite3' if isinstance(parts[0], Sqlite3Reader) else 'mcap'


def recorded_compression(reader):
    """
    Return ``(rosbag2 compression mode, MCAP chunk compression)`` of an open rosbags Reader.

    The mode is ``'file'``, ``'message'`` or None (rosbag2 compresses with zstd only); the chunk
    compression is ``'zstd'``, ``'lz4'`` or None, the one most chunks use.
    """
    mode = (getattr(reader, 'compression_mode', None) or '').lower() or None
    counts = {}
    for part in _storages(reader):
        for chunk in getattr(part, 'chunks', ()):
            if chunk.compression:
                counts[chunk.compression] = counts.get(chunk.compression, 0) + 1
    chunks = max(counts, key=counts.get) if counts else None
    return (mode if mode in ('file', 'message') else None), chunks


class OutBag:
    """A new bag being written from an input bag; use :meth:`write_block`, then :meth:`close`."""

    def __init__(self, path, bag, topics, outputs, convention=None, degrees=False,
                 continuous=False):
        self.path = Path(path)
        if self.path.exists():
            raise BagError(f'{self.path} exists already; --write makes a new bag and never '
                           'overwrites')
        if self.path.resolve() == bag.path.resolve():
            raise BagError('--write must name a new bag, not the input')
        self.convention = convention
        self.degrees = degrees
        self.outputs = list(outputs)
        self.continuity = {
            output: Continuity(OUTPUTS[output],
                               convention if takes_convention(OUTPUTS[output]) else None,
                               degrees and takes_degrees(OUTPUTS[output]))
            for output in self.outputs
            if continuous and output in node_topics.CONTINUOUS_OUTPUTS}
        self.topics = {t.name: t for t in topics}
        self.existing = set(bag.topics())
        self.types = get_typestore(Stores.ROS2_JAZZY)
        self.storage = recorded_storage(bag)
        plugin = StoragePlugin.SQLITE3 if self.storage == 'sqlite3' else StoragePlugin.MCAP
        self.writer = Writer(self.path, version=9, storage_plugin=plugin)
        self.compression = recorded_compression(bag.reader)
        mode, chunks = self.compression
        if mode is not None:
            self.writer.set_compression(CompressionMode[mode.upper()], CompressionFormat.ZSTD)
        elif chunks is not None and self.storage == 'mcap':
            self.writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        try:
            self.writer.open()
        except (WriterError, OSError) as exc:
            raise BagError(f'--write {self.path}: {exc}') from None
        if mode is None and chunks == 'lz4' and self.storage == 'mcap':
            # rosbags' MCAP writer compresses chunks with zstd only; lz4 is its reader's other
            # codec (lz4 comes with rosbags). The chunk records name the codec they use.
            from lz4.frame import compress
            self.writer.storage.compression = 'lz4'
            self.writer.storage.compressor = compress
        try:
            self._copy_connections(bag)
        except BaseException:
            self.discard()
            raise
        self.qos = {t.name: t.connections[0].ext.offered_qos_profiles for t in topics}
        self.created = {}
        self.named = {}
        self.bases = {}
        self.classes = {name: self.types.types[name] for name in (
            'geometry_msgs/msg/QuaternionStamped', 'geometry_msgs/msg/Vector3Stamped',
            'geometry_msgs/msg/Quaternion', 'geometry_msgs/msg/Vector3', 'std_msgs/msg/Header',
            'builtin_interfaces/msg/Time')}

    def _copy_connections(self, bag):
        self.copies = {}
        added = {}
        for connection in bag.connections:
            ext = connection.ext
            key = (connection.topic, connection.msgtype, ext.serialization_format,
                   repr(ext.offered_qos_profiles))
            if key not in added:
                added[key] = self._copy_connection(bag, connection)
            self.copies[connection.id] = added[key]

    def _copy_connection(self, bag, connection):
        """Add ``connection`` to the output with its recorded type, definition and hash."""
        ext = connection.ext
        digest = connection.digest or ''
        copy = self.writer.add_connection(
            connection.topic, connection.msgtype, msgdef=connection.msgdef.data,
            rihs01=digest or _NoHash(), serialization_format=ext.serialization_format,
            offered_qos_profiles=ext.offered_qos_profiles)
        if not digest:  # recorded without hash: metadata.yaml gets none either
            index = self.writer.connections.index(copy)
            copy = self.writer.connections[index] = copy._replace(digest='')
        if not connection.msgdef.data and self.storage == 'sqlite3':
            # Recorded without definition (Foxy, Humble): rosbags' writer stores an empty
            # ros2msg one, which readers take for an empty type; store none, as recorded.
            self.writer.storage.cursor.execute(
                'DELETE FROM message_definitions WHERE topic_type = ? AND '
                "encoded_message_definition = ''", (connection.msgtype,))
        return copy

    def series_topic(self, row):
        """Return the output topic name (without ``/<output>``) of ``row``'s series."""
        topic = self.topics[row.topic]
        if topic.one_per_message:
            return row.topic
        root = row.topic.rstrip('/')
        if row.child_frame_id is None:
            return f'{root}/{label_topic(row.field)}'
        key = row.series
        base = f'{root}/{frame_token(row.frame_id)}/{frame_token(row.child_frame_id)}'
        if len(topic.readers) > 1:
            base += '/' + label_topic(key[3])
        name, number = base, 1
        while self.bases.setdefault(name, key) != key:  # taken by another frame pair
            number += 1
            name = f'{base}_{number}'
        return name

    def _output_connection(self, row, output):
        key = (row.series, output)
        connection = self.created.get(key)
        if connection is None:
            name = f'{self.series_topic(row).rstrip("/")}/{output}'
            if name in self.existing:
                raise BagError(f'--write: output topic {name} is already a topic of the input '
                               'bag')
            connection = self.named.get(name)  # e.g. /imu/euler for an Imu of two frames
            if connection is None:
                connection = self.named[name] = self.writer.add_connection(
                    name, _TYPES[output], typestore=self.types,
                    offered_qos_profiles=self.qos[row.topic])
            self.created[key] = connection
        return connection

    def write_block(self, block, quaternions, problems):
        """Write a block's input messages, each followed by its outputs."""
        classes = self.classes
        time_cls = classes['builtin_interfaces/msg/Time']
        header_cls = classes['std_msgs/msg/Header']
        vector_cls = classes['geometry_msgs/msg/Vector3']
        quaternion_cls = classes['geometry_msgs/msg/Quaternion']
        vector_stamped = classes['geometry_msgs/msg/Vector3Stamped']
        quaternion_stamped = classes['geometry_msgs/msg/QuaternionStamped']
        serialise = self.types.serialize_cdr
        values = {}
        for output in self.outputs:
            representation = OUTPUTS[output]
            converted = convert_block(
                quaternions, list(problems), representation,
                self.convention if takes_convention(representation) else None,
                self.degrees and takes_degrees(representation))
            if output in self.continuity:
                self.continuity[output].apply(block.meta, converted, problems)
            values[output] = converted.tolist()
            values[output + ' ok'] = np.isfinite(converted).all(axis=1).tolist()
        write = self.writer.write
        for connection, receive_ns, raw, first, end in block.messages:
            write(self.copies[connection.id], receive_ns, raw)
            for row in range(first, end):
                if problems[row] is not None:
                    continue
                meta = block.meta[row]
                sec, nanosec, frame = meta.sec, meta.nanosec, meta.frame_id
                if sec is None:
                    sec, nanosec = divmod(receive_ns, NS)
                header = header_cls(stamp=time_cls(sec=sec, nanosec=nanosec), frame_id=frame)
                for output in self.outputs:
                    if not values[output + ' ok'][row]:
                        continue  # e.g. no Gibbs vector at 180 degrees: that output skipped
                    v = values[output][row]
                    if output == 'quaternion':
                        msg = quaternion_stamped(header=header, quaternion=quaternion_cls(
                            x=v[0], y=v[1], z=v[2], w=v[3]))
                    else:
                        msg = vector_stamped(header=header,
                                             vector=vector_cls(x=v[0], y=v[1], z=v[2]))
                    out = self._output_connection(meta, output)
                    write(out, receive_ns, serialise(msg, _TYPES[output]))

    def close(self):
        """Finish the bag (writes metadata.yaml)."""
        self.writer.close()

    def discard(self):
        """Close and delete the partly written bag (after an error)."""
        try:
            self.writer.close()
        except (WriterError, OSError):
            pass  # it is deleted next; a failing close changes nothing
        shutil.rmtree(self.path, ignore_errors=True)
