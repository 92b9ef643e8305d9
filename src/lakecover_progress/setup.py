import sys
from glob import glob

from setuptools import find_packages, setup

package_name = 'lakecover_progress'
# `ros2 run` finds lib/<package>/<short name>, written by colcon's `setup.py install` (or develop);
# a pip wheel only gets the package-named commands, so no two packages clash on PATH.
ROS2_RUN_NAMES = ['progress = lakecover_progress.node:main'] if {'install', 'develop'} & set(sys.argv) else []

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=[
        'setuptools',
        'lakecover_common',
        'lakecover_planner',
        'lakecover_sim',
        'wit_gps_driver',
        'numpy',
        'scipy',
        'rasterio',
        'matplotlib',
    ],
    extras_require={'test': ['pytest']},
    zip_safe=False,
    maintainer='lakecover developers',
    maintainer_email='lakecover@users.noreply.github.com',
    description='Coverage progress: the lakebed the sensor saw along the real track, and the rest replanned.',
    license='Apache-2.0',
    python_requires='>=3.10',
    entry_points={
        'console_scripts': [
            'lakecover-progress-node = lakecover_progress.node:main',
            'lakecover-progress = lakecover_progress.cli:main',
            *ROS2_RUN_NAMES,
        ],
    },
)
