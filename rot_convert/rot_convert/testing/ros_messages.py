"""
Messages for the real-process ROS tests: what is sent to the node and how its answers are read.

- Deterministic good and hostile input messages (NaN, inf, 1e308, max float, zero, -0.0,
  subnormal fields, bad positions, an Imu without orientation), built the same way by the
  publisher process and by the test, which rebuilds them to know what to expect
  (:func:`build_message`, :func:`expected_quaternion`).
- Stamping and picking messages by stamp, reading /diagnostics, QoS of the reliable set-ups.

Topic names, types and representations come from the node's topic table
(:mod:`rot_convert.ros.topics`), under the node's default name :data:`NODE`; which fields hold
the orientation and position is the tests' own reading of the message definitions. Only ROS
tests and the child processes import this module (it imports the message packages).
"""

import itertools
import math

from rot_convert.ros.topics import INPUT, INPUT_NAMES, OUTPUT, OUTPUT_NAMES  # noqa: F401

NODE = '/rot_convert'
INPUT_REPRESENTATION = {name: topic.representation for name, topic in INPUT.items()}
QUATERNION_INPUTS = tuple(n for n in INPUT_NAMES if INPUT_REPRESENTATION[n] == 'quaternion')
POSITION_INPUTS = tuple(n for n in INPUT_NAMES if INPUT[n].carries_position)

