"""
The bare rclpy relay the node is measured against: PoseStamped in -> the same PoseStamped out.

Nothing else happens per message: no conversion, no copy, no allocation beyond what rclpy does to
take and publish the message. It uses the same executor choice as the node
(``ROT_CONVERT_EXECUTOR=events`` -> ``rclpy.experimental.EventsExecutor``, otherwise
``SingleThreadedExecutor``) and takes the QoS on the command line so the benchmark can give it the
node's QoS.

    python bench/relay.py --in /bench/relay/in --out /bench/relay/out --reliable --depth 1000
"""

import argparse
import os
import sys

from geometry_msgs.msg import PoseStamped
import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy


def make_executor():
    """Return the executor named by ROT_CONVERT_EXECUTOR, as the node picks it."""
    if os.environ.get('ROT_CONVERT_EXECUTOR', '').strip().lower() == 'events':
        from rclpy.experimental import EventsExecutor

        return EventsExecutor()
    return SingleThreadedExecutor()


class Relay(Node):
    def __init__(self, topic_in, topic_out, sub_qos, pub_qos):
        super().__init__('bench_relay')
        self._pub = self.create_publisher(PoseStamped, topic_out, pub_qos)
        self.create_subscription(PoseStamped, topic_in, self._pub.publish, sub_qos)


def main(argv=None):
    argv = sys.argv if argv is None else argv
    ros_argv = rclpy.utilities.remove_ros_args(argv)
    parser = argparse.ArgumentParser()
    parser.add_argument('--in', dest='topic_in', default='/bench/relay/in')
    parser.add_argument('--out', dest='topic_out', default='/bench/relay/out')
    parser.add_argument('--reliable', action='store_true', help='reliable subscription')
    parser.add_argument('--depth', type=int, default=10, help='subscription depth')
    parser.add_argument('--pub-depth', type=int, default=10, help='publisher depth (reliable)')
    args = parser.parse_args(ros_argv[1:])
    sub_qos = QoSProfile(depth=args.depth, reliability=(
        ReliabilityPolicy.RELIABLE if args.reliable else ReliabilityPolicy.BEST_EFFORT))
    pub_qos = QoSProfile(depth=args.pub_depth, reliability=ReliabilityPolicy.RELIABLE)
    rclpy.init(args=argv)
    node = None
    executor = make_executor()  # after init: EventsExecutor binds the context it finds
    try:
        node = Relay(args.topic_in, args.topic_out, sub_qos, pub_qos)
        executor.add_node(node)
        print('relay ready: %s' % type(executor).__name__, flush=True)
        # A spin_once loop, not spin(): EventsExecutor.spin() of this rclpy delivers nothing from
        # other processes (as the node's main() notes); the same loop for both executors.
        while rclpy.ok():
            executor.spin_once(timeout_sec=0.5)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
