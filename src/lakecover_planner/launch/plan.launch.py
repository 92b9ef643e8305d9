"""Launch the planner with a parameters file (default: the package's config/plan.yaml)."""

from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description() -> LaunchDescription:
    default = str(Path(get_package_share_directory('lakecover_planner')) / 'config' / 'plan.yaml')
    return LaunchDescription(
        [
            DeclareLaunchArgument('params_file', default_value=default, description='planner parameters YAML'),
            Node(
                package='lakecover_planner',
                executable='plan',
                name='lakecover_planner',
                parameters=[LaunchConfiguration('params_file')],
                output='screen',
            ),
        ]
    )
