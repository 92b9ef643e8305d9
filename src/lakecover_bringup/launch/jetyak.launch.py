"""Launch the whole boat from one parameters file: planner, GPS and radar drivers, obstacle
monitor, coverage progress and drive recorder (default: this package's config/jetyak.yaml),
and RViz on request.

    ros2 launch lakecover_bringup jetyak.launch.py [params_file:=FILE] [gps_port:=/dev/jetyak/gps]
        [can_interface:=socketcan] [can_channel:=can0] [bag_folder:=DIR] [follow_remaining:=false]
        [rviz:=true]

A device argument left empty keeps the parameters file's value. ``follow_remaining:=true``
points the monitor at the progress node's lakecover/path_remaining (off by default: see
FOLLOW_REMAINING in lakecover_bringup.core.boat). A node that dies is restarted after 2 s; the
systemd unit (deploy/systemd/jetyak.service) restarts the launch itself.
"""

from pathlib import Path

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from lakecover_bringup.core.boat import DEVICE_ARGUMENTS, FOLLOW_REMAINING, NODES, overrides, remappings

SHARE = Path(__file__).resolve().parents[1]  # share/lakecover_bringup (or the source package)
RESPAWN_DELAY_S = 2.0


def boat_nodes(context):
    """The boat's nodes, each with the parameters file and the device arguments given for it."""
    params_file = LaunchConfiguration('params_file').perform(context)
    extra = overrides({a.name: LaunchConfiguration(a.name).perform(context) for a in DEVICE_ARGUMENTS})
    follow = LaunchConfiguration(FOLLOW_REMAINING.name).perform(context)
    return [
        Node(
            package=n.package,
            executable=n.executable,
            name=n.name,
            parameters=[params_file, *([extra[n.name]] if n.name in extra else [])],
            remappings=remappings(n.name, follow),
            output='screen',
            respawn=True,
            respawn_delay=RESPAWN_DELAY_S,
        )
        for n in NODES
    ]


def generate_launch_description():
    return LaunchDescription(
        [
            DeclareLaunchArgument(
                'params_file', default_value=str(SHARE / 'config' / 'jetyak.yaml'), description='parameters YAML'
            ),
            *(
                DeclareLaunchArgument(a.name, default_value='', description=f'{a.description} (empty: params_file)')
                for a in DEVICE_ARGUMENTS
            ),
            DeclareLaunchArgument(
                FOLLOW_REMAINING.name, default_value='false', description=FOLLOW_REMAINING.description
            ),
            DeclareLaunchArgument('rviz', default_value='false', description='also start RViz with rviz/jetyak.rviz'),
            OpaqueFunction(function=boat_nodes),
            Node(
                package='rviz2',
                executable='rviz2',
                name='rviz2',
                arguments=['-d', str(SHARE / 'rviz' / 'jetyak.rviz')],
                condition=IfCondition(LaunchConfiguration('rviz')),
            ),
        ]
    )
