"""
The converter node's topic table: one record per topic, the one source of names and types.

Every topic is private: ``~/in/<name>`` and ``~/out/<name>``, i.e.
``/<namespace>/<node name>/in/<name>``. Settings (``inputs``/``outputs``), the node, the launch
file (one remap argument per topic), the demo, the docs tables and the tests read this table.
Its data (names, type names, representations, contents) is
:mod:`rot_convert.orientations.topics`, which imports no rclpy (the bag tool's ``--write`` reads
it); this module adds what is bound to rclpy: the message class and the adapter of
:mod:`rot_convert.ros.messages`. A new input is one more record there.

"""

from dataclasses import dataclass

from rot_convert.orientations import topics as data
from rot_convert.orientations.fields import message_class
from rot_convert.ros.messages import (
    quaternion_input,
    vector_input,
    write_pose,
    write_quaternion,
    write_vector,
)


@dataclass(frozen=True, slots=True)
class Topic:
    """
    One topic of the node: its :class:`rot_convert.orientations.topics.TopicData`, bound to rclpy.

    ``name``, ``direction``, ``representation``, ``carries_position`` and ``content`` are the
    data's (see there); ``type_name`` is derived from the message class. Added here:

    Attributes
    ----------
    msg_type : type
        The message class.
    adapter : callable
        Input: the extractor ``extract(msg) -> (values, position, norm)``; output: the writer
        ``write(out, values, position)`` (see :mod:`rot_convert.ros.messages`).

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


#: The writer of each output message type.
_WRITERS = {'geometry_msgs/msg/QuaternionStamped': write_quaternion,
            'geometry_msgs/msg/Vector3Stamped': write_vector,
            'geometry_msgs/msg/PoseStamped': write_pose}


def _adapter(topic):
    if topic.direction == 'out':
        return _WRITERS[topic.type_name]
    if topic.vector is not None:
        return vector_input(topic.vector)
    return quaternion_input(topic.type_name, position=topic.position)


def _topic(topic):
    return Topic(topic.name, topic.direction, message_class(topic.type_name),
                 topic.representation, _adapter(topic), topic.carries_position, topic.content)


#: Input topics, in the order of the docs table (and of the ``inputs`` default).
INPUTS = tuple(map(_topic, data.INPUTS))

#: Output topics, in the order of the docs table (and of the ``outputs`` default).
OUTPUTS = tuple(map(_topic, data.OUTPUTS))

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
