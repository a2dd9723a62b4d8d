from glob import glob

from setuptools import find_packages, setup

package_name = 'multi_agent_docking'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    package_data={package_name: ['policies/*']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='spacegnc maintainers',
    maintainer_email='maintainers@spacegnc.dev',
    description='Paper 004 multi-agent docking: MAPPO, LQR, comm constraints, campaign, nodes.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'docking_plant = multi_agent_docking.docking_plant_node:main',
            'docking_guidance = multi_agent_docking.docking_guidance_node:main',
            'comm_link = multi_agent_docking.comm_link_node:main',
        ],
        'spacegnc.systems': ['docking = multi_agent_docking.campaign:SYSTEM'],
        'spacegnc.trainers': ['docking = multi_agent_docking.training:register'],
        'spacegnc.launchers': ['docking = multi_agent_docking.graph:launch'],
    },
)
