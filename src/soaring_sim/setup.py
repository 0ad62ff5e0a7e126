from setuptools import find_packages, setup

package_name = 'soaring_sim'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['numpy', 'PyYAML', 'matplotlib', 'tqdm', 'scipy', 'casadi',
                      'dask[distributed]', 'rosbags>=0.11', 'mcap', 'zstandard',
                      'soaring_common', 'wind_sensor', 'esc_controller', 'soaring_guidance'],
    zip_safe=True,
    maintainer='soaring developers',
    maintainer_email='dev@soaring.local',
    description='Point-mass soaring model, closed-loop climb, dynamics and recorder nodes, '
                'graph launcher',
    license='Apache-2.0',
    python_requires='>=3.11',
    entry_points={'console_scripts': [
        'soaring = soaring_sim.command:main',
        'dynamics_node = soaring_sim.nodes.dynamics_node:main',
        'recorder_node = soaring_sim.nodes.recorder_node:main',
    ]},
    # Optional: the six-degree-of-freedom vehicle, and the compiled batch engine (without it
    # the sweeps fly on the numpy engine).
    extras_require={'jsbsim': ['jsbsim'], 'compiled': ['numba']},
)
