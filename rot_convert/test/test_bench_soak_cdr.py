"""
The soak benchmark's CDR offsets (bench/soak.py) agree with rclpy's own serialization.

bench/soak.py's publisher writes the stamp and the send time into one serialized PoseStamped,
and its receivers read them back from the bytes of every output (raw subscriptions), so what
the README quotes of the soak rests on these offsets. rclpy's ``serialize_message`` and
``deserialize_message`` are the oracle.
"""

import importlib.util
import struct
import sys

import pytest

from rot_convert.testing.processes import repository_root

REPO = repository_root()

# frame_id lengths around the 8-byte alignment of pose.position.x, and a multi-byte character
FRAME_IDS = ['', 'a', 'bench', 'abcdefg', 'abcdefgh', 'x' * 13, 'base_link/\u00fc']


@pytest.fixture(scope='module')
def soak():
    if REPO is None:
        pytest.skip('bench/ is not here: rot_convert is not imported from a repository checkout')
    path = list(sys.path)  # bench/soak.py puts its own folders first on sys.path
    try:
        spec = importlib.util.spec_from_file_location('soak_bench', REPO / 'bench' / 'soak.py')
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    finally:
        sys.path[:] = path
    return module


def _pose(frame_id, sec, nanosec, x):
    from geometry_msgs.msg import PoseStamped

    msg = PoseStamped()
    msg.header.frame_id = frame_id
    msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
    msg.pose.position.x, msg.pose.position.y = x, -1.0
    msg.pose.orientation.x, msg.pose.orientation.w = 0.6, 0.8
    return msg


@pytest.mark.ros
@pytest.mark.parametrize('frame_id', FRAME_IDS)
def test_the_receiver_reads_the_stamp_and_position_x(soak, frame_id):
    from rclpy.serialization import serialize_message

    cdr = serialize_message(_pose(frame_id, 7, 123456789, 1234.5678))
    assert struct.unpack_from('<i', cdr, soak._STAMP_SEC)[0] == 7
    assert struct.unpack_from('<I', cdr, soak._STAMP_NANOSEC)[0] == 123456789
    assert struct.unpack_from('<d', cdr, soak._pose_x_offset(cdr))[0] == 1234.5678


@pytest.mark.ros
@pytest.mark.parametrize('frame_id', FRAME_IDS)
def test_the_publisher_writes_the_message_it_means(soak, frame_id):
    from geometry_msgs.msg import PoseStamped
    from rclpy.serialization import deserialize_message, serialize_message

    cdr = bytearray(serialize_message(_pose(frame_id, 0, 0, 0.0)))
    struct.pack_into('<i', cdr, soak._STAMP_SEC, 3)
    struct.pack_into('<I', cdr, soak._STAMP_NANOSEC, 42)
    struct.pack_into('<d', cdr, soak._pose_x_offset(cdr), 98765.4321)
    back = deserialize_message(bytes(cdr), PoseStamped)
    assert back == _pose(frame_id, 3, 42, 98765.4321)


def test_big_endian_bytes_are_refused(soak):
    with pytest.raises(ValueError, match='not little-endian'):
        soak._pose_x_offset(b'\x00\x00\x00\x00' + bytes(40))
