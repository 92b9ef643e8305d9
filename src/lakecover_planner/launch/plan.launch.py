"""Launch the planner with a parameters file (default: the package's config/plan.yaml)."""

from lakecover_common.launch import node_with_params


def generate_launch_description():
    return node_with_params('lakecover_planner', 'plan', 'lakecover_planner', 'plan.yaml')
