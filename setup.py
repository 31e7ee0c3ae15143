"""Packaging for damper_control (ament_python layout, as the Jazzy demos do it)."""

from glob import glob
import os

from setuptools import find_packages, setup

package_name = 'damper_control'


def _files(pattern):
    return [p for p in glob(pattern) if os.path.isfile(p)]


setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(include=['damper_control', 'damper_control.*',
                                    'sim_plant', 'sim_plant.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', _files('config/*.yaml')),
        ('share/' + package_name + '/config/curves', _files('config/curves/*.yaml')
         + _files('config/curves/*.csv')),
        ('share/' + package_name + '/config/routes', _files('config/routes/*.yaml')),
        ('share/' + package_name + '/config/road_response',
         _files('config/road_response/*.yaml')),
        ('share/' + package_name + '/config/sros2', _files('config/sros2/*.xml')),
        ('share/' + package_name + '/config/dampers', _files('config/dampers/*.yaml')),
        ('share/' + package_name + '/config/limit', _files('config/limit/*.yaml')),
        ('share/' + package_name + '/config/foxglove', _files('config/foxglove/*.json')),
        ('share/' + package_name + '/launch', _files('launch/*.launch.py')),
    ],
    install_requires=['setuptools', 'numpy', 'scipy', 'pyyaml', 'mcap'],
    extras_require={
        'jit': ['numba'],
        'dask': ['dask[distributed]'],
        'plots': ['matplotlib'],
    },
    zip_safe=True,
    maintainer='damper_control developers',
    maintainer_email='dev@damper-control.invalid',
    description='Semi-active damper control with PSO-optimized nonlinear damping curves.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            # Through errors.launch: a Ctrl-C during the imports is no traceback either.
            'run_scenario = damper_control.cli.errors:run_scenario_main',
            'analyze_bag = damper_control.cli.errors:analyze_bag_main',
            'damper_demo = damper_control.cli.errors:damper_demo_main',
            'optimize_curve = damper_control.cli.errors:optimize_curve_main',
            'identify_damper = damper_control.cli.errors:identify_damper_main',
            'damper_ctl = damper_control.cli.errors:damper_ctl_main',
            'damper_limit = damper_control.cli.errors:damper_limit_main',
            'controller_node = damper_control.ros.controller_node:main',
            'plant_node = damper_control.ros.plant_node:main',
            'recorder_node = damper_control.ros.recorder_node:main',
        ],
    },
)
