"""Launch the obstacle monitor with a parameters file (default: the package's config/monitor.yaml)."""

from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description() -> LaunchDescription:
    default = str(Path(get_package_share_directory('obstacle_monitor')) / 'config' / 'monitor.yaml')
    return LaunchDescription(
        [
            DeclareLaunchArgument('params_file', default_value=default, description='driver parameters YAML'),
            Node(
                package='obstacle_monitor',
                executable='monitor',
                name='obstacle_monitor',
                parameters=[LaunchConfiguration('params_file')],
                output='screen',
            ),
        ]
    )
