"""
A bare rclpy ConvertRotation service: the floor the node's ~/convert is compared against.

It answers every request at once with ``success = True`` and the identity quaternion; no
conversion, no checks. It runs on the node's executor choice and spin code
(``rot_convert.ros.executors``, like bench/relay.py) with the default services QoS, so what it
loses under concurrent clients is the rclpy / DDS service stack's (ros2/rmw#372), not the node's.

    python bench/bare_service.py --service /bench/bare/convert
"""

import argparse
import pathlib
import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / 'rot_convert'))
from rot_convert.ros import executors  # noqa: E402 - the source tree, ahead of any installed copy
from rot_convert_interfaces.srv import ConvertRotation  # noqa: E402


class BareService(Node):
    """Answers ConvertRotation requests with success and the identity, nothing else."""

    def __init__(self, service):
        super().__init__('bench_bare_service')
        self.create_service(ConvertRotation, service, self._answer)

    @staticmethod
    def _answer(request, response):
        response.success = True
        response.quaternion.w = 1.0
        return response


def main(argv=None):
    """Serve until SIGINT or SIGTERM; return the exit code."""
    argv = sys.argv if argv is None else argv
    parser = argparse.ArgumentParser()
    parser.add_argument('--service', default='/bench/bare/convert')
    args = parser.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    rclpy.init(args=argv)
    node = None
    executor = executors.make_executor()
    try:
        node = BareService(args.service)
        executor.add_node(node)
        print('bare service ready: %s' % type(executor).__name__, flush=True)
        executors.spin(executor)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown(timeout_sec=5.0)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
