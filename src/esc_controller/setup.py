from setuptools import find_packages, setup

package_name = 'esc_controller'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['numpy', 'soaring_common'],
    zip_safe=True,
    maintainer='soaring developers',
    maintainer_email='dev@soaring.local',
    description='Extremum-seeking lift-coefficient law and the ESC node',
    license='Apache-2.0',
    python_requires='>=3.11',
    entry_points={'console_scripts': ['esc_node = esc_controller.esc_node:main']},
)
