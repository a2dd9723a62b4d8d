from glob import glob

from setuptools import find_packages, setup

package_name = 'episode_bags'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='spacegnc maintainers',
    maintainer_email='maintainers@spacegnc.dev',
    description='Episode bags: crash-safe rosbag2 MCAP writer, reader and repair; recorder and '
                'replay nodes; spacegnc bag.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'recorder = episode_bags.recorder_node:main',
            'replay = episode_bags.replay_node:main',
            'foxglove_bridge = episode_bags.foxglove_bridge_node:main',
        ],
        'spacegnc.commands': ['bag = episode_bags.commands:register'],
    },
)
