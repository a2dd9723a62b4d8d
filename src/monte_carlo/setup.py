from glob import glob

from setuptools import find_packages, setup

package_name = 'monte_carlo'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/scenarios', glob('scenarios/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='spacegnc maintainers',
    maintainer_email='maintainers@spacegnc.dev',
    description="Campaigns, and the spacegnc command's episode, launch, mc and report.",
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'spacegnc.commands': [
            'episode = monte_carlo.episode_command:register_episode',
            'launch = monte_carlo.episode_command:register_launch',
            'mc = monte_carlo.campaign_command:register_mc',
            'report = monte_carlo.campaign_command:register_report',
        ],
        'spacegnc.systems': ['motion_sync = monte_carlo.motion_sync_system:SYSTEM',
                             'post_grasp = monte_carlo.post_grasp_system:SYSTEM',
                             'capture = monte_carlo.capture_system:SYSTEM'],
    },
)
