"""
``rot-convert bag info BAG...`` (or ``--info``): what a bag holds, without converting it.

Per bag: its storage, message count and time span; per topic: the message type, the
orientation fields (none for a type without orientation), the message count, the first and last
receive time, and the frames: for a type with a header, the ``frame_id`` values (and
``frame_id -> child_frame_id`` for ``TransformStamped`` and ``Odometry``), for ``/tf``-like
types (sequences of transforms) every ``parent -> child`` pair with its count.

How it stays fast: the messages of the orientation topics are read once as raw bytes (their
receive times give the span); no quaternion is converted. A header's ``frame_id`` (and the
``child_frame_id`` beside it) is read straight from the first bytes of a message whose type
starts with a ``std_msgs/Header`` (CDR, or the ROS 1 serialisation), without deserialising it;
only messages holding sequences of transforms (``tf2_msgs/TFMessage``) are deserialised, to
list their pairs. Topics without an orientation are listed from the bag's index (type and
count) and not read.

``--json``: one JSON object per bag (a line each), with the same facts; times as integer ns.
"""

from datetime import datetime, UTC
import json
import struct

from rot_convert.bag.source import Bag, BagError, CorruptBagError
from rot_convert.orientations.fields import HEADER_TYPE

_U32 = {'<': struct.Struct('<I'), '>': struct.Struct('>I')}


def _header_layout(msgtype, fields_of):
    """Return (starts with a Header, has child_frame_id next) for ``msgtype``."""
    fields = fields_of(msgtype)
    first = fields[0] if fields else None
    header = first is not None and first.name == 'header' and first.type_name == HEADER_TYPE
    child = header and len(fields) > 1 and fields[1].name == 'child_frame_id' and (
        fields[1].type_name is None and not fields[1].sequence)
    return header, child


def _string(raw, at, order, base):
    """Return (text, next offset) of the CDR/ROS 1 string at ``at`` (``base``: CDR origin)."""
    if base is not None:
        at += -(at - base) % 4  # CDR aligns a uint32 to 4 from the start of the data
    (size,) = _U32[order].unpack_from(raw, at)
    end = at + 4 + size
    if end > len(raw):
        raise ValueError('string past the end')
    text = raw[at + 4:end]
    if base is not None:
        text = text[:-1]  # CDR strings end with NUL; ROS 1's do not
    return text.decode('utf-8', 'replace'), end


def header_frames(raw, ros1, child):
    """Return ``(frame_id, child_frame_id or None)`` from a message that starts with a Header."""
    if ros1:
        frame, end = _string(raw, 12, '<', None)  # seq, sec, nsec, then frame_id
        return frame, _string(raw, end, '<', None)[0] if child else None
    order = '<' if raw[1] & 1 else '>'  # the encapsulation header: CDR_LE or CDR_BE
    frame, end = _string(raw, 12, order, 4)  # 4 bytes encapsulation, sec, nanosec
    return frame, _string(raw, end, order, 4)[0] if child else None


class _TopicInfo:
    """What is known of one topic so far."""

    def __init__(self, name, msgtype, fields):
        self.name = name
        self.msgtype = msgtype
        self.fields = fields
        self.messages = 0
        self.first = None
        self.last = None
        self.frames = {}  # frame_id or (frame_id, child) -> count

    def seen(self, receive_ns):
        self.messages += 1
        if self.first is None or receive_ns < self.first:
            self.first = receive_ns
        if self.last is None or receive_ns > self.last:
            self.last = receive_ns

    def data(self):
        frames = [{'frame_id': key[0], 'child_frame_id': key[1], 'count': count}
                  if isinstance(key, tuple) else {'frame_id': key, 'count': count}
                  for key, count in sorted(self.frames.items(), key=lambda i: str(i[0]))]
        return {'topic': self.name, 'type': self.msgtype, 'orientation_fields': self.fields,
                'messages': self.messages, 'first_receive_ns': self.first,
                'last_receive_ns': self.last, 'frames': frames}


