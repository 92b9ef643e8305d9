import sys
from glob import glob

from setuptools import find_packages, setup

package_name = 'lakecover_planner'
# `ros2 run` finds lib/<package>/<short name>, written by colcon's `setup.py install` (or develop);
# a pip wheel only gets the package-named commands, so no two packages clash on PATH.
ROS2_RUN_NAMES = ['plan = lakecover_planner.node:main'] if {'install', 'develop'} & set(sys.argv) else []

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['data/*.tif', 'data/leaflet/*']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=[
        'setuptools',
        'lakecover_common',
        'numpy',
        'scipy',
        'rasterio',
        'pyproj',
        'matplotlib',
        'contourpy',  # shore rings (core/lines/rings.py); matplotlib needs it too
        'python-tsp',
        'fast-tsp>=0.2',
        'shapely>=2.0',  # lines-mode swath polygons (export_lines.py)
    ],
    extras_require={'test': ['pytest']},
    zip_safe=False,
    maintainer='lakecover developers',
    maintainer_email='lakecover@users.noreply.github.com',
    description='Depth-sensitive lakebed coverage planning for an autonomous surface vehicle.',
    license='Apache-2.0',
    python_requires='>=3.10',
    entry_points={
        'console_scripts': [
            'lakecover-plan-node = lakecover_planner.node:main',
            'lakecover-plan = lakecover_planner.cli:main',
            *ROS2_RUN_NAMES,
        ],
    },
)
