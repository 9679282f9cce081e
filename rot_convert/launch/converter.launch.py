"""
Launch the rot_convert converter node.

    ros2 launch rot_convert converter.launch.py namespace:=robot1 in_imu:=/imu/data
    ros2 launch rot_convert converter.launch.py params_file:=/path/to/my_converter.yaml

Arguments: ``namespace`` (default none), ``node_name`` (default rot_convert), ``params_file``
(default the installed config/converter.yaml), ``log_level`` (default info), and one remap
argument per topic, ``in_<name>`` / ``out_<name>`` (default empty: no remap), e.g.
``in_imu:=/imu/data`` subscribes ``~/in/imu`` to ``/imu/data``.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

INPUTS = ('pose', 'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'imu', 'odom',
          'transform')
OUTPUTS = ('quaternion', 'euler', 'rodrigues', 'rotation_vector', 'pose')
REMAPS = tuple(('in', name) for name in INPUTS) + tuple(('out', name) for name in OUTPUTS)


def _converter(context):
    remappings = []
    for direction, name in REMAPS:
        target = LaunchConfiguration(f'{direction}_{name}').perform(context)
        if target:
            remappings.append((f'~/{direction}/{name}', target))
    return [Node(
        package='rot_convert',
        executable='converter',
        name=LaunchConfiguration('node_name'),
        namespace=LaunchConfiguration('namespace'),
        parameters=[LaunchConfiguration('params_file')],
        remappings=remappings,
        arguments=['--ros-args', '--log-level', LaunchConfiguration('log_level')],
        output='screen',
        emulate_tty=True,
    )]


def generate_launch_description():
    """Declare the arguments and the converter node."""
    default_params = os.path.join(
        get_package_share_directory('rot_convert'), 'config', 'converter.yaml')
    arguments = [
        DeclareLaunchArgument('namespace', default_value='',
                              description='Namespace of the node (e.g. robot1).'),
        DeclareLaunchArgument('node_name', default_value='rot_convert',
                              description='Name of the node.'),
        DeclareLaunchArgument('params_file', default_value=default_params,
                              description='Parameters file (see config/converter.yaml).'),
        DeclareLaunchArgument('log_level', default_value='info',
                              description='Log level: debug, info, warn, error or fatal.'),
    ]
    for direction, name in REMAPS:
        arguments.append(DeclareLaunchArgument(
            f'{direction}_{name}', default_value='',
            description=f'Remap ~/{direction}/{name} to this topic (empty: no remap).'))
    return LaunchDescription(arguments + [OpaqueFunction(function=_converter)])
