from glob import glob

from setuptools import find_packages, setup

package_name = 'episode_loop'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
        ('share/' + package_name + '/viz', glob('viz/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='spacegnc maintainers',
    maintainer_email='maintainers@spacegnc.dev',
    description="One episode loop with the papers' tasks as plug-ins, the verdict, the "
                'episode monitor, and the graph launcher.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={'console_scripts': [
        'episode_monitor = episode_loop.episode_monitor_node:main',
    ]},
)
