"""
The converter node's topic table: one record per topic, the one source of names and types.

Every topic is private: ``~/in/<name>`` and ``~/out/<name>``, i.e.
``/<namespace>/<node name>/in/<name>``. Settings (``inputs``/``outputs``), the node, the launch
file (one remap argument per topic), the demo, the docs tables and the tests read this table; a
new input is one more :class:`Topic` in :data:`INPUTS` (with an extractor from
:mod:`rot_convert.ros.messages`).

"""

from dataclasses import dataclass

from geometry_msgs.msg import (
    PoseStamped,
    PoseWithCovarianceStamped,
    QuaternionStamped,
    TransformStamped,
    Vector3Stamped,
)
from nav_msgs.msg import Odometry
from rot_convert.ros.messages import (
    check_imu_orientation,
    found_quaternion_input,
    quaternion_input,
    vector_input,
    write_pose,
    write_quaternion,
    write_vector,
)
from sensor_msgs.msg import Imu


@dataclass(frozen=True, slots=True)
class Topic:
    """
    One topic of the node.

    Attributes
    ----------
    name : str
        Suffix: the topic is ``~/<direction>/<name>``; also the value in ``inputs``/``outputs``.
    direction : str
        ``'in'`` (a subscription) or ``'out'`` (a publisher).
    msg_type : type
        The message class.
    representation : str
        The core representation of the values the topic carries (``'quaternion'``, ``'euler'``,
        ``'rodrigues'``, ``'rotation_vector'``).
    adapter : callable
        Input: the extractor ``extract(msg) -> (values, position, norm)``; output: the writer
        ``write(out, values, position)`` (see :mod:`rot_convert.ros.messages`).
    carries_position : bool
        Input: the message has a position that ``~/out/pose`` keeps; output: it carries one.
    content : str
        What the topic carries, in words (the docs tables).

    """

    name: str
    direction: str
    msg_type: type
    representation: str
    adapter: object
    carries_position: bool
    content: str

    @property
    def relative(self):
        """Return the node-relative name, e.g. ``'~/in/imu'``."""
        return f'~/{self.direction}/{self.name}'

    @property
    def launch_argument(self):
        """Return the launch file's remap argument of this topic, e.g. ``'in_imu'``."""
        return f'{self.direction}_{self.name}'

    @property
    def type_name(self):
        """Return the ROS type name, e.g. ``'sensor_msgs/msg/Imu'``."""
        module = self.msg_type.__module__.split('.')[0]
        return f'{module}/msg/{self.msg_type.__name__}'


def _in(name, msg_type, representation, extract, carries_position, content):
    return Topic(name, 'in', msg_type, representation, extract, carries_position, content)


def _out(name, msg_type, representation, write, carries_position, content):
    return Topic(name, 'out', msg_type, representation, write, carries_position, content)


#: Input topics, in the order of the docs table (and of the ``inputs`` default).
INPUTS = (
    _in('pose', PoseStamped, 'quaternion',
        quaternion_input('pose.orientation', position='pose.position'), True,
        '`pose.orientation` (position kept for `~/out/pose`)'),
    _in('quaternion', QuaternionStamped, 'quaternion', quaternion_input('quaternion'), False,
        '`quaternion`'),
    _in('euler', Vector3Stamped, 'euler', vector_input('vector'), False,
        '`x, y, z` = the three angles of `euler_convention`, in its order'),
    _in('rodrigues', Vector3Stamped, 'rodrigues', vector_input('vector'), False,
        'Gibbs vector, axis * tan(angle / 2)'),
    _in('rotation_vector', Vector3Stamped, 'rotation_vector', vector_input('vector'), False,
        'axis * angle'),
    _in('imu', Imu, 'quaternion', quaternion_input('orientation', check=check_imu_orientation),
        False, '`orientation`'),
    _in('odom', Odometry, 'quaternion',
        quaternion_input('pose.pose.orientation', position='pose.pose.position'), True,
        '`pose.pose.orientation` (position kept)'),
    _in('transform', TransformStamped, 'quaternion',
        quaternion_input('transform.rotation', position='transform.translation'), True,
        '`transform.rotation` (translation kept)'),
    _in('pose_cov', PoseWithCovarianceStamped, 'quaternion',
        found_quaternion_input('geometry_msgs/msg/PoseWithCovarianceStamped',
                               position='pose.pose.position'), True,
        '`pose.pose.orientation` (position kept; the covariance is ignored)'),
)

#: Output topics, in the order of the docs table (and of the ``outputs`` default).
OUTPUTS = (
    _out('quaternion', QuaternionStamped, 'quaternion', write_quaternion, False,
         'canonical unit quaternion (w >= 0); with `continuous`: the sign nearest the previous '
         'output'),
    _out('euler', Vector3Stamped, 'euler', write_vector, False,
         'the three angles of `euler_convention`, in its order; with `continuous`: nearest the '
         'previous output, may leave the principal ranges'),
    _out('rodrigues', Vector3Stamped, 'rodrigues', write_vector, False, 'Gibbs vector'),
    _out('rotation_vector', Vector3Stamped, 'rotation_vector', write_vector, False,
         'axis * angle; with `continuous`: the angle goes on past 180 degrees'),
    _out('pose', PoseStamped, 'quaternion', write_pose, True,
         "position of a pose-like input (pose, pose_cov, odom, transform's translation; zero "
         'for angle inputs), canonical orientation (also with `continuous`)'),
)

#: Every topic, inputs first.
TOPICS = INPUTS + OUTPUTS

#: Input name -> Topic.
INPUT = {topic.name: topic for topic in INPUTS}

#: Output name -> Topic.
OUTPUT = {topic.name: topic for topic in OUTPUTS}

#: Input names, in table order.
INPUT_NAMES = tuple(INPUT)

#: Output names, in table order.
OUTPUT_NAMES = tuple(OUTPUT)

#: The conversion service (rot_convert_interfaces/srv/ConvertRotation).
SERVICE = '~/convert'

#: The diagnostics topic (diagnostic_msgs/DiagnosticArray); global, as diagnostic_aggregator
#: expects.
DIAGNOSTICS = '/diagnostics'
