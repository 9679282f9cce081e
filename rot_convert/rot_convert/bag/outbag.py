"""
Write a new bag: every input message unchanged, plus the outputs the converter node publishes.

The output is a rosbag2 directory (metadata version 9, as rosbags writes it and ROS 2 Jazzy's
``ros2 bag play`` reads it) in the input's storage (MCAP or sqlite3). Input messages are copied
byte for byte with their receive times, topics, types, definitions and QoS profiles. For each
valid orientation the node's outputs are added at the same receive time:

- ``<topic>/quaternion`` (geometry_msgs/msg/QuaternionStamped): canonical unit quaternion
  (w >= 0);
- ``<topic>/euler`` (geometry_msgs/msg/Vector3Stamped): the three angles of ``--to-convention``
  in its order, radians or ``--degrees``;
- ``<topic>/rodrigues`` (Vector3Stamped): the Gibbs vector, skipped for a rotation of 180
  degrees, which has none (as the node skips it);
- ``<topic>/rotation_vector`` (Vector3Stamped): axis * angle, radians or ``--degrees``.

The header is the nearest header of the orientation, copied; a type without one gets the receive
time as stamp and an empty frame_id. Topics with more than one orientation per message (a
PoseArray, a custom type) get one output topic per field path with indices:
``<topic>/poses_2/orientation/euler``. Invalid orientations publish nothing (as in the node).
With ``--continuous`` the quaternion, euler and rotation_vector outputs are continuous per
series, as the node's ``continuous`` parameter makes them.
"""

from pathlib import Path
import re
import shutil

import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer, WriterError
from rosbags.typesys import get_typestore, Stores

from rot_convert.bag.blocks import Continuity, convert_block
from rot_convert.bag.source import BagError

#: The node's outputs this tool writes, in its order, with the core representation of each.
OUTPUTS = {
    'quaternion': 'quaternion',
    'euler': 'euler',
    'rodrigues': 'rodrigues',
    'rotation_vector': 'rotation_vector',
}
_TYPES = {
    'quaternion': 'geometry_msgs/msg/QuaternionStamped',
    'euler': 'geometry_msgs/msg/Vector3Stamped',
    'rodrigues': 'geometry_msgs/msg/Vector3Stamped',
    'rotation_vector': 'geometry_msgs/msg/Vector3Stamped',
}
#: The outputs the node makes continuous with its ``continuous`` parameter.
_CONTINUOUS = ('quaternion', 'euler', 'rotation_vector')
_NS = 1_000_000_000
_INDEX = re.compile(r'\[(\d+)\]')


def label_topic(label):
    """Return the topic name part of a field label: ``poses[2].orientation`` -> ``poses_2/...``."""
    return _INDEX.sub(r'_\1', label).replace('.', '/')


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
            output: Continuity(OUTPUTS[output], convention if output == 'euler' else None,
                               degrees and output in ('euler', 'rotation_vector'))
            for output in self.outputs if continuous and output in _CONTINUOUS}
        self.topics = {t.name: t for t in topics}
        self.existing = set(bag.topics())
        self.types = get_typestore(Stores.ROS2_JAZZY)
        plugin = StoragePlugin.SQLITE3 if bag.storage == 'sqlite3' else StoragePlugin.MCAP
        self.writer = Writer(self.path, version=9, storage_plugin=plugin)
        try:
            self.writer.open()
        except (WriterError, OSError) as exc:
            raise BagError(f'--write {self.path}: {exc}') from None
        try:
            self._copy_connections(bag)
        except BaseException:
            self.discard()
            raise
        self.qos = {t.name: t.connections[0].ext.offered_qos_profiles for t in topics}
        self.created = {}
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
        ext = connection.ext
        if connection.msgdef.data and connection.digest:
            return self.writer.add_connection(
                connection.topic, connection.msgtype, msgdef=connection.msgdef.data,
                rihs01=connection.digest, serialization_format=ext.serialization_format,
                offered_qos_profiles=ext.offered_qos_profiles)
        return self.writer.add_connection(
            connection.topic, connection.msgtype, typestore=bag.typestore,
            serialization_format=ext.serialization_format,
            offered_qos_profiles=ext.offered_qos_profiles)

    def _output_connection(self, topic, label, output):
        key = (topic, label, output)
        connection = self.created.get(key)
        if connection is None:
            base = topic if self.topics[topic].one_per_message else (
                f'{topic.rstrip("/")}/{label_topic(label)}')
            name = f'{base.rstrip("/")}/{output}'
            if name in self.existing:
                raise BagError(f'--write: output topic {name} is already a topic of the input '
                               'bag')
            connection = self.writer.add_connection(
                name, _TYPES[output], typestore=self.types,
                offered_qos_profiles=self.qos[topic])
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
            converted = convert_block(quaternions, list(problems), OUTPUTS[output],
                                      self.convention if output == 'euler' else None,
                                      self.degrees and output in ('euler', 'rotation_vector'))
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
                topic, _, sec, nanosec, frame, label = block.meta[row]
                if sec is None:
                    sec, nanosec = divmod(receive_ns, _NS)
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
                    out = self._output_connection(topic, label, output)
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
