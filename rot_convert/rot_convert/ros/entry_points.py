"""
The node executables: ``converter`` (also ``python -m rot_convert``) and ``managed_converter``.

Each installs the process's stop flag (:data:`rot_convert.startup.STOP`) before it imports the
node, so that even a signal during the node's slow imports (rclpy, numpy, the message types) is
a clean stop; :func:`rot_convert.ros.lifecycle.run` then runs the node. This module imports
only the standard library at import time.

"""

from rot_convert.startup import STOP


def converter():
    """Run the converter node; return the exit code (0 stopped, 2 cannot start)."""
    STOP.install()
    from rot_convert.ros.node import main

    return main()


def managed_converter():
    """Run the managed (lifecycle) converter node; return the exit code, as :func:`converter`."""
    STOP.install()
    from rot_convert.ros.managed import main

    return main()
