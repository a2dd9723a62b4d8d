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
    description='Episodes, campaigns and the spacegnc command.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={'console_scripts': [
        'spacegnc = monte_carlo.cli:main',
    ]},
)
