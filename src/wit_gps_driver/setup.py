import sys
from glob import glob

from setuptools import find_packages, setup

package_name = 'wit_gps_driver'
# `ros2 run` finds lib/<package>/<short name>, written by colcon's `setup.py install` (or develop);
# a pip wheel only gets the package-named commands, so no two packages clash on PATH.
ROS2_RUN_NAMES = ['driver = wit_gps_driver.node:main'] if {'install', 'develop'} & set(sys.argv) else []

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
    install_requires=['setuptools', 'lakecover_common', 'pyserial'],
    extras_require={'test': ['pytest', 'hypothesis']},
    zip_safe=False,
    maintainer='lakecover developers',
    maintainer_email='lakecover@users.noreply.github.com',
    description='WitMotion GPS/IMU serial driver for ROS 2.',
    license='Apache-2.0',
    python_requires='>=3.10',
    entry_points={
        'console_scripts': [
            'wit-gps-driver = wit_gps_driver.node:main',
            'wit-gps-decode = wit_gps_driver.cli:main',
            *ROS2_RUN_NAMES,
        ],
    },
)
