from glob import glob
import importlib.util
import os

from setuptools import find_packages, setup
from setuptools.command import easy_install

package_name = 'rot_convert'


def _script_template():
    """Return rot_convert/startup.py's SCRIPT_TEMPLATE (the package is not installed yet)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), package_name, 'startup.py')
    spec = importlib.util.spec_from_file_location('rot_convert_startup', path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.SCRIPT_TEMPLATE


class DirectScriptWriter(easy_install.ScriptWriter):
    """Write console scripts that import their entry point directly (see startup.py)."""

    direct_template = _script_template()

    @classmethod
    def get_args(cls, dist, header=None):
        """Yield (name, text) of each console script, as setuptools' ScriptWriter does."""
        header = cls.get_header() if header is None else header
        for name, entry_point in dist.get_entry_map('console_scripts').items():
            cls._ensure_safe_name(name)
            text = cls.direct_template.format(module=entry_point.module_name,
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
            'converter = rot_convert.ros.entry_points:converter',
            'managed_converter = rot_convert.ros.entry_points:managed_converter',
            'demo = rot_convert.ros.demo:main',
            'rot-convert = rot_convert.cli:main',
            'echo = rot_convert.commands.echo:main',
            'bag = rot_convert.bag.command:main',
        ],
    },
)
