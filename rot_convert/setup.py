from glob import glob
import os

from setuptools import find_packages, setup
from setuptools.command import easy_install

package_name = 'rot_convert'

#: The console scripts that ``setup.py install`` / ``develop`` (colcon) write to lib/rot_convert.
#: setuptools' own template imports importlib.metadata and looks the entry point up first (35 to
#: 85 ms on a loaded machine), a window in which Ctrl-C ends in a traceback; this one imports the
#: entry point directly, as pip's scripts do, so the tools install their handlers sooner.
SCRIPT_TEMPLATE = """\
# -*- coding: utf-8 -*-
# rot_convert console script: imports its entry point directly (no importlib.metadata look-up).
import sys

from {module} import {function}

if __name__ == '__main__':
    sys.exit({function}())
"""


class DirectScriptWriter(easy_install.ScriptWriter):
    """Write console scripts that import their entry point directly."""

    @classmethod
    def get_args(cls, dist, header=None):
        """Yield (name, text) of each console script, as setuptools' ScriptWriter does."""
        header = cls.get_header() if header is None else header
        for name, entry_point in dist.get_entry_map('console_scripts').items():
            cls._ensure_safe_name(name)
            text = SCRIPT_TEMPLATE.format(module=entry_point.module_name,
                                          function='.'.join(entry_point.attrs))
            yield from cls._get_script_args('console', name, header, text)


# install_scripts and develop look the writer up in easy_install's namespace when they run.
easy_install.ScriptWriter = DirectScriptWriter

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        (os.path.join('share', package_name, 'launch'), glob('launch/*.launch.py')),
        (os.path.join('share', package_name, 'config'), glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='rot_convert developers',
    maintainer_email='rot-convert@example.com',
    description='Converts 3-D rotation representations: a core library, a node and a service.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'converter = rot_convert.ros.lifecycle:converter',
            'managed_converter = rot_convert.ros.lifecycle:managed_converter',
            'demo = rot_convert.ros.demo:main',
            'rot-convert = rot_convert.cli:main',
            'echo = rot_convert.ros.echo:main',
            'bag = rot_convert.bag.command:main',
        ],
    },
)
