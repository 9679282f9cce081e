"""
Read a damaged MCAP file front to back, up to the damage.

rosbags' MCAP reader starts at the file's end (footer, summary, chunk index), so a file without
them opens not at all: a recording cut short by a crash (``ros2 bag record`` killed, a full
disk) or with a broken summary. The records themselves (schemas, channels, messages, chunks of
them) come first in the file and stand on their own; this module reads them in file order, as
the MCAP specification's stream reading does, until the first record that is cut short or does
not check out (a chunk whose CRC or size is wrong, a record running past the end of the file),
or until the summary section starts.

:class:`McapStream` gives rosbags :class:`~rosbags.interfaces.Connection` objects, so the rest
of the bag tool reads a damaged file as it reads an intact one; :attr:`McapStream.damage` says
where reading stops and why. Decompression (zstd, lz4) and the CRC check are rosbags' own.
"""

from pathlib import Path
import struct

from rosbags.interfaces import (
    Connection,
    ConnectionExtRosbag2,
    MessageDefinition,
    MessageDefinitionFormat,
)
from rosbags.rosbag2 import ReaderError
from rosbags.rosbag2.metadata import parse_qos
from rosbags.rosbag2.storage_mcap import decompress

MAGIC = b'\x89MCAP0\r\n'
_HEADER, _FOOTER, _SCHEMA, _CHANNEL, _MESSAGE, _CHUNK, _DATA_END = 1, 2, 3, 4, 5, 6, 15
_FORMATS = {'ros2msg': MessageDefinitionFormat.MSG, 'ros2idl': MessageDefinitionFormat.IDL,
            'omgidl': MessageDefinitionFormat.IDL}
_U16 = struct.Struct('<H')
_U32 = struct.Struct('<I')
_U64 = struct.Struct('<Q')
_OP_LENGTH = struct.Struct('<BQ')
_MESSAGE_HEAD = struct.Struct('<HIQQ')
_CHUNK_HEAD = struct.Struct('<QQQI')


class DamageError(Exception):
    """Where the stream stops: ``offset`` (byte in the file) and ``reason``."""

    def __init__(self, offset, reason):
        super().__init__(f'at byte {offset}: {reason}')
        self.offset = offset
        self.reason = reason


def _string(body, at):
    """Return (text, next offset) of an MCAP string (uint32 length + UTF-8) at ``at``."""
    (length,) = _U32.unpack_from(body, at)
    end = at + 4 + length
    if end > len(body):
        raise ValueError('a string runs past its record')
    return bytes(body[at + 4:end]).decode(), end


