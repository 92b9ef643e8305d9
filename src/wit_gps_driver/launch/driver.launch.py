"""Launch the WitMotion driver with a parameters file (default: the package's config/driver.yaml)."""

from lakecover_common.launch import node_with_params


def generate_launch_description():
    return node_with_params('wit_gps_driver', 'driver', 'wit_gps_driver', 'driver.yaml')
