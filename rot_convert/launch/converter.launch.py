"""
Launch the rot_convert converter node.

    ros2 launch rot_convert converter.launch.py namespace:=robot1 in_imu:=/imu/data
    ros2 launch rot_convert converter.launch.py params_file:=/path/to/my_converter.yaml

Arguments: ``namespace`` (default none), ``node_name`` (default rot_convert), ``params_file``
(default the installed config/converter.yaml), ``log_level`` (default info), and one remap
argument per topic of the node's topic table (rot_convert.ros.topics), ``in_<name>`` /
``out_<name>`` (default empty: no remap), e.g. ``in_imu:=/imu/data`` subscribes ``~/in/imu`` to
``/imu/data``, ``in_pose_cov:=/amcl_pose`` ``~/in/pose_cov`` to AMCL's pose.

The launch ends with the node: when the converter exits, launch shuts down, and exits non-zero
if the converter did (e.g. 2 for a bad parameter in ``params_file``; launch itself exits 1, as
for any error it reports). Colour codes only on a terminal: the node gets a pseudo-terminal
(``emulate_tty``) only when launch's own stdout is one, so redirected logs are plain text.
"""

import os
import sys

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction, RegisterEventHandler, Shutdown
from launch.event_handlers import OnProcessExit
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from rot_convert.ros.topics import TOPICS


class ConverterExitError(RuntimeError):
    """The converter exited with a non-zero code; launch reports it and exits non-zero."""


def _failed(context, reason):
    # launch turns an exception in an action into its own non-zero exit (LaunchService.run).
    raise ConverterExitError(reason)


def _on_exit(event, context):
    """End the launch with the converter: Shutdown, and a non-zero exit if it failed."""
    reason = f'the converter exited with code {event.returncode}'
    actions = [Shutdown(reason=reason)]
    if event.returncode != 0:
        actions.append(OpaqueFunction(function=_failed, args=[reason]))
    return actions


def _converter(context):
    remappings = []
    for topic in TOPICS:
        target = LaunchConfiguration(topic.launch_argument).perform(context)
        if target:
            remappings.append((topic.relative, target))
    node = Node(
        package='rot_convert',
        executable='converter',
        name=LaunchConfiguration('node_name'),
        namespace=LaunchConfiguration('namespace'),
        parameters=[LaunchConfiguration('params_file')],
        remappings=remappings,
        arguments=['--ros-args', '--log-level', LaunchConfiguration('log_level')],
        output='screen',
        emulate_tty=sys.stdout.isatty(),  # colour codes only on a terminal
    )
    return [node, RegisterEventHandler(OnProcessExit(target_action=node, on_exit=_on_exit))]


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
    for topic in TOPICS:
        arguments.append(DeclareLaunchArgument(
            topic.launch_argument, default_value='',
            description=f'Remap {topic.relative} ({topic.type_name}) to this topic (empty: no '
                        'remap).'))
    return LaunchDescription(arguments + [OpaqueFunction(function=_converter)])
