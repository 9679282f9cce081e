"""
Open a recording, choose its orientation topics and read their quaternions.

A recording is a rosbag2 directory with ``metadata.yaml`` and ``.mcap`` or ``.db3`` files, a
bare ``.mcap`` (or ``.db3``) file, or a ROS 1 ``.bag`` file; rosbags reads them all. Message
types are deserialised with rosbags' ROS 2 Jazzy typestore (ROS 1: its Noetic typestore and
the ROS 1 serialisation); types it does not know (custom messages) are registered from the
definitions the bag stores (rosbag2 records them since Iron, rosbags' writer always does, ROS 1
always did). An MCAP recording whose summary is missing or broken (a crashed recorder, a file
cut short) is read front to back up to the damage (:mod:`rot_convert.bag.mcap_stream`), as is a
directory of MCAP files without ``metadata.yaml``.

Every ``geometry_msgs/msg/Quaternion`` inside a type is an orientation (found by
:func:`rot_convert.orientations.fields.quaternion_paths`, read by
:class:`rot_convert.orientations.reader.Reader`, as in the node and echo). Each orientation read
gives one row: the topic, the bag receive time, the header nearest to the quaternion (the
message's own, or the element's for sequences of stamped types such as
``tf2_msgs/msg/TFMessage.transforms[]``), the field path with indices (``poses[2].orientation``)
and (x, y, z, w).
"""

from dataclasses import dataclass, field
from fnmatch import fnmatchcase
from pathlib import Path
import re
import struct

from rosbags.interfaces import MessageDefinitionFormat
from rosbags.rosbag1 import Reader as Reader1, ReaderError as Reader1Error
from rosbags.rosbag2 import Reader, ReaderError
from rosbags.serde import SerdeError
from rosbags.typesys import (
    get_types_from_idl,
    get_types_from_msg,
    get_typestore,
    Stores,
    TypesysError,
)
from rosbags.typesys.base import Nodetype

from rot_convert.bag.mcap_stream import DamageError, McapStream
from rot_convert.orientations.fields import Field, normalise_type, quaternion_paths
from rot_convert.orientations.reader import reader_for

#: Errors rosbags and its storage back-ends raise when opening a file that is not a readable
#: bag (reading messages turns every error of the reader into :class:`CorruptBagError`).
try:
    import apsw
    _STORAGE_ERRORS = (ReaderError, Reader1Error, SerdeError, OSError, OverflowError,
                       struct.error, apsw.Error)
except ImportError:  # apsw comes with rosbags; without it sqlite3 bags cannot be read at all
    _STORAGE_ERRORS = (ReaderError, Reader1Error, SerdeError, OSError, OverflowError,
                       struct.error)


class BagError(Exception):
    """Bad input (not a bag, no such topic, no orientation, truncated file): exit code 2."""


class CorruptBagError(BagError):
    """The bag's data cannot be read past some message (a truncated or damaged file)."""


def typestore_fields_of(typestore):
    """
    Return a ``fields_of(type_name)`` for :func:`quaternion_paths` over a rosbags typestore.

    Raises KeyError naming the type when the typestore has no definition for it.
    """
    def fields_of(type_name):
        try:
            _, fields = typestore.fielddefs[type_name]
        except KeyError:
            raise KeyError(f'no definition of message type {type_name}') from None
        out = []
        for name, (kind, detail) in fields:
            if kind == Nodetype.NAME:
                out.append(Field(name, normalise_type(detail), False))
            elif kind in (Nodetype.ARRAY, Nodetype.SEQUENCE):
                (element_kind, element), _ = detail
                nested = normalise_type(element) if element_kind == Nodetype.NAME else None
                out.append(Field(name, nested, True))
            else:
                out.append(Field(name, None, False))
        return out
    return fields_of


def _bag_types(connections):
    """Return the rosbags type dictionary of the definitions stored in the bag."""
    types = {}
    for connection in connections:
        msgdef = connection.msgdef
        try:
            if msgdef.format == MessageDefinitionFormat.MSG:
                types.update(get_types_from_msg(msgdef.data, connection.msgtype))
            elif msgdef.format == MessageDefinitionFormat.IDL:
                separator = '=' * 80 + '\n'
                parts = msgdef.data.split(separator)[1:] or [msgdef.data]
                for part in parts:
                    idl = part.split('\n', 1)[1] if part.startswith('IDL: ') else part
                    types.update(get_types_from_idl(idl))
        except TypesysError:
            continue  # that topic's type stays unknown; choosing it says so
    return types


@dataclass
class Topic:
    """A topic chosen for conversion: its name, type, connections and field readers (Reader)."""

    name: str
    msgtype: str
    connections: list
    readers: list = field(default_factory=list)

    @property
    def one_per_message(self):
        """Return whether each message holds exactly one orientation (one simple path)."""
        return len(self.readers) == 1 and self.readers[0].simple