NAN, INF = math.nan, math.inf
MAX = 1.7976931348623157e308
TINY = 5e-324
#: Field values of the bad (or merely strange) kinds, for 4-value (quaternion) and 3-value inputs.
HOSTILE_KINDS = {
    'nan': ((NAN, NAN, NAN, NAN), (NAN, NAN, NAN)),
    'nan_w': ((0.1, 0.2, 0.3, NAN), (0.1, NAN, 0.3)),
    'inf': ((INF, 0.0, 0.0, 1.0), (INF, 0.0, 0.0)),
    'minus_inf': ((0.0, 0.0, 0.0, -INF), (0.0, 0.0, -INF)),
    'huge': ((1e308, 1e308, 1e308, 1e308), (1e308, -1e308, 1e308)),
    'max': ((MAX, 0.0, 0.0, -MAX), (MAX, MAX, -MAX)),
    'zero': ((0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
    'negative_zero': ((-0.0, -0.0, -0.0, -0.0), (-0.0, -0.0, -0.0)),
    'subnormal': ((TINY, 0.0, 0.0, TINY), (TINY, -TINY, TINY)),
    'subnormal_min': ((2.2250738585072014e-308, 0.0, -TINY, 0.0), (0.0, TINY, 0.0)),
    'nan_position': ((0.0, 0.0, 0.0, 1.0), (NAN, 0.0, 0.0)),
    'inf_position': ((0.0, 0.0, 0.0, 1.0), (0.0, INF, 0.0)),
    'huge_position': ((0.0, 0.0, 0.6, 0.8), (1e300, 0.0, 0.0)),
    'imu_no_orientation': ((0.0, 0.0, 0.0, 1.0), (0.1, 0.2, 0.3)),
}
HOSTILE_ORDER = tuple(HOSTILE_KINDS)
PARAM_QUATERNION_ANGLES = (0.1, 0.2, 0.3)  # sxyz radians, published on ~/in/quaternion
PARAM_EULER_VALUES = (0.1, 0.2, 0.3)       # published on ~/in/euler, read in the node's units

_STAMPS = itertools.count(1000)


# -- stamps and diagnostics ---------------------------------------------------------------------

def stamp(msg, frame_id='test_frame'):
    """Stamp msg.header uniquely (sec) with `frame_id`; return the sec used as a key."""
    sec = next(_STAMPS)
    msg.header.stamp.sec = sec
    msg.header.stamp.nanosec = 987654321
    msg.header.frame_id = frame_id
    return sec


def with_stamp(received, sec):
    """Return the messages of `received` whose header.stamp.sec is `sec`."""
    return [m for m in received if m.header.stamp.sec == sec]


def latest_diagnostics(received, name_prefix):
    """Return the key/values of the newest DiagnosticStatus whose name starts with name_prefix."""
    for array in reversed(received):
        for status in array.status:
            if status.name.startswith(name_prefix):
                return {kv.key: kv.value for kv in status.values}
    return None


def msg_floats(msg, prefix=''):
    """Return every float field of a ROS message (recursively), as (path, value) pairs."""
    out = []
    for name in msg.get_fields_and_field_types():
        value = getattr(msg, name)
        path = prefix + name
        if isinstance(value, float):
            out.append((path, value))
        elif hasattr(value, 'get_fields_and_field_types'):
            out.extend(msg_floats(value, path + '.'))
        elif not isinstance(value, str) and hasattr(value, '__len__') and len(value) and (
                isinstance(value[0], float)):  # lists and numpy arrays (np.float64 is a float)
            out.extend((f'{path}[{i}]', float(v)) for i, v in enumerate(value))
    return out


# -- scipy rotations in and out of messages (the continuity tests) ------------------------------

def quaternion_stamped(rotation, sec, frame='spin', flip=False):
    """Return a QuaternionStamped of a scipy Rotation (-q with ``flip``), stamped sec and frame."""
    from geometry_msgs.msg import QuaternionStamped

    msg = QuaternionStamped()
    q = rotation.as_quat() * (-1.0 if flip else 1.0)
    msg.quaternion.x, msg.quaternion.y, msg.quaternion.z, msg.quaternion.w = map(float, q)
    msg.header.stamp.sec, msg.header.frame_id = sec, frame
    return msg


def vector_of(msg):
    """Return [x, y, z] of a Vector3Stamped."""
    return [msg.vector.x, msg.vector.y, msg.vector.z]


def quaternion_of(q):
    """Return [x, y, z, w] of a Quaternion."""
    return [q.x, q.y, q.z, q.w]


# -- QoS of the reliable set-ups ------------------------------------------------------------------

def reliable_qos(depth=1000, reliable=True):
    """Return a KEEP_LAST QoS profile of `depth`, reliable (or best effort)."""
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(depth=depth, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.RELIABLE if reliable
                      else ReliabilityPolicy.BEST_EFFORT)


def node_args_reliable(inputs=INPUT_NAMES, outputs=OUTPUT_NAMES, depth=10000, node=NODE):
    """Return --ros-args for a node whose subscriptions and publishers are reliable and deep."""
    args = []
    for name in inputs:
        over = f'qos_overrides.{node}/in/{name}.subscription.'
        args += ['-p', over + 'reliability:=reliable', '-p', over + f'depth:={depth}']
    for name in outputs:
        args += ['-p', f'qos_overrides.{node}/out/{name}.publisher.depth:={depth}']
    return args


# -- input messages -------------------------------------------------------------------------------

def good_angles(i):
    """Return a deterministic, well spread rotation for message i, as Tait-Bryan-safe angles."""
    return (3.0 * math.sin(1.1 * i + 0.3), 1.4 * math.sin(0.7 * i + 0.1),
            3.0 * math.cos(1.3 * i))


def good_values(name, i):
    """Return the field values of good message i on input `name` (4 for quaternions, else 3)."""
    from rot_convert import convert

    a = good_angles(i)
    rep = INPUT_REPRESENTATION[name]
    if rep == 'euler':
        return a
    return tuple(convert(list(a), 'euler', rep))


def message_kind(i):
    """Return 'good' for even i; odd i cycle through the hostile kinds."""
    return 'good' if i % 2 == 0 else HOSTILE_ORDER[(i // 2) % len(HOSTILE_ORDER)]


def input_class(name):
    """Return the message class of input topic `name`."""
    return INPUT[name].msg_type


def output_class(name):
    """Return the message class of output topic `name`."""
    return OUTPUT[name].msg_type


def _orientation_field(name, msg):
    return {'pose': lambda: msg.pose.orientation, 'quaternion': lambda: msg.quaternion,
            'imu': lambda: msg.orientation, 'odom': lambda: msg.pose.pose.orientation,
            'transform': lambda: msg.transform.rotation,
            'pose_cov': lambda: msg.pose.pose.orientation}[name]()


def _position_field(name, msg):
    return {'pose': lambda: msg.pose.position, 'odom': lambda: msg.pose.pose.position,
            'transform': lambda: msg.transform.translation,
            'pose_cov': lambda: msg.pose.pose.position}[name]()


def build_message(name, i, prefix, kind=None):
    """
    Return message i of input `name`, frame_id '<prefix>/<i>', stamp.sec = i.

    `kind` is 'good', a key of :data:`HOSTILE_KINDS`, 'params' (the values the parameter tests
    expect) or None (:func:`message_kind` of i).
    """
    if kind == 'params':
        return _params_message(name, i, prefix)
    kind = kind or message_kind(i)
    position = (1.0 + i, -2.0, 0.5)
    if kind == 'good':
        values = good_values(name, i)
    else:
        q4, v3 = HOSTILE_KINDS[kind]
        values = q4 if name in QUATERNION_INPUTS else v3
        if kind in ('nan_position', 'inf_position', 'huge_position'):
            position = v3
            values = q4 if name in QUATERNION_INPUTS else (0.1, 0.2, 0.3)
    msg = input_class(name)()
    msg.header.frame_id = f'{prefix}/{i}'
    msg.header.stamp.sec = i
    msg.header.stamp.nanosec = 1000 * (i % 1000)
    if name in QUATERNION_INPUTS:
        q = _orientation_field(name, msg)
        q.x, q.y, q.z, q.w = (float(v) for v in values)
    else:
        v = msg.vector
        v.x, v.y, v.z = (float(x) for x in values)
    if name in POSITION_INPUTS:
        p = _position_field(name, msg)
        p.x, p.y, p.z = (float(x) for x in position)
    if name == 'imu' and kind == 'imu_no_orientation':
        msg.orientation_covariance[0] = -1.0
    return msg


def _params_message(name, i, prefix):
    from rot_convert import convert

    msg = build_message(name, i, prefix, 'good')
    if name == 'quaternion':
        q = convert(list(PARAM_QUATERNION_ANGLES), 'euler', 'quaternion')
        msg.quaternion.x, msg.quaternion.y, msg.quaternion.z, msg.quaternion.w = q
    else:
        msg.vector.x, msg.vector.y, msg.vector.z = PARAM_EULER_VALUES
    return msg


def message_fields(name, msg):
    """Return (values, position or None) read from a message: the test's reading of the spec."""
    if name in QUATERNION_INPUTS:
        o = _orientation_field(name, msg)
        values = (o.x, o.y, o.z, o.w)
    else:
        values = (msg.vector.x, msg.vector.y, msg.vector.z)
    if name in POSITION_INPUTS:
        p = _position_field(name, msg)
        return values, (p.x, p.y, p.z)
    return values, None


def expected_quaternion(name, msg, convention='sxyz', degrees=False):
    """Return the canonical quaternion the node must publish for `msg`, or None if rejected."""
    from rot_convert import ConversionError, to_quaternion

    values, position = message_fields(name, msg)
    if name == 'imu' and msg.orientation_covariance[0] == -1.0:
        return None
    if position is not None and not all(math.isfinite(v) for v in position):
        return None
    rep = INPUT_REPRESENTATION[name]
    try:
        return tuple(to_quaternion(list(values), rep, convention=convention,
                                   degrees=degrees and rep in ('euler', 'rotation_vector')))
    except ConversionError:  # what the core refuses, the node must refuse
        return None


def good_request(i):
    """Return a valid ConvertRotation request i and the values its answer must have."""
    from rot_convert import convert
    from rot_convert_interfaces.srv import ConvertRotation

    a = good_angles(i)
    req = ConvertRotation.Request()
    req.from_representation = 'euler'
    req.from_convention = 'sxyz'
    req.values = [float(v) for v in a]
    req.to_representation = 'quaternion'
    return req, convert(list(a), 'euler', 'quaternion')
