from glob import glob

from setuptools import find_packages, setup

package_name = 'space_manipulator_dynamics'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/urdf', glob(package_name + '/urdf/*.urdf')),
    ],
    package_data={package_name: ['urdf/*.urdf']},
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='spacegnc maintainers',
    maintainer_email='maintainers@spacegnc.dev',
    description='Free-flying / free-floating space manipulator dynamics on Pinocchio.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={'console_scripts': [
        'plant_sim = space_manipulator_dynamics.plant_sim_node:main',
        'state_publisher = space_manipulator_dynamics.state_publisher_node:main',
    ]},
)
