from setuptools import find_packages, setup

package_name = 'bio_compare'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['numpy', 'scipy', 'matplotlib', 'pandas', 'pyproj', 'PyYAML',
                      'rosbags>=0.11', 'soaring_common', 'soaring_sim'],
    zip_safe=True,
    maintainer='soaring developers',
    maintainer_email='dev@soaring.local',
    description='Reading run bags into tables; comparisons with field data',
    license='Apache-2.0',
    python_requires='>=3.11',
    # its commands are verbs of `soaring` (soaring_sim.command): soaring compare, soaring run_table
)
