"""Launch the DragonFly radar driver with a parameters file (default: the package's config/driver.yaml)."""

from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description() -> LaunchDescription:
    default = str(Path(get_package_share_directory('dragonfly_radar_driver')) / 'config' / 'driver.yaml')
    return LaunchDescription(
        [
            DeclareLaunchArgument('params_file', default_value=default, description='driver parameters YAML'),
            Node(
                package='dragonfly_radar_driver',
                executable='driver',
                name='dragonfly_radar_driver',
                parameters=[LaunchConfiguration('params_file')],
                output='screen',
            ),
        ]
    )
