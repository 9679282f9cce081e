from glob import glob
import os

from setuptools import find_packages, setup

package_name = 'rot_convert'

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
            'demo = rot_convert.ros.demo:main',
            'rot-convert = rot_convert.cli:main',
            'echo = rot_convert.ros.echo:main',
            'bag = rot_convert.bag.command:main',
        ],
    },
)
