"""
Message <-> tuple adapters of the converter node: they only move fields, they do no math.

Each input topic has an extractor ``extract(msg) -> (values, position)``: ``values`` is a tuple of
plain floats in the core's order for the topic's representation (quaternions x, y, z, w), and
``position`` a tuple (x, y, z) for pose-like inputs or None. Each output topic has a writer
``write(out, values, position)`` that fills a (reused) output message; every number is cast to a
plain ``float`` first, since a numpy scalar in a message field can abort the process in the
generated C code. Headers are copied by the node (``out.header = msg.header``), exactly.
"""

from geometry_msgs.msg import (
    PoseStamped,
    QuaternionStamped,
    TransformStamped,
    Vector3Stamped,
)
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu


class MessageError(ValueError):
    """A message the node cannot convert, for a reason found before the core sees it."""


#: Input topic suffix -> message type.
INPUT_TYPES = {
    'pose': PoseStamped,
    'quaternion': QuaternionStamped,
    'euler': Vector3Stamped,
    'rodrigues': Vector3Stamped,
    'rotation_vector': Vector3Stamped,
    'imu': Imu,
    'odom': Odometry,
    'transform': TransformStamped,
}

#: Input topic suffix -> the core representation its values are in.
INPUT_REPRESENTATIONS = {
    'pose': 'quaternion',
    'quaternion': 'quaternion',
    'euler': 'euler',
    'rodrigues': 'rodrigues',
    'rotation_vector': 'rotation_vector',
    'imu': 'quaternion',
    'odom': 'quaternion',
    'transform': 'quaternion',
}

#: Output topic suffix -> message type.
OUTPUT_TYPES = {
    'quaternion': QuaternionStamped,
    'euler': Vector3Stamped,
    'rodrigues': Vector3Stamped,
    'rotation_vector': Vector3Stamped,
    'pose': PoseStamped,
}

#: Output topic suffix -> the core representation it carries.
OUTPUT_REPRESENTATIONS = {
    'quaternion': 'quaternion',
    'euler': 'euler',
    'rodrigues': 'rodrigues',
    'rotation_vector': 'rotation_vector',
    'pose': 'quaternion',
}


def _quaternion(q):
    return (q.x, q.y, q.z, q.w)


def _point(p):
    return (p.x, p.y, p.z)


def extract_pose(msg):
    """PoseStamped -> (pose.orientation, pose.position)."""
    pose = msg.pose
    return _quaternion(pose.orientation), _point(pose.position)


def extract_quaternion(msg):
    """QuaternionStamped -> (quaternion, None)."""
    return _quaternion(msg.quaternion), None


def extract_vector(msg):
    """Vector3Stamped -> ((x, y, z), None)."""
    v = msg.vector
    return (v.x, v.y, v.z), None


def extract_imu(msg):
    """
    Imu -> (orientation, None).

    REP 145: orientation_covariance[0] == -1 means the IMU gives no orientation; that is an error
    here (the orientation fields are not a rotation), not a zero quaternion.

    """
    if msg.orientation_covariance[0] == -1.0:
        raise MessageError('orientation not provided (orientation_covariance[0] == -1, REP 145)')
    return _quaternion(msg.orientation), None


def extract_odom(msg):
    """Odometry -> (pose.pose.orientation, pose.pose.position)."""
    pose = msg.pose.pose
    return _quaternion(pose.orientation), _point(pose.position)


def extract_transform(msg):
    """TransformStamped -> (transform.rotation, transform.translation)."""
    t = msg.transform
    return _quaternion(t.rotation), _point(t.translation)


#: Input topic suffix -> extractor.
EXTRACTORS = {
    'pose': extract_pose,
    'quaternion': extract_quaternion,
    'euler': extract_vector,
    'rodrigues': extract_vector,
    'rotation_vector': extract_vector,
    'imu': extract_imu,
    'odom': extract_odom,
    'transform': extract_transform,
}


def write_quaternion(out, q, position):
    """Fill a QuaternionStamped from (x, y, z, w)."""
    o = out.quaternion
    o.x = float(q[0])
    o.y = float(q[1])
    o.z = float(q[2])
    o.w = float(q[3])


def write_vector(out, v, position):
    """Fill a Vector3Stamped from (x, y, z)."""
    o = out.vector
    o.x = float(v[0])
    o.y = float(v[1])
    o.z = float(v[2])


def write_pose(out, q, position):
    """Fill a PoseStamped from (x, y, z, w) and a position (None: the origin)."""
    pose = out.pose
    o = pose.orientation
    o.x = float(q[0])
    o.y = float(q[1])
    o.z = float(q[2])
    o.w = float(q[3])
    p = pose.position
    if position is None:
        p.x = p.y = p.z = 0.0
    else:
        p.x = float(position[0])
        p.y = float(position[1])
        p.z = float(position[2])


#: Output topic suffix -> writer.
WRITERS = {
    'quaternion': write_quaternion,
    'euler': write_vector,
    'rodrigues': write_vector,
    'rotation_vector': write_vector,
    'pose': write_pose,
}


def fill_quaternion(msg, q):
    """Set a geometry_msgs/Quaternion from (x, y, z, w), as plain floats."""
    msg.x = float(q[0])
    msg.y = float(q[1])
    msg.z = float(q[2])
    msg.w = float(q[3])