class Bag:
    """
    A recording opened for reading; use as a context manager.

    Attributes after opening: ``connections`` (rosbags connections), ``typestore``,
    ``fields_of``, ``deserialise`` (``(raw, msgtype) -> message``), ``storage`` ('mcap',
    'sqlite3' or 'ros1'), ``message_count``, and ``damage``: None, or a sentence saying what is
    wrong with a recording that is read only up to some point (an MCAP file without its summary
    and footer, cut short or corrupt; a directory without metadata.yaml), which
    :meth:`messages` then reaches as :class:`CorruptBagError`; ``repair`` then says how to
    repair it.
    """

    def __init__(self, path):
        self.path = Path(path)
        self.reader = None
        self.streams = None
        self.typestore = None
        self.fields_of = None
        self.deserialise = None
        self.connections = []
        self.storage = None
        self.message_count = 0
        self.damage = None
        self.repair = None

    @property
    def start_ns(self):
        """Return the bag's first receive time (ns), or None when it has no message."""
        if self.streams is not None:
            starts = [s.start_ns for s in self.streams if s.start_ns is not None]
            return min(starts) if starts else None
        if self.reader is None or not self.message_count:
            return None
        return self.reader.start_time

    @property
    def ros1(self):
        """Return whether the recording is a ROS 1 bag (read with rosbags' rosbag1 reader)."""
        return self.storage == 'ros1'

    def __enter__(self):
        path = self.path
        try:
            self._open(path)
        except OSError as exc:
            self.__exit__()
            raise BagError(f'{path}: cannot read: {exc.strerror or exc}') from None
        except BaseException:
            self.__exit__()
            raise
        ros1 = self.ros1
        store = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_JAZZY)
        extra = {name: fields for name, fields in _bag_types(self.connections).items()
                 if name not in store.fielddefs}
        if extra:
            try:
                store.register(extra)
            except TypesysError as exc:
                self.__exit__()
                raise BagError(f'{path}: the message definitions stored in the bag do not '
                               f'parse ({exc})') from None
        self.typestore = store
        self.deserialise = store.deserialize_ros1 if ros1 else store.deserialize_cdr
        self.fields_of = typestore_fields_of(store)
        return self

    def _open(self, path):
        if not path.exists():
            raise BagError(f'{path}: no such file or directory')
        if path.is_dir():
            files = sorted(path.iterdir())  # PermissionError: an unreadable directory
            if not (path / 'metadata.yaml').is_file():
                mcaps = _storage_files(files, '.mcap')
                if mcaps:
                    self._open_streams(mcaps, f'{path} has no metadata.yaml (a recording '
                                              'that was not closed)')
                    return
                raise BagError(f'{path} is not a rosbag2 recording: the directory has no '
                               'metadata.yaml (give the directory ros2 bag record made, or a '
                               'bare .mcap file)' + (
                                   '; `ros2 bag reindex` rebuilds metadata.yaml' if
                                   _storage_files(files, '.db3') else ''))
        elif _is_ros1(path):
            self._open_ros1(path)
            return
        elif path.suffix not in ('.mcap', '.db3'):
            raise BagError(f'{path} is not a rosbag2 recording: expected a directory with '
                           'metadata.yaml, a .mcap or .db3 file, or a ROS 1 .bag file')
        elif path.stat().st_size == 0:
            raise BagError(f'{path} is empty (0 bytes)')
        try:
            self.reader = Reader(path)
            self.reader.open()
        except (*_STORAGE_ERRORS, KeyError, TypeError, ValueError) as exc:
            self.reader = None
            problem = f'{type(exc).__name__}: {exc}'
            mcaps = _mcap_files(path)
            if mcaps:
                self._open_streams(mcaps, None, problem)
                return
            sqlite = '' if self._storage_name() != 'sqlite3' else (
                "; the sqlite3 shell's `.recover` command salvages what is left of a damaged "
                '.db3 file')
            raise BagError(f'{path}: cannot read the bag: it is truncated or corrupt, or not a '
                           f'rosbag2 recording ({problem}){sqlite}') from None
        self.connections = list(self.reader.connections)
        self.message_count = self.reader.message_count
        self.storage = self._storage_name()

    def _open_ros1(self, path):
        try:
            self.reader = Reader1(path)
            self.reader.open()
        except (*_STORAGE_ERRORS, KeyError, TypeError, ValueError) as exc:
            self.reader = None
            raise BagError(f'{path}: cannot read the ROS 1 bag ({type(exc).__name__}: {exc}); '
                           "an unindexed bag is repaired with ROS 1's `rosbag reindex`") from None
        self.connections = list(self.reader.connections)
        self.message_count = self.reader.message_count
        self.storage = 'ros1'

    def _open_streams(self, files, note, problem=None):
        """Read ``files`` (MCAP) front to back (their summary is missing or unreadable)."""
        streams = [McapStream(f).scan() for f in files]
        if note is None and streams[0].damage is not None and streams[0].damage.offset == 0:
            raise BagError(f'{self.path}: cannot read the bag: it is truncated or corrupt, or '
                           f'not a rosbag2 recording ({problem})')  # not MCAP at all
        if note is None and all(s.damage is None for s in streams):
            # Every record reads, up to a footer: rosbags refused the summary or the index.
            note = f'its summary or index does not read ({problem})'
        self.streams = []
        found = []
        for stream in streams:  # up to the first damage: later files are not read
            self.streams.append(stream)
            if stream.damage is not None:
                found.append(f'{stream.path} is damaged {stream.damage}')
                break
        if not any(s.connections for s in self.streams):
            detail = '; '.join(found) or note
            raise BagError(f'{self.path}: nothing readable before the damage ({detail}). '
                           f'{_repair(self.path, self.streams[-1].path)}')
        by_key = {}
        self.connections = []
        for stream in self.streams:
            for c in stream.connections:
                key = (c.topic, c.msgtype)
                if key not in by_key:
                    by_key[key] = c._replace(id=len(by_key) + 1, msgcount=0, owner=self)
                    self.connections.append(by_key[key])
                kept = by_key[key]
                by_key[key] = kept._replace(msgcount=kept.msgcount + c.msgcount)
        self.connections = [by_key[(c.topic, c.msgtype)] for c in self.connections]
        self._ids = {(number, c.id): by_key[(c.topic, c.msgtype)]
                     for number, stream in enumerate(self.streams) for c in stream.connections}
        self.message_count = sum(s.message_count for s in self.streams)
        self.storage = 'mcap'
        self.damage = '; '.join([*([note] if note else []), *found])
        self.repair = _repair(self.path, self.streams[-1].path)

    def __exit__(self, *exc_info):
        if self.reader is not None:
            reader, self.reader = self.reader, None
            try:
                reader.close()
            except (ReaderError, Reader1Error):
                pass  # 'Reader is not open': Ctrl-C came while opening, which is what is told
        return False

    def _storage_name(self):
        if self.path.is_dir():
            names = {p.suffix for p in self.path.iterdir()}
            return 'sqlite3' if '.db3' in names and '.mcap' not in names else 'mcap'
        return 'sqlite3' if self.path.suffix == '.db3' else 'mcap'

    def topics(self):
        """Return {topic name: message type} of the bag, sorted by name."""
        return {c.topic: c.msgtype for c in sorted(self.connections, key=lambda c: c.topic)}

    def orientation_paths(self, msgtype):
        """Return the orientation field paths of ``msgtype``; KeyError if it is unknown."""
        return quaternion_paths(msgtype, self.fields_of)

    def orientation_topics(self):
        """Return {topic: message type} of the topics whose type carries an orientation."""
        found = {}
        for topic, msgtype in self.topics().items():
            try:
                if self.orientation_paths(msgtype):
                    found[topic] = msgtype
            except (KeyError, ValueError):
                continue  # no definition of the type: it cannot be converted, nor listed
        return found

    def choose(self, names=None, field_path=None):
        """
        Return the :class:`Topic` list to convert: ``names``, or every orientation topic.

        ``field_path`` (as :class:`~rot_convert.orientations.fields.FieldPath` prints it, e.g.
        ``pose.pose.orientation`` or ``poses[].orientation``) keeps that one field. Raises
        :class:`BagError` for an absent topic, a type without orientation, an unknown type or
        an absent field.
        """
        topics = self.topics()
        with_orientation = self.orientation_topics()
        listing = ', '.join(f'{t} ({m})' for t, m in with_orientation.items()) or 'none'
        if names:
            chosen = []
            for name in names:
                if is_glob(name):  # a glob selects among the orientation topics
                    matched = [t for t in with_orientation if fnmatchcase(t, name)]
                    if not matched:
                        raise BagError(f'--topic {name} matches no topic with an orientation '
                                       f'in {self.path}; topics with an orientation: '
                                       f'{listing}')
                    chosen.extend(matched)
                elif name not in topics:
                    raise BagError(f'topic {name} is not in {self.path}; topics with an '
                                   f'orientation: {listing}')
                else:
                    chosen.append(name)
            chosen = list(dict.fromkeys(chosen))
        else:
            chosen = list(with_orientation)
            if not chosen:
                every = ', '.join(f'{t} ({m})' for t, m in topics.items()) or 'none'
                raise BagError(f'no topic in {self.path} carries an orientation '
                               f'(geometry_msgs/msg/Quaternion); its topics: {every}')
        result = []
        for name in chosen:
            msgtype = topics[name]
            try:
                paths = self.orientation_paths(msgtype)
            except KeyError as exc:
                raise BagError(f'topic {name}: {exc.args[0]}, neither in the bag nor in '
                               "rosbags' ROS 2 Jazzy types") from None
            if not paths:
                raise BagError(f'topic {name} ({msgtype}) has no orientation (no '
                               f'geometry_msgs/msg/Quaternion field); topics with an '
                               f'orientation: {listing}')
            if field_path is not None:
                wanted = [p for p in paths if str(p) == field_path]
                if not wanted:
                    raise BagError(f'topic {name} ({msgtype}) has no field {field_path}; its '
                                   f'orientations: {", ".join(str(p) for p in paths)}')
                paths = wanted
            connections = [c for c in self.connections if c.topic == name]
            readers = [reader_for(msgtype, p, self.fields_of) for p in paths]
            result.append(Topic(name, msgtype, connections, readers))
        return result

    def messages(self, connections=(), start=None, stop=None):
        """
        Return an iterator of ``(connection, receive time ns, raw bytes)`` in time order.

        ``start``, ``stop``: only messages received at ``start <= t < stop`` (ns; None: no
        bound).

        rosbags raises on a damaged file while iterating; the caller turns that into
        :class:`CorruptBagError` (the bag tool's read loop does, without a wrapper per message).
        A recording read as a stream (:attr:`damage` is set) raises CorruptBagError where the
        damage is.
        """
        if self.streams is None:
            return self.reader.messages(connections=list(connections), start=start, stop=stop)
        return self._stream_messages(list(connections) or self.connections, start, stop)

    def _stream_messages(self, connections, start=None, stop=None):
        if start is not None or stop is not None:
            low = -1 if start is None else start
            high = float('inf') if stop is None else stop
            for item in self._stream_messages(connections):
                if low <= item[1] < high:
                    yield item
            return
        wanted = {(c.topic, c.msgtype) for c in connections}
        for number, stream in enumerate(self.streams):
            mine = [c for c in stream.connections if (c.topic, c.msgtype) in wanted]
            ids = self._ids
            try:
                for connection, receive_ns, raw in stream.messages(mine):
                    yield ids[(number, connection.id)], receive_ns, raw
            except DamageError as damage:
                raise CorruptBagError(f'{stream.path} is damaged {damage}') from None
            except OSError as exc:
                raise CorruptBagError(f'{stream.path}: {exc.strerror or exc}') from None


