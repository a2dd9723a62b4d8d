from glob import glob

from setuptools import find_packages, setup

package_name = 'drl_guidance'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    package_data={package_name: ['policies/*.pt', 'policies/*.yaml', 'policies/*.csv',
                                 'policies/*.png']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='spacegnc maintainers',
    maintainer_email='maintainers@spacegnc.dev',
    description='Servicer arm guidance: classical damped least squares and learned policies.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': [
            'guidance = drl_guidance.guidance_node:main',
        ],
        'spacegnc.trainers': ['motion_sync = drl_guidance.training.command:register',
                              'post_grasp = drl_guidance.training.command:register_post_grasp',
                              'joint_failure = drl_guidance.training.command:'
                              'register_joint_failure'],
        'spacegnc.commands': ['policy = drl_guidance.policy_command:register'],
    },
)
