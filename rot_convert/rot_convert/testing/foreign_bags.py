"""
Small recordings made by other writers than the bag tool's own (rosbags' rosbag2 Writer).

The bag tool must read and keep what real recorders wrote, so its tests also use files that did
not come from the library it writes with:

- :func:`write_mcap`: a bare MCAP file written with the MCAP project's Python writer
  (``mcap``), raw CDR messages with their schema text;
- :func:`write_mcap_ros2`: a bare MCAP file written by ``mcap_ros2`` from plain dicts, encoded
  by ``mcap_ros2`` itself from the recorded definition text;
- :func:`write_humble_bag`: a rosbag2 directory as ROS 2 Humble's ``ros2 bag record`` leaves it
  (metadata version 5, no type hashes; sqlite3 without stored definitions, or MCAP with them);
- :func:`nav2_run`: the messages of a nav2-like run, /tf with several transforms per message
  whose order changes between messages, /tf_static, and /odom with the same odom -> base_link
  motion over more than one full turn.

Definitions come from rosbags' ROS 2 Humble type store (Humble's sensor_msgs/Range has no
``variance``, unlike Jazzy's), with a comment line added, so a test can tell a copied recorded
definition from one regenerated from rosbags' Jazzy types. Everything is generated at test time
and tiny. Needs ``mcap`` and ``mcap_ros2`` (test-only; no rosdep key, see package.xml).
"""

from functools import cache
import math
from pathlib import Path
import sqlite3

import numpy as np
from rosbags.typesys import get_typestore, Stores

#: The comment line put at the top of every recorded definition these fixtures write.
COMMENT = '# Recorded with ROS 2 Humble: this comment is part of the definition text.'
#: The metadata version of ROS 2 Humble's rosbag2.
HUMBLE_METADATA_VERSION = 5
#: Receive time of the first message, ns since the epoch.
START_NS = 1_700_000_000_000_000_000


@cache
def humble_store():
    """Return rosbags' ROS 2 Humble type store."""
    return get_typestore(Stores.ROS2_HUMBLE)


@cache
def definition(msgtype):
    """Return the Humble definition text of ``msgtype`` (ros2msg, dependencies appended)."""
    text, _ = humble_store().generate_msgdef(msgtype, ros_version=2)
    return f'{COMMENT}\n{text}'


def serialise(msg, msgtype):
    """Return ``msg`` (a Humble type store object) as CDR bytes, Humble's definition."""
    return bytes(humble_store().serialize_cdr(msg, msgtype))


def write_mcap(path, records, compression=None):
    """
    Write ``records`` ``[(topic, msgtype, receive ns, cdr bytes), ...]`` as a bare MCAP file.

    ``compression``: None, ``'zstd'`` or ``'lz4'`` (chunk compression). Schemas are
    :func:`definition` texts (``ros2msg``); no type hashes, as Humble's MCAP plugin writes.
    """
    from mcap.writer import CompressionType, Writer

    kinds = {None: CompressionType.NONE, 'zstd': CompressionType.ZSTD,
             'lz4': CompressionType.LZ4}
    path = Path(path)
    with path.open('wb') as stream:
        writer = Writer(stream, compression=kinds[compression], chunk_size=4096)
        writer.start(profile='ros2', library='foreign_bags (mcap)')
        schemas, channels = {}, {}
        for topic, msgtype, receive_ns, data in sorted(records, key=lambda r: r[2]):
            if msgtype not in schemas:
                schemas[msgtype] = writer.register_schema(
                    msgtype, 'ros2msg', definition(msgtype).encode())
            if topic not in channels:
                channels[topic] = writer.register_channel(
                    topic, 'cdr', schemas[msgtype],
                    metadata={'offered_qos_profiles': ''})
            writer.add_message(channels[topic], receive_ns, data, receive_ns)
        writer.finish()
    return path


def write_mcap_ros2(path, messages, compression=None):
    """
    Write ``[(topic, msgtype, receive ns, dict), ...]`` as a bare MCAP file with ``mcap_ros2``.

    ``mcap_ros2`` encodes each dict from the :func:`definition` text it registers.
    """
    from mcap.writer import CompressionType
    from mcap_ros2.writer import Writer

    kinds = {None: CompressionType.NONE, 'zstd': CompressionType.ZSTD,
             'lz4': CompressionType.LZ4}
    path = Path(path)
    with path.open('wb') as stream:
        writer = Writer(stream, compression=kinds[compression], chunk_size=4096)
        schemas = {}
        for topic, msgtype, receive_ns, message in sorted(messages, key=lambda m: m[2]):
            if msgtype not in schemas:
                schemas[msgtype] = writer.register_msgdef(msgtype, definition(msgtype))
            writer.write_message(topic, schemas[msgtype], message, log_time=receive_ns,
                                 publish_time=receive_ns)
        writer.finish()
    return path


