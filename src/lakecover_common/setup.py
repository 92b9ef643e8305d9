from setuptools import find_packages, setup

package_name = 'lakecover_common'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['py.typed']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools', 'numpy', 'pyproj', 'PyYAML', 'rosbags>=0.10', 'mcap', 'tqdm'],
    extras_require={'test': ['pytest']},
    zip_safe=False,
    maintainer='lakecover developers',
    maintainer_email='lakecover@users.noreply.github.com',
    description='Shared message conversion, bag, geodesy and parameter helpers for lakecover.',
    license='Apache-2.0',
    python_requires='>=3.10',
)
