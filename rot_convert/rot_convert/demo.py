"""`python -m rot_convert.demo`: the live demo, which lives in :mod:`rot_convert.ros.demo`."""

import sys

from rot_convert.ros.demo import main

if __name__ == '__main__':
    sys.exit(main())
