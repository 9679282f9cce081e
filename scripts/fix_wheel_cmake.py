"""
Point the ROS wheels' CMake export files at this venv's Python and numpy include directories.

The ROS 2 Jazzy wheels on PyPI ship CMake export files (for example
``share/geometry_msgs/cmake/export_geometry_msgs__rosidl_generator_pyExport.cmake``) that name the
include directories of the machine that built them: ``/opt/python/cp3XX-cp3XX/include/python3.X``
and that prefix's ``numpy/_core/include``. CMake refuses imported targets whose include directories
do not exist, so ``colcon build`` of any interface package fails until they point at real ones.

This is the project's one workaround for that defect. It edits only the copies inside the venv it
runs in (``sys.prefix``), is idempotent, and prints what it changed.
"""

import pathlib
import re
import sys
import sysconfig

import numpy

BUILD_MACHINE_INCLUDE = re.compile(
    r'/opt/python/cp3\d+-cp3\d+/(?:'
    r'(?P<python>include/python3\.\d+)'
    r'|(?P<numpy>lib/python3\.\d+/site-packages/numpy/_core/include))'
)


def main():
    """Rewrite the build-machine include directories in this venv's CMake export files."""
    python_include = sysconfig.get_paths()['include']
    numpy_include = numpy.get_include()
    for needed in (python_include, numpy_include):
        if not pathlib.Path(needed).is_dir():
            sys.exit(f'fix_wheel_cmake: include directory {needed} does not exist')

    def replace(match):
        return python_include if match.group('python') else numpy_include

    changed = 0
    for path in pathlib.Path(sys.prefix, 'share').glob('*/cmake/*.cmake'):
        text = path.read_text()
        fixed = BUILD_MACHINE_INCLUDE.sub(replace, text)
        if fixed != text:
            path.write_text(fixed)
            changed += 1
    print(f'fix_wheel_cmake: {changed} CMake export files now use {python_include} '
          f'and {numpy_include}')


if __name__ == '__main__':
    main()
