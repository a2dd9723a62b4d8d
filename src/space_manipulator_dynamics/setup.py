from glob import glob
from importlib.util import find_spec
from pathlib import Path

from setuptools import Extension, find_packages, setup

package_name = 'space_manipulator_dynamics'

# The control tick's compiled kernels (core/_tick.cpp: the plant's RKMK4 + ABA step and the
# computed-torque law) against the C++ headers and libraries that
# the pin wheel installs under the venv's cmeel prefix (Eigen's headers from cmeel-eigen), with
# the compile definitions of Pinocchio's CMake config (lib/cmake/pinocchio). The prefix is
# found from the pinocchio module (<prefix>/lib/python3.X/site-packages/pinocchio): colcon
# points sysconfig's paths at the install space.
cmeel = Path(find_spec('pinocchio').origin).parents[4]
tick = Extension(
    f'{package_name}.core._tick', [f'{package_name}/core/_tick.cpp'],
    include_dirs=[str(cmeel / 'include'), str(cmeel / 'include' / 'eigen3')],
    define_macros=[('BOOST_MPL_LIMIT_LIST_SIZE', '30'), ('BOOST_MPL_LIMIT_VECTOR_SIZE', '30'),
                   ('BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS', None),
                   ('BOOST_FUSION_INVOKE_MAX_ARITY', '12'),
                   ('PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION', None), ('NDEBUG', None)],
    library_dirs=[str(cmeel / 'lib')], runtime_library_dirs=[str(cmeel / 'lib')],
    libraries=['pinocchio_default', 'boost_serialization'],
    extra_compile_args=['-std=c++17', '-O2', '-g0', '-Wno-deprecated-declarations'],
    language='c++')

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    ext_modules=[tick],
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/urdf', glob(package_name + '/urdf/*.urdf')),
    ],
    package_data={package_name: ['urdf/*.urdf']},
    install_requires=['setuptools'],
    zip_safe=False,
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
