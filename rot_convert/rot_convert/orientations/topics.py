"""
The converter node's topic table as data: names, type names, representations; no rclpy.

:mod:`rot_convert.ros.topics` adds the message classes and adapters to these records for the
node; the bag tool's ``--write`` (:mod:`rot_convert.bag.outbag`) writes the same outputs from
them without importing rclpy. A new input is one more :class:`TopicData` in :data:`INPUTS` (its
orientation is found by :mod:`rot_convert.orientations.fields`).
"""

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class TopicData:
    """
    One topic of the node, without anything of rclpy.

    Attributes
    ----------
    name : str
        Suffix: the topic is ``~/<direction>/<name>``; also the value in ``inputs``/``outputs``.
    direction : str
        ``'in'`` (a subscription) or ``'out'`` (a publisher).
    type_name : str
        The ROS type name, ``package/msg/Type``.
    representation : str
        The core representation of the values the topic carries.
    carries_position : bool
        Input: the message has a position that ``~/out/pose`` keeps; output: it carries one.
    content : str
        What the topic carries, in words (the docs tables).
    position : str or None
        Input: the attribute path of the position (Point or translation), None without one.
    vector : str or None
        Input: the attribute path of the geometry_msgs/Vector3 that holds the values, None for
        a quaternion input (its orientation is the one the finder finds in the type).

    """

    name: str
    direction: str
    type_name: str
    representation: str
    carries_position: bool
    content: str
    position: str | None = None
    vector: str | None = None


_POSE = 'geometry_msgs/msg/PoseStamped'
_QUATERNION = 'geometry_msgs/msg/QuaternionStamped'
_VECTOR = 'geometry_msgs/msg/Vector3Stamped'


def _in(name, type_name, representation, content, position=None, vector=None):
    return TopicData(name, 'in', type_name, representation, position is not None, content,
                     position, vector)


def _out(name, type_name, representation, carries_position, content):
    return TopicData(name, 'out', type_name, representation, carries_position, content)


#: Input topics, in the order of the docs table (and of the ``inputs`` default).
INPUTS = (
    _in('pose', _POSE, 'quaternion', '`pose.orientation` (position kept for `~/out/pose`)',
        position='pose.position'),
    _in('quaternion', _QUATERNION, 'quaternion', '`quaternion`'),
    _in('euler', _VECTOR, 'euler',
        '`x, y, z` = the three angles of `euler_convention`, in its order', vector='vector'),
    _in('rodrigues', _VECTOR, 'rodrigues', 'Gibbs vector, axis * tan(angle / 2)',
        vector='vector'),
    _in('rotation_vector', _VECTOR, 'rotation_vector', 'axis * angle', vector='vector'),
    _in('imu', 'sensor_msgs/msg/Imu', 'quaternion', '`orientation`'),
    _in('odom', 'nav_msgs/msg/Odometry', 'quaternion', '`pose.pose.orientation` (position kept)',
        position='pose.pose.position'),
    _in('transform', 'geometry_msgs/msg/TransformStamped', 'quaternion',
        '`transform.rotation` (translation kept)', position='transform.translation'),
    _in('pose_cov', 'geometry_msgs/msg/PoseWithCovarianceStamped', 'quaternion',
        '`pose.pose.orientation` (position kept; the covariance is ignored)',
        position='pose.pose.position'),
)

#: Output topics, in the order of the docs table (and of the ``outputs`` default).
OUTPUTS = (
    _out('quaternion', _QUATERNION, 'quaternion', False,
         'canonical unit quaternion (w >= 0); with `continuous`: the sign nearest the previous '
         'output'),
    _out('euler', _VECTOR, 'euler', False,
         'the three angles of `euler_convention`, in its order; with `continuous`: nearest the '
         'previous output, may leave the principal ranges'),
    _out('rodrigues', _VECTOR, 'rodrigues', False, 'Gibbs vector'),
    _out('rotation_vector', _VECTOR, 'rotation_vector', False,
         'axis * angle; with `continuous`: the angle goes on past 180 degrees'),
    _out('pose', _POSE, 'quaternion', True,
         "position of a pose-like input (pose, pose_cov, odom, transform's translation; zero "
         'for angle inputs), canonical orientation (also with `continuous`)'),
)

#: Input name -> TopicData.
INPUT = {topic.name: topic for topic in INPUTS}

#: Output name -> TopicData.
OUTPUT = {topic.name: topic for topic in OUTPUTS}

#: Output names that ``continuous`` makes continuous (``pose`` stays canonical).
CONTINUOUS_OUTPUTS = ('quaternion', 'euler', 'rotation_vector')
