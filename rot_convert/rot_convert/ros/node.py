"""
The rot_convert converter node (minimal: the node issue fills it in).

For now it only reports itself on /diagnostics about once a second, which is enough to prove the
process, DDS and the message types work end to end.
"""

import sys

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node


class ConverterNode(Node):
    """Converts rotations between representations on topics and through a service."""

    def __init__(self, **kwargs):
        super().__init__('rot_convert', **kwargs)
        self._diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_timer(1.0, self._publish_diagnostics)

    def _publish_diagnostics(self):
        status = DiagnosticStatus(level=DiagnosticStatus.OK,
                                  name=f'{self.get_name()}: converter',
                                  hardware_id=self.get_fully_qualified_name(),
                                  message='running')
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self._diagnostics.publish(array)


def main(args=None):
    """Run the converter node until SIGINT or SIGTERM; exit code 0 on a clean stop."""
    rclpy.init(args=args)
    node = None
    try:
        node = ConverterNode()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
