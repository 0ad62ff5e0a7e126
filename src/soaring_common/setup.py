from setuptools import find_packages, setup

package_name = 'soaring_common'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['numpy', 'PyYAML', 'rosbags>=0.11', 'tqdm'],
    zip_safe=True,
    maintainer='soaring developers',
    maintainer_email='dev@soaring.local',
    description='Message contract, simulation time, parameter handling and spin loop shared by '
                'the soaring nodes',
    license='Apache-2.0',
    python_requires='>=3.11',
    entry_points={'console_scripts': []},
)