_HUMBLE_SQLITE_SCHEMA = """
CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL,
                      metadata TEXT NOT NULL);
CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
                    serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,
                      timestamp INTEGER NOT NULL, data BLOB NOT NULL);
CREATE INDEX timestamp_idx ON messages (timestamp ASC);
INSERT INTO schema(schema_version, ros_distro) VALUES (3, 'humble');
"""


def write_humble_bag(path, records, storage='sqlite3', compression=None, file_name=None):
    """
    Write ``records`` (as :func:`write_mcap` takes them) as a Humble rosbag2 directory.

    ``storage``: ``'sqlite3'`` (Humble's schema: no message_definitions table, no hashes) or
    ``'mcap'`` (:func:`write_mcap`, chunks compressed with ``compression``). ``file_name``
    (default ``<dir>_0.db3`` / ``.mcap``) may have any suffix: readers follow the metadata's
    ``storage_identifier``.
    """
    path = Path(path)
    path.mkdir(parents=True)
    suffix = '.db3' if storage == 'sqlite3' else '.mcap'
    name = file_name or f'{path.name}_0{suffix}'
    records = sorted(records, key=lambda r: r[2])
    topics = {}
    for topic, msgtype, _, _ in records:
        topics.setdefault(topic, [msgtype, 0])[1] += 1
    if storage == 'sqlite3':
        database = sqlite3.connect(path / name)
        database.executescript(_HUMBLE_SQLITE_SCHEMA)
        ids = {topic: i + 1 for i, topic in enumerate(topics)}
        database.executemany('INSERT INTO topics VALUES (?, ?, ?, ?, ?)', [
            (ids[t], t, msgtype, 'cdr', '') for t, (msgtype, _) in topics.items()])
        database.executemany(
            'INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)',
            [(ids[t], receive_ns, data) for t, _, receive_ns, data in records])
        database.commit()
        database.close()
    else:
        write_mcap(path / name, records, compression)
    times = [r[2] for r in records]
    lines = [
        'rosbag2_bagfile_information:',
        f'  version: {HUMBLE_METADATA_VERSION}',
        f'  storage_identifier: {storage}',
        '  duration:',
        f'    nanoseconds: {max(times) - min(times)}',
        '  starting_time:',
        f'    nanoseconds_since_epoch: {min(times)}',
        f'  message_count: {len(records)}',
        '  topics_with_message_count:',
    ]
    for topic, (msgtype, count) in topics.items():
        lines += [
            '    - topic_metadata:',
            f'        name: {topic}',
            f'        type: {msgtype}',
            '        serialization_format: cdr',
            '        offered_qos_profiles: ""',
            f'      message_count: {count}',
        ]
    lines += ['  compression_format: ""', '  compression_mode: ""',
              '  relative_file_paths:', f'    - {name}', '  files:', f'    - path: {name}',
              '      starting_time:', f'        nanoseconds_since_epoch: {min(times)}',
              '      duration:', f'        nanoseconds: {max(times) - min(times)}',
              f'      message_count: {len(records)}', '']
    (path / 'metadata.yaml').write_text('\n'.join(lines))
    return path


def humble_sensor_records(count=5):
    """
    Return records of Humble types that changed in Jazzy, each with an orientation-free type.

    /range (sensor_msgs/msg/Range, Humble: no ``variance``), /battery (BatteryState), /fix
    (NavSatFix with NavSatStatus), and /imu (sensor_msgs/msg/Imu) so the bag has an
    orientation to convert. Receive times START_NS + i * 10 ms.
    """
    t = humble_store().types
    records = []
    for i in range(count):
        stamp = t['builtin_interfaces/msg/Time'](sec=1000 + i, nanosec=5)
        header = t['std_msgs/msg/Header'](stamp=stamp, frame_id='sensor')
        ns = START_NS + i * 10_000_000
        zero = t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0)
        half = 0.1 * i
        imu = t['sensor_msgs/msg/Imu'](
            header=header, orientation=t['geometry_msgs/msg/Quaternion'](
                x=0.0, y=0.0, z=math.sin(half), w=math.cos(half)),
            orientation_covariance=np.zeros(9), angular_velocity=zero,
            angular_velocity_covariance=np.zeros(9), linear_acceleration=zero,
            linear_acceleration_covariance=np.zeros(9))
        distance = t['sensor_msgs/msg/Range'](
            header=header, radiation_type=0, field_of_view=0.5, min_range=0.1, max_range=4.0,
            range=1.0 + i)
        battery = t['sensor_msgs/msg/BatteryState'](
            header=header, voltage=12.0, temperature=20.0, current=-1.0, charge=2.0,
            capacity=4.0, design_capacity=4.0, percentage=0.5, power_supply_status=2,
            power_supply_health=1, power_supply_technology=3, present=True,
            cell_voltage=np.array([4.0, 4.0, 4.0], dtype=np.float32),
            cell_temperature=np.array([20.0, 20.0, 20.0], dtype=np.float32),
            location='slot 1', serial_number='B-42')
        fix = t['sensor_msgs/msg/NavSatFix'](
            header=header, status=t['sensor_msgs/msg/NavSatStatus'](status=0, service=1),
            latitude=48.1, longitude=11.5, altitude=520.0 + i,
            position_covariance=np.zeros(9), position_covariance_type=0)
        for topic, msgtype, msg in (('/imu', 'sensor_msgs/msg/Imu', imu),
                                    ('/range', 'sensor_msgs/msg/Range', distance),
                                    ('/battery', 'sensor_msgs/msg/BatteryState', battery),
                                    ('/fix', 'sensor_msgs/msg/NavSatFix', fix)):
            records.append((topic, msgtype, ns, serialise(msg, msgtype)))
            ns += 1
    return records


