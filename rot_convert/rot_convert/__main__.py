"""`python -m rot_convert [--ros-args ...]` starts the converter node."""

import sys

from rot_convert.ros.entry_points import converter

sys.exit(converter())