def describe(path):
    """Return the facts of the bag at ``path`` as a dict (BagError if it is not a bag)."""
    with Bag(path) as bag:
        infos = {}
        readers = {}
        for topic, msgtype in bag.topics().items():
            try:
                paths = bag.orientation_paths(msgtype)
            except (KeyError, ValueError):
                paths = []
            infos[topic] = _TopicInfo(topic, msgtype, [str(p) for p in paths])
        chosen = bag.choose([t for t, i in infos.items() if i.fields]) if any(
            i.fields for i in infos.values()) else []
        for topic in chosen:
            header, child = _header_layout(topic.msgtype, bag.fields_of)
            transforms = [r for r in topic.readers if not r.simple and any(r.child_steps)]
            readers[topic.name] = (header, child, transforms)
        connections = [c for t in chosen for c in t.connections]
        damage = None
        try:
            for connection, receive_ns, raw in bag.messages(connections):
                info = infos[connection.topic]
                info.seen(receive_ns)
                header, child, transforms = readers[connection.topic]
                if transforms:
                    msg = bag.deserialise(raw, connection.msgtype)
                    for reader in transforms:
                        for _, _, h, c, _ in reader.items(msg):
                            key = (h.frame_id if h is not None else '', c)
                            info.frames[key] = info.frames.get(key, 0) + 1
                elif header:
                    frame, child_frame = header_frames(raw, bag.ros1, child)
                    key = (frame, child_frame) if child else frame
                    info.frames[key] = info.frames.get(key, 0) + 1
        except Exception as exc:  # noqa: BLE001 - rosbags raises many kinds on bad data
            damage = str(exc) if isinstance(exc, CorruptBagError) else (
                f'{type(exc).__name__}: {exc}')
        for connection in bag.connections:  # topics not read: counts from the index
            info = infos[connection.topic]
            if not info.fields:
                info.messages += connection.msgcount
        firsts = [i.first for i in infos.values() if i.first is not None]
        lasts = [i.last for i in infos.values() if i.last is not None]
        return {'bag': str(path), 'storage': bag.storage,
                'messages': sum(c.msgcount for c in bag.connections) or bag.message_count,
                'first_receive_ns': min(firsts) if firsts else bag.start_ns,
                'last_receive_ns': max(lasts) if lasts else None,
                'damage': '; '.join(d for d in (bag.damage, damage) if d) or None,
                'topics': [i.data() for i in infos.values()]}


def _time(ns):
    if ns is None:
        return '-'
    when = datetime.fromtimestamp(ns // 1_000_000_000, UTC)
    return f'{when:%Y-%m-%dT%H:%M:%S}.{ns % 1_000_000_000:09d}Z'


def _span(first, last):
    if first is None:
        return 'no messages read'
    return f'{_time(first)} .. {_time(last)} ({(last - first) / 1e9:.3f} s)'


def text(facts):
    """Return the facts of one bag as the lines ``rot-convert bag info`` prints."""
    lines = [f'{facts["bag"]}: {facts["storage"]}, {facts["messages"]} messages, '
             f'{_span(facts["first_receive_ns"], facts["last_receive_ns"])}']
    if facts['damage']:
        lines.append(f'  damaged: {facts["damage"]} (what is listed was read before it)')
    for topic in facts['topics']:
        lines.append(f'  {topic["topic"]}  {topic["type"]}  {topic["messages"]} messages')
        if not topic['orientation_fields']:
            lines.append('    no orientation')
            continue
        lines.append(f'    orientation: {", ".join(topic["orientation_fields"])}')
        lines.append(f'    time: {_span(topic["first_receive_ns"], topic["last_receive_ns"])}')
        frames = []
        for frame in topic['frames']:
            name = frame['frame_id'] or "''"
            if 'child_frame_id' in frame:
                name = f'{name}->{frame["child_frame_id"]}'
            frames.append(f'{name} ({frame["count"]})')
        if frames:
            lines.append(f'    frames: {", ".join(frames)}')
    return '\n'.join(lines)


def show(paths, as_json, out, err):
    """
    Print the facts of every bag in ``paths``; return the exit code.

    0, or 2 when a path is not a readable bag (named on ``err``; the others are shown), or 3
    when a bag is damaged (what was readable before the damage is shown).
    """
    code = 0
    for path in paths:
        try:
            facts = describe(path)
        except BagError as exc:
            err.write(f'rot-convert bag: {exc}\n')
            code = 2
            continue
        out.write((json.dumps(facts) if as_json else text(facts)) + '\n')
        if facts['damage'] and code == 0:
            code = 3  # as converting it would: read up to the damage
    out.flush()
    return code
