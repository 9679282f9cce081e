"""
The bare rclpy relays the node is measured against: the floors of a node with one and five outputs.

- ``--outputs 1``: PoseStamped in -> the same PoseStamped out, on ``--out``. Nothing else happens
  per message: no conversion, no copy, no allocation beyond what rclpy does to take and publish
  the message.
- ``--outputs 5``: PoseStamped in -> the five messages of the node's output types on
  ``<out>/quaternion`` (QuaternionStamped), ``<out>/euler``, ``<out>/rodrigues``,
  ``<out>/rotation_vector`` (Vector3Stamped) and ``<out>/pose`` (PoseStamped). Their values are
  computed once at start-up; per message only the header is copied in, as the node does it
  (``out.header = msg.header`` on a reused message), and each is published. Nothing is
  converted: this is the floor of any node with the node's five outputs.

It runs on the node's own executor choice and spin code (``rot_convert.ros.executors``:
``ROT_CONVERT_EXECUTOR``, events by default, or single) and takes the QoS on the command line so
the benchmark can give it the node's QoS. Its outputs are the node's topic table's.

    python bench/relay.py --in /bench/relay/in --out /bench/relay/out --reliable --depth 1000
    python bench/relay.py --outputs 5 --in /bench/relay5/in --out /bench/relay5/out --reliable
"""

import argparse
import pathlib
import sys

from geometry_msgs.msg import PoseStamped, QuaternionStamped
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / 'rot_convert'))
from rot_convert.ros import executors  # noqa: E402 - the source tree, ahead of any installed copy
from rot_convert.ros.topics import OUTPUTS  # noqa: E402

#: The node's five outputs (topic suffix, message type), in its order.
FIVE_OUTPUTS = tuple((topic.name, topic.msg_type) for topic in OUTPUTS)
#: What the five-output relay publishes: the rotation of 0.2 rad about x, in every output (sxyz
#: Euler angles, Gibbs vector tan(0.1) x, rotation vector 0.2 x), precomputed.
_X, _W = 0.09983341664682815, 0.9950041652780258  # sin(0.1), cos(0.1)
FIVE_VALUES = {'quaternion': (_X, 0.0, 0.0, _W), 'euler': (0.2, 0.0, 0.0),
               'rodrigues': (0.10033467208545055, 0.0, 0.0), 'rotation_vector': (0.2, 0.0, 0.0),
               'pose': (_X, 0.0, 0.0, _W)}


def _filled(name, msg_type):
    msg = msg_type()
    values = FIVE_VALUES[name]
    if msg_type is QuaternionStamped:
        q = msg.quaternion
        q.x, q.y, q.z, q.w = values
    elif msg_type is PoseStamped:
        q = msg.pose.orientation
        q.x, q.y, q.z, q.w = values
    else:
        v = msg.vector
        v.x, v.y, v.z = values
    return msg


class Relay(Node):
    """PoseStamped in, the same message out."""

    def __init__(self, topic_in, topic_out, sub_qos, pub_qos):
        super().__init__('bench_relay')
        self._pub = self.create_publisher(PoseStamped, topic_out, pub_qos)
        self.create_subscription(PoseStamped, topic_in, self._pub.publish, sub_qos)


class FiveRelay(Node):
    """PoseStamped in, five precomputed messages of the node's output types out, header copied."""

    def __init__(self, topic_in, topic_out, sub_qos, pub_qos):
        super().__init__('bench_relay5')
        self._outputs = tuple(
            (self.create_publisher(msg_type, f'{topic_out}/{name}', pub_qos),
             _filled(name, msg_type)) for name, msg_type in FIVE_OUTPUTS)
        self.create_subscription(PoseStamped, topic_in, self._on_message, sub_qos)

    def _on_message(self, msg):
        header = msg.header
        for publisher, out in self._outputs:
            out.header = header
            publisher.publish(out)


def main(argv=None):
    """Run a relay until SIGINT or SIGTERM; return the exit code."""
    argv = sys.argv if argv is None else argv
    ros_argv = rclpy.utilities.remove_ros_args(argv)
    parser = argparse.ArgumentParser()
    parser.add_argument('--in', dest='topic_in', default='/bench/relay/in')
    parser.add_argument('--out', dest='topic_out', default='/bench/relay/out')
    parser.add_argument('--outputs', type=int, choices=(1, 5), default=1,
                        help="1: forward the message; 5: publish the node's five output types")
    parser.add_argument('--reliable', action='store_true', help='reliable subscription')
    parser.add_argument('--depth', type=int, default=10, help='subscription depth')
    parser.add_argument('--pub-depth', type=int, default=10, help='publisher depth (reliable)')
    args = parser.parse_args(ros_argv[1:])
    sub_qos = QoSProfile(depth=args.depth, reliability=(
        ReliabilityPolicy.RELIABLE if args.reliable else ReliabilityPolicy.BEST_EFFORT))
    pub_qos = QoSProfile(depth=args.pub_depth, reliability=ReliabilityPolicy.RELIABLE)
    rclpy.init(args=argv)
    node = None
    executor = executors.make_executor()  # after init: EventsExecutor binds the context
    try:
        relay = Relay if args.outputs == 1 else FiveRelay
        node = relay(args.topic_in, args.topic_out, sub_qos, pub_qos)
        executor.add_node(node)
        print('relay ready: %d output(s), %s' % (args.outputs, type(executor).__name__),
              flush=True)
        executors.spin(executor)  # the node's spin: EventsExecutor in slices, others spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