def _yaw_quaternion(yaw):
    return {'x': 0.0, 'y': 0.0, 'z': math.sin(yaw / 2.0), 'w': math.cos(yaw / 2.0)}


def _pitch_quaternion(pitch):
    return {'x': 0.0, 'y': math.sin(pitch / 2.0), 'z': 0.0, 'w': math.cos(pitch / 2.0)}


def _transform(sec, nanosec, parent, child, rotation):
    return {'header': {'stamp': {'sec': sec, 'nanosec': nanosec}, 'frame_id': parent},
            'child_frame_id': child,
            'transform': {'translation': {'x': 0.1, 'y': 0.0, 'z': 0.0}, 'rotation': rotation}}


def nav2_yaw(i):
    """Return the odom -> base_link yaw (radians) at step ``i`` of :func:`nav2_run`."""
    return -0.05 * i + 0.3 * math.sin(0.02 * i)


def nav2_run(count=200):
    """
    Return ``[(topic, msgtype, receive ns, dict), ...]`` of a nav2-like run, for mcap_ros2.

    Step i (20 ms apart): /odom (nav_msgs/msg/Odometry, odom -> base_link, yaw
    :func:`nav2_yaw`, more than one full turn for count >= 130) and /tf with three transforms
    stamped like /odom: odom -> base_link, map -> odom (a slow drift), base_link ->
    wheel_left_link (spinning about y), in an order that rotates every message, so
    ``transforms[0]`` is a different transform each time. /tf at every second step also
    carries base_link -> wheel_right_link (four transforms). /tf_static once at the start:
    base_link -> laser and base_link -> imu_link.
    """
    out = []
    base = 1_700_000_000
    static = [_transform(base, 0, 'base_link', 'laser', _yaw_quaternion(math.pi)),
              _transform(base, 0, 'base_link', 'imu_link', _yaw_quaternion(0.0))]
    out.append(('/tf_static', 'tf2_msgs/msg/TFMessage', START_NS, {'transforms': static}))
    zero = {'x': 0.0, 'y': 0.0, 'z': 0.0}
    for i in range(count):
        ns = START_NS + 1_000 + i * 20_000_000
        sec, nanosec = base + (i * 20_000_000) // 1_000_000_000, (i * 20_000_000) % 10**9
        yaw = nav2_yaw(i)
        odom = {
            'header': {'stamp': {'sec': sec, 'nanosec': nanosec}, 'frame_id': 'odom'},
            'child_frame_id': 'base_link',
            'pose': {'pose': {'position': {'x': 1.0, 'y': 2.0, 'z': 0.0},
                              'orientation': _yaw_quaternion(yaw)},
                     'covariance': [0.0] * 36},
            'twist': {'twist': {'linear': zero, 'angular': zero}, 'covariance': [0.0] * 36}}
        out.append(('/odom', 'nav_msgs/msg/Odometry', ns, odom))
        transforms = [
            _transform(sec, nanosec, 'odom', 'base_link', _yaw_quaternion(yaw)),
            _transform(sec, nanosec, 'map', 'odom', _yaw_quaternion(0.001 * i)),
            _transform(sec, nanosec, 'base_link', 'wheel_left_link',
                       _pitch_quaternion(0.3 * i)),
        ]
        if i % 2:
            transforms.append(_transform(sec, nanosec, 'base_link', 'wheel_right_link',
                                         _pitch_quaternion(-0.3 * i)))
        shift = i % len(transforms)
        transforms = transforms[shift:] + transforms[:shift]
        out.append(('/tf', 'tf2_msgs/msg/TFMessage', ns + 1, {'transforms': transforms}))
    return out
