from setuptools import find_packages, setup

package_name = 'spacegnc'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='spacegnc maintainers',
    maintainer_email='maintainers@spacegnc.dev',
    description='The spacegnc command; its subcommands are entry points of their packages.',
    license='Apache-2.0',
    extras_require={'test': ['pytest']},
    entry_points={
        'console_scripts': ['spacegnc = spacegnc.cli:main'],
        'spacegnc.commands': [
            'run = spacegnc.run:register',
            'train = spacegnc.train:register',
        ],
    },
)
