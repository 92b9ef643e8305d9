"""Launch the obstacle monitor with a parameters file (default: the package's config/monitor.yaml)."""

from lakecover_common.launch import node_with_params


def generate_launch_description():
    return node_with_params('obstacle_monitor', 'monitor', 'obstacle_monitor', 'monitor.yaml')
