from glob import glob
import importlib.util
import os

from setuptools import find_packages, setup

package_name = 'rot_convert'


def _startup():
    """Return rot_convert/startup.py loaded by its path (the package is not installed yet)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), package_name, 'startup.py')
    spec = importlib.util.spec_from_file_location('rot_convert_startup', path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# Console scripts that import their entry point directly (start-up signal safety, see there).
_startup().install_script_writer()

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