class McapStream:
    """
    One MCAP file read as a stream; :meth:`scan` first, then :meth:`messages`.

    After :meth:`scan`: ``connections`` (one per channel, with its message count),
    ``message_count``, ``damage`` (a :class:`DamageError`, or None when the file ends as it should,
    with its summary or a Data End record), ``start_ns`` (the earliest log time, or None) and
    ``size`` (bytes).
    """

    def __init__(self, path):
        self.path = Path(path)
        self.size = 0
        self.connections = []
        self.message_count = 0
        self.start_ns = None
        self.damage = None
        self._schemas = {}

    def _records(self, stream):
        """Yield ``(op, offset, body)`` of every record in file order, chunks opened."""
        if stream.read(8) != MAGIC:
            raise DamageError(0, 'the file does not start with the MCAP magic')
        offset = 8
        summary = False  # after the Data End record: the summary, up to the footer
        while True:
            head = stream.read(9)
            if not head:
                raise DamageError(offset, 'the summary is cut short (every message was read)'
                                  if summary else 'the file ends without its summary and '
                                  'footer (a recording that was not closed)')
            if len(head) < 9:
                raise DamageError(offset, 'the file ends inside a record (truncated)')
            op, length = _OP_LENGTH.unpack(head)
            if offset + 9 + length > self.size:
                raise DamageError(offset, 'a record runs past the end of the file (truncated)')
            if op == _FOOTER:
                return
            if op == _DATA_END:
                summary = True
            if summary:
                stream.seek(length, 1)
                offset += 9 + length
                continue
            body = stream.read(length)
            if op == _CHUNK:
                yield from self._chunk(offset, body)
            else:
                yield op, offset, body
            offset += 9 + length

    @staticmethod
    def _chunk(offset, body):
        try:
            _, _, size, crc = _CHUNK_HEAD.unpack_from(body, 0)
            compression, at = _string(body, 28)
            (length,) = _U64.unpack_from(body, at)
            data = bytes(body[at + 8:at + 8 + length])
            if len(data) != length:
                raise ValueError('its data runs past the record')
            records = memoryview(decompress(data, compression, size, crc))
        except (ReaderError, ValueError, struct.error, RuntimeError, MemoryError) as exc:
            raise DamageError(offset, f'a chunk does not check out ({exc})') from None
        except Exception as exc:  # noqa: BLE001 - zstd and lz4 raise their own error kinds
            kind = type(exc).__name__
            raise DamageError(offset, f'a chunk does not decompress ({kind}: {exc})') from None
        at = 0
        messages = []
        while at < len(records):
            if at + 9 > len(records):
                raise DamageError(offset, 'a chunk ends inside a record')
            op, length = _OP_LENGTH.unpack_from(records, at)
            if at + 9 + length > len(records):
                raise DamageError(offset, 'a record runs past the end of its chunk')
            inner = records[at + 9:at + 9 + length]
            if op == _MESSAGE:
                messages.append((op, offset, inner))
            else:
                if messages:  # schemas and channels before the messages that use them
                    yield from sorted(messages, key=_log_time)
                    messages = []
                yield op, offset, inner
            at += 9 + length
        yield from sorted(messages, key=_log_time)

    def scan(self):
        """Read schemas, channels and message counts up to the damage; return ``self``."""
        self.size = self.path.stat().st_size
        counts = {}
        channels = {}
        with self.path.open('rb') as stream:
            offset = 0
            try:
                for op, offset, body in self._records(stream):
                    if op == _MESSAGE:
                        if len(body) < _MESSAGE_HEAD.size:
                            raise DamageError(offset, 'a message record is too short')
                        channel, _, log_time, _ = _MESSAGE_HEAD.unpack_from(body, 0)
                        counts[channel] = counts.get(channel, 0) + 1
                        if self.start_ns is None or log_time < self.start_ns:
                            self.start_ns = log_time
                    elif op == _HEADER:
                        profile, _ = _string(body, 0)
                        if profile != 'ros2':
                            raise DamageError(offset, f'the MCAP profile is {profile!r}, not ros2')
                    elif op in (_SCHEMA, _CHANNEL):
                        self._definition(op, offset, body, channels)
            except DamageError as damage:
                self.damage = damage
            except (ValueError, struct.error) as exc:
                self.damage = DamageError(offset, f'a record does not parse ({exc})')
        self.connections = [
            Connection(cid, topic, msgtype, msgdef, '', counts.get(cid, 0),
                       ConnectionExtRosbag2(encoding, qos), self)
            for cid, (topic, msgtype, msgdef, encoding, qos) in channels.items()]
        self.message_count = sum(counts.values())
        return self

    def _definition(self, op, offset, body, channels):
        (key,) = _U16.unpack_from(body, 0)
        if op == _SCHEMA:
            name, at = _string(body, 2)
            encoding, at = _string(body, at)
            (length,) = _U32.unpack_from(body, at)
            data = bytes(body[at + 4:at + 4 + length]).decode()
            self._schemas[key] = (name, MessageDefinition(
                _FORMATS.get(encoding, MessageDefinitionFormat.NONE), data))
            return
        (schema,) = _U16.unpack_from(body, 2)
        topic, at = _string(body, 4)
        encoding, at = _string(body, at)
        (length,) = _U32.unpack_from(body, at)
        at += 4
        end = at + length
        metadata = {}
        while at < end:
            name, at = _string(body, at)
            metadata[name], at = _string(body, at)
        msgtype, msgdef = self._schemas.get(
            schema, ('', MessageDefinition(MessageDefinitionFormat.NONE, '')))
        try:
            qos = parse_qos(metadata.get('offered_qos_profiles', ''))
        except ReaderError:
            qos = []
        channels.setdefault(key, (topic, msgtype, msgdef, encoding, qos))

    def messages(self, connections):
        """
        Yield ``(connection, log time ns, data)`` of ``connections``, in file order.

        Raises :class:`DamageError` where :meth:`scan` found the damage, after the last message
        before it.
        """
        wanted = {c.id: c for c in connections}
        with self.path.open('rb') as stream:
            for op, _, body in self._records(stream):
                if op == _MESSAGE:
                    channel, _, log_time, _ = _MESSAGE_HEAD.unpack_from(body, 0)
                    connection = wanted.get(channel)
                    if connection is not None:
                        yield connection, log_time, bytes(body[_MESSAGE_HEAD.size:])


def _log_time(record):
    return _U64.unpack_from(record[2], 6)[0]