def is_glob(text):
    """Return whether ``text`` (a --topic) is a glob (``*``, ``?`` or ``[``)."""
    return any(c in text for c in '*?[')


def _is_ros1(path):
    """Return whether ``path`` is a file that starts as a ROS 1 bag does."""
    if path.suffix == '.bag':
        return True
    try:
        with path.open('rb') as stream:
            return stream.read(13) == b'#ROSBAG V2.0\n'
    except OSError:
        return False


def _number_key(path):
    """Sort ``rec_2.mcap`` before ``rec_10.mcap``."""
    return [int(part) if part.isdigit() else part for part in re.split(r'(\d+)', path.name)]


def _storage_files(files, suffix):
    return sorted((f for f in files if f.suffix == suffix and f.is_file()), key=_number_key)


def _mcap_files(path):
    """Return the MCAP files to read as streams for ``path``, or [] (not an MCAP recording)."""
    if path.is_file():
        return [path] if path.suffix == '.mcap' else []
    metadata = path / 'metadata.yaml'
    try:
        text = metadata.read_text(encoding='utf-8', errors='replace')
    except OSError:
        return []
    storage = re.search(r'storage_identifier:\s*[\'"]?(\w+)', text)
    compression = re.search(r'compression_mode:\s*[\'"]?(\w+)', text)
    if storage is None or storage.group(1) != 'mcap' or (
            compression is not None and compression.group(1).lower() not in ('none', '')):
        return []
    named = [path / Path(name).name
             for name in re.findall(r'^\s*-\s*[\'"]?([^\s\'":]+\.mcap)', text, re.M)]
    if any(not p.is_file() for p in named):
        return []  # a file the metadata names is missing: rosbags says which
    return list(dict.fromkeys(named)) or _storage_files(list(path.iterdir()), '.mcap')


def _repair(bag, damaged_file):
    """Return how to repair a damaged MCAP recording."""
    text = (f'To repair: `mcap recover {damaged_file} -o FIXED.mcap` (the mcap command-line '
            'tool) rewrites the file with its summary and index')
    if bag.is_dir():
        text += (f"; `ros2 bag reindex {bag}` rebuilds the directory's metadata.yaml from "
                 'its files')
    return text + '.'
