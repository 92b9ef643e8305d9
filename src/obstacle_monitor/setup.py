import sys
from glob import glob

from setuptools import find_packages, setup

package_name = 'obstacle_monitor'
# `ros2 run` finds lib/<package>/<short name>, written by colcon's `setup.py install` (or develop);
# a pip wheel only gets the package-named commands, so no two packages clash on PATH.
ROS2_RUN_NAMES = ['monitor = obstacle_monitor.node:main'] if {'install', 'develop'} & set(sys.argv) else []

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
    install_requires=['setuptools', 'lakecover_common'],
    extras_require={'test': ['pytest', 'dragonfly_radar_driver', 'wit_gps_driver']},
    zip_safe=False,
    maintainer='lakecover developers',
    maintainer_email='lakecover@users.noreply.github.com',
    description='Obstacle monitor: reroutes the lakecover path around radar obstacles.',
    license='Apache-2.0',
    python_requires='>=3.10',
    entry_points={
        'console_scripts': [
            'obstacle-monitor = obstacle_monitor.node:main',
            'obstacle-monitor-replay = obstacle_monitor.replay:main',
            *ROS2_RUN_NAMES,
        ],
    },
)
