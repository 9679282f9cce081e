"""
Write a small demo recording to try ``rot-convert bag`` on: ``python -m rot_convert.bag.demo DIR``.

The recording (rosbag2, MCAP by default) holds 40 s of a robot arm's wrist IMU and a base:

- ``/imu/data`` (sensor_msgs/msg/Imu, 100 Hz, frame ``imu_link``): roll 10 sin(2 pi 0.2 t)
  degrees, pitch 90 sin(2 pi t / 40) degrees (exactly 90 at t = 10 s, a gimbal lock; down to
  -90 at t = 30 s), yaw turning at 30 degrees per second (three and a third turns);
- ``/odom`` (nav_msgs/msg/Odometry, 20 Hz, frame ``odom``): yaw only, -20 degrees per second;
- ``/chatter`` (std_msgs/msg/String, 1 Hz): no orientation, ignored by the tool.

Stamps start at 1,700,000,000 s; the receive time is the stamp plus 1 ms.
"""

import argparse
import math
from pathlib import Path
import sys

import numpy as np
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_typestore, Stores

from rot_convert import convert

#: Seconds of recording.
DURATION = 40.0
START_NS = 1_700_000_000 * 1_000_000_000


def imu_angles(t):
    """Return (roll, pitch, yaw) in degrees at times ``t`` (seconds, an array)."""
    return np.stack([10.0 * np.sin(2 * math.pi * 0.2 * t),
                     90.0 * np.sin(2 * math.pi * t / DURATION),
                     30.0 * t], axis=1)


def write_demo(path, storage='mcap'):
    """Write the demo recording to the new directory ``path``; return the path."""
    store = get_typestore(Stores.ROS2_JAZZY)
    types = store.types
    time_cls, header_cls = types['builtin_interfaces/msg/Time'], types['std_msgs/msg/Header']
    quaternion_cls, vector_cls = (types['geometry_msgs/msg/Quaternion'],
                                  types['geometry_msgs/msg/Vector3'])

    def header(ns, frame):
        return header_cls(stamp=time_cls(sec=ns // 10**9, nanosec=ns % 10**9), frame_id=frame)

    def quaternion(q):
        return quaternion_cls(x=q[0], y=q[1], z=q[2], w=q[3])

    zeros9, zeros36 = np.zeros(9), np.zeros(36)
    still = vector_cls(x=0.0, y=0.0, z=0.0)
    records = []
    imu_t = np.arange(int(DURATION * 100) + 1) / 100.0
    imu_q = convert(imu_angles(imu_t), 'euler', 'quaternion', degrees=True).tolist()
    for i, q in enumerate(imu_q):
        ns = START_NS + i * 10_000_000
        records.append((ns, '/imu/data', types['sensor_msgs/msg/Imu'](
            header=header(ns, 'imu_link'), orientation=quaternion(q),
            orientation_covariance=zeros9, angular_velocity=still,
            angular_velocity_covariance=zeros9,
            linear_acceleration=vector_cls(x=0.0, y=0.0, z=9.81),
            linear_acceleration_covariance=zeros9)))
    odom_t = np.arange(int(DURATION * 20) + 1) / 20.0
    odom_q = convert(np.stack([np.zeros_like(odom_t), np.zeros_like(odom_t), -20.0 * odom_t],
                              axis=1), 'euler', 'quaternion', degrees=True).tolist()
    for i, q in enumerate(odom_q):
        ns = START_NS + i * 50_000_000
        pose = types['geometry_msgs/msg/Pose'](
            position=types['geometry_msgs/msg/Point'](x=0.1 * odom_t[i], y=0.0, z=0.0),
            orientation=quaternion(q))
        records.append((ns, '/odom', types['nav_msgs/msg/Odometry'](
            header=header(ns, 'odom'), child_frame_id='base_link',
            pose=types['geometry_msgs/msg/PoseWithCovariance'](pose=pose, covariance=zeros36),
            twist=types['geometry_msgs/msg/TwistWithCovariance'](
                twist=types['geometry_msgs/msg/Twist'](linear=still, angular=still),
                covariance=zeros36))))
    for i in range(int(DURATION) + 1):
        records.append((START_NS + i * 10**9, '/chatter',
                        types['std_msgs/msg/String'](data=f'tick {i}')))
    records.sort(key=lambda record: record[0])
    msgtypes = {'/imu/data': 'sensor_msgs/msg/Imu', '/odom': 'nav_msgs/msg/Odometry',
                '/chatter': 'std_msgs/msg/String'}
    plugin = StoragePlugin.SQLITE3 if storage == 'sqlite3' else StoragePlugin.MCAP
    with Writer(Path(path), version=9, storage_plugin=plugin) as writer:
        connections = {topic: writer.add_connection(topic, msgtype, typestore=store)
                       for topic, msgtype in msgtypes.items()}
        for ns, topic, msg in records:
            writer.write(connections[topic], ns + 1_000_000,
                         store.serialize_cdr(msg, msgtypes[topic]))
    return Path(path)


def main(argv=None):
    """Write the demo recording; return the exit code."""
    parser = argparse.ArgumentParser(prog='python -m rot_convert.bag.demo',
                                     description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('path', metavar='DIR', help='the new bag directory to write')
    parser.add_argument('--storage', choices=('mcap', 'sqlite3'), default='mcap')
    args = parser.parse_args(argv)
    if Path(args.path).exists():
        sys.stderr.write(f'{args.path} exists already; give a new directory\n')
        return 2
    write_demo(args.path, args.storage)
    print(args.path)
    return 0


if __name__ == '__main__':
    sys.exit(main())
