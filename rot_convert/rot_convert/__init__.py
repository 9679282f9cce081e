"""
rot_convert: convert 3-D rotation representations (ROS 2 package).

The math lives in :mod:`rot_convert.core` (no ROS imports); its docstring states the conventions.
Importing this package never imports rclpy.

"""

from rot_convert.core import *  # noqa: F401,F403
from rot_convert.core import __all__  # noqa: F401
