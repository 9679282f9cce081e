"""
Start the converter node with rclpy's EventsExecutor driven by a spin_once loop.

Measured with this rclpy (7.1.6 wheels): ``EventsExecutor().spin()`` in a process that receives
from another process delivers no message at all, while ``spin_once`` in a loop does. The node's
``ROT_CONVERT_EXECUTOR=events`` calls ``spin()``, so for the events rows the benchmark starts the
node through this wrapper (same node, same parameters, only the spinning differs):

    python bench/node_events.py --ros-args -p outputs:="['euler']"
"""

import sys

import rclpy
from rclpy.experimental import EventsExecutor

from rot_convert.ros.node import main


class LoopedEventsExecutor:
    """An EventsExecutor whose spin() is a spin_once loop; everything else is delegated."""

    def __init__(self):
        self._executor = EventsExecutor()

    def __getattr__(self, name):
        return getattr(self._executor, name)

    def spin(self):
        while rclpy.ok():
            self._executor.spin_once(timeout_sec=0.5)


if __name__ == '__main__':
    sys.exit(main(executor=LoopedEventsExecutor))
