import sys
from glob import glob

from setuptools import find_packages, setup

package_name = 'lakecover_bringup'
# `ros2 run` finds lib/<package>/<short name>, written by colcon's `setup.py install` (or develop);
# a pip wheel only gets the package-named commands, so no two packages clash on PATH.
ROS2_RUN_NAMES = (
    ['recorder = lakecover_bringup.recorder_node:main', 'preflight = lakecover_bringup.preflight:main']
    if {'install', 'develop'} & set(sys.argv)
    else []
)

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
        ('share/' + package_name + '/config', glob('config/*.yaml')),  # config/jetyak.yaml links to the repo's
        ('share/' + package_name + '/rviz', glob('rviz/*.rviz')),
        ('share/' + package_name + '/deploy/udev', glob('deploy/udev/*')),
        ('share/' + package_name + '/deploy/systemd', glob('deploy/systemd/*')),
        ('share/' + package_name + '/deploy/network', glob('deploy/network/*')),
        ('share/' + package_name + '/deploy', glob('deploy/jetyak*')),
    ],
    install_requires=[
        'setuptools',
        'lakecover_common',
        'lakecover_planner',
        'wit_gps_driver',
        'dragonfly_radar_driver',
        'obstacle_monitor',
        'lakecover_progress',
        'numpy',
        'scipy',
        'rosbags',
        'pyyaml',
    ],
    extras_require={'test': ['pytest']},
    zip_safe=False,
    maintainer='lakecover developers',
    maintainer_email='lakecover@users.noreply.github.com',
    description='Whole-boat launch, drive recorder, preflight check and deployment files for the Jetyak.',
    license='Apache-2.0',
    python_requires='>=3.10',
    entry_points={
        'console_scripts': [
            'lakecover-recorder = lakecover_bringup.recorder_node:main',
            'lakecover-preflight = lakecover_bringup.preflight:main',
            *ROS2_RUN_NAMES,
        ],
    },
)
