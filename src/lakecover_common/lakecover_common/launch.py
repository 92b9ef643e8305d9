"""Launch helper (ROS 2 only): one node with a parameters file, default from its package's config/."""

from __future__ import annotations

from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def node_with_params(package: str, executable: str, name: str, config: str) -> LaunchDescription:
    """Launch ``executable`` of ``package`` as ``name``; ``params_file`` defaults to share/config/``config``."""
    default = str(Path(get_package_share_directory(package)) / 'config' / config)
    return LaunchDescription(
        [
            DeclareLaunchArgument('params_file', default_value=default, description=f'{name} parameters YAML'),
            Node(
                package=package,
                executable=executable,
                name=name,
                parameters=[LaunchConfiguration('params_file')],
                output='screen',
            ),
        ]
    )
