"""Launch the progress node with a parameters file (default: the package's config/progress.yaml)."""

from lakecover_common.launch import node_with_params


def generate_launch_description():
    return node_with_params('lakecover_progress', 'progress', 'lakecover_progress', 'progress.yaml')
