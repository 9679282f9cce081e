"""
The ``rot-convert`` command: dispatches to its commands (``python -m rot_convert.cli`` too).

- ``rot-convert FROM TO [VALUES...] ...`` and ``rot-convert --list``: convert without ROS
  (:mod:`rot_convert.commands.convert`);
- ``rot-convert echo TOPIC ...``: a live ROS topic's orientations
  (:mod:`rot_convert.commands.echo`);
- ``rot-convert bag BAG ...``: recorded bags (:mod:`rot_convert.bag.command`).

Each command's module is imported only when it is used. For ``echo`` the stop flag is installed
first, so that a Ctrl-C while the echo module, the core and rclpy are imported is a clean stop
(:mod:`rot_convert.startup`). This module imports only the standard library.
"""

import sys

from rot_convert.startup import StopFlag


def main(argv=None):
    """Run rot-convert; return the process exit code (each command's help lists its codes)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ['echo']:
        # Ctrl-C is recorded from here on, while the echo module (and later rclpy) is imported.
        stop = StopFlag().install()
        try:
            from rot_convert.commands.echo import main as echo_main
            return echo_main(argv[1:], stop=stop)
        finally:
            stop.restore()
    if argv[:1] == ['bag']:
        from rot_convert.bag.command import main as bag_main  # imports rosbags only when used
        return bag_main(argv[1:])
    from rot_convert.commands.convert import main as convert_main
    return convert_main(argv)


if __name__ == '__main__':
    sys.exit(main())
