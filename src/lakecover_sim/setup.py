from glob import glob

from setuptools import find_packages, setup

package_name = 'lakecover_sim'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['data/*.geojson', 'data/*.yaml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob(package_name + '/data/*.yaml')),
    ],
    install_requires=[
        'setuptools',
        'lakecover_common',
        'lakecover_planner',
        'wit_gps_driver',
        'dragonfly_radar_driver',
        'obstacle_monitor',
        'numpy',
        'PyYAML',
    ],
    extras_require={'test': ['pytest']},
    zip_safe=False,
    maintainer='lakecover developers',
    maintainer_email='lakecover@users.noreply.github.com',
    description='Jetyak survey-drive simulator (sensor bytes and CAN frames as bags) and the offline pipeline replay.',
    license='Apache-2.0',
    python_requires='>=3.10',
    entry_points={
        'console_scripts': [
            'lakecover-sim = lakecover_sim.cli:main',
            'lakecover-replay = lakecover_sim.replay:main',
        ],
    },
)
