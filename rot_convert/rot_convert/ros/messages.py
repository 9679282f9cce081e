"""
Message <-> tuple adapters of the converter node: they move fields and check them, no math.

An **extractor** ``extract(msg) -> (values, position, norm)`` reads one input message:

- ``values``: a tuple of plain floats in the core's order for the topic's representation
  (quaternions x, y, z, w);
- ``position``: a tuple (x, y, z) for pose-like inputs, None otherwise; checked finite here;
- ``norm``: for quaternion inputs whose norm is off 1 by more than
  :data:`QUATERNION_NORM_TOLERANCE`, that norm (the node warns and converts the normalised
  quaternion, as tf2 does); None otherwise.

It raises :class:`MessageError` for what the core cannot see (a non-finite position, an Imu
without orientation: the reader's REP 145 wording); what the core rejects (NaN, a zero
quaternion) is the core's ``ConversionError``.

A **writer** ``write(out, values, position)`` fills a (reused) output message; every number is
cast to a plain ``float`` first, since a numpy scalar in a message field can abort the process in
the generated C code. Headers are copied by the node (``out.header = msg.header``), exactly.

Extractors are built from the topic table's data (:mod:`rot_convert.orientations.topics`):
:func:`quaternion_input` reads the orientation that the shared finder finds in the type, with
the shared reader's getter (:mod:`rot_convert.orientations`, as ``rot-convert echo`` and
``rot-convert bag`` do), :func:`vector_input` the Vector3 at a path.

"""

import functools
import math
from operator import attrgetter

from rot_convert.orientations.fields import quaternion_paths, rclpy_fields_of
from rot_convert.orientations.reader import (
    NO_ORIENTATION, quaternion_problem, reader_for, says_no_orientation)

#: A quaternion input whose norm is off 1 by more than this gets a warning (tf2 does the same).
QUATERNION_NORM_TOLERANCE = 1e-3

_isfinite = math.isfinite
_hypot = math.hypot


class MessageError(ValueError):
    """A message the node cannot convert, for a reason found before the core sees it."""


def _position_getter(path):
    """Return ``msg -> (x, y, z)`` of the Point/Vector3 at `path`, or None (no position)."""
    if path is None:
        return None
    get = attrgetter(path)

    def position(msg):
        p = get(msg)
        x, y, z = p.x, p.y, p.z
        if not (_isfinite(x) and _isfinite(y) and _isfinite(z)):
            raise MessageError(f'position is not finite: {(x, y, z)}')
        return (x, y, z)

    return position


@functools.cache
def input_reader(type_name):
    """
    Return the shared reader of the one plain orientation of a message type (see below).

    A type with no orientation, several, or one inside a sequence is a ValueError.
    """
    paths = quaternion_paths(type_name, rclpy_fields_of)
    if len(paths) != 1 or any(sequence for _, sequence in paths[0].steps):
        raise ValueError(f'{type_name} has orientations at {[str(p) for p in paths]}, not one '
                         'plain field')
    return reader_for(type_name, paths[0], rclpy_fields_of)


def quaternion_input(type_name, position=None):
    """
    Return the extractor of a message type with one geometry_msgs/Quaternion (not in a sequence).

    `type_name` is ``package/msg/Type``; the orientation is the one the shared finder finds in
    it, read by the shared reader's getter (:mod:`rot_convert.orientations`): e.g.
    ``pose.pose.orientation`` for geometry_msgs/msg/PoseWithCovarianceStamped. A type with no
    orientation, several, or one inside a sequence is a ValueError: it needs a rule of its own,
    not a guess. Where the reader finds an ``orientation_covariance`` beside the field
    (sensor_msgs/Imu), a message whose covariance says REP 145 "no orientation" is a
    :class:`MessageError` with the reader's wording. `position` is the path of the message's
    Point or translation (None: no position).

    """
    reader = input_reader(type_name)
    get_q = reader.quaternion
    covariance = reader.covariance
    get_position = _position_getter(position)
    tolerance = QUATERNION_NORM_TOLERANCE

    def read(msg):
        q = get_q(msg)
        values = (q.x, q.y, q.z, q.w)
        norm = _hypot(*values)
        # NaN and inf compare False here: the core rejects those with its own reason.
        off = norm if abs(norm - 1.0) > tolerance and _isfinite(norm) and norm else None
        return values, None, off

    def read_checked(msg):
        if says_no_orientation(covariance(msg)):
            raise MessageError(NO_ORIENTATION)
        return read(msg)

    extract = read if covariance is None else read_checked

    def extract_posed(msg):
        values, _, off = extract(msg)
        return values, get_position(msg), off

    return extract if get_position is None else extract_posed


def quaternion_rejection(extract, msg, exc):
    """
    Return why the core refused the quaternion of `msg`, in the reader's words.

    The reader's problem (``non-finite quaternion component``, ``zero quaternion``: the words
    echo and ``rot-convert bag`` use) followed by the (x, y, z, w) read; `exc` itself for any
    other refusal. Called on the rejection path only: the message is read again.
    """
    values = extract(msg)[0]
    problem = quaternion_problem(values)
    return exc if problem is None else MessageError(f'{problem}: {values}')


def vector_input(path):
    """Return the extractor of a message with a geometry_msgs/Vector3 at `path` (no position)."""
    get_v = attrgetter(path)

    def extract(msg):
        v = get_v(msg)
        return (v.x, v.y, v.z), None, None

    return extract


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


def fill_quaternion(msg, q):
    """Set a geometry_msgs/Quaternion from (x, y, z, w), as plain floats."""
    msg.x = float(q[0])
    msg.y = float(q[1])
    msg.z = float(q[2])
    msg.w = float(q[3])
