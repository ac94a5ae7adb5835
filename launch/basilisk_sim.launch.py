# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Launch the ground-simulation graph on Basilisk.

The equilibrium advisor and the ``basilisk_plant`` node together, in one namespace, on the plant's
/clock.

    ros2 launch sat_equilibria_ros basilisk_sim.launch.py
    ros2 launch sat_equilibria_ros basilisk_sim.launch.py namespace:=sat1 log_dir:=/data/logs

Arguments (ros2 launch ... --show-args):
  namespace          the spacecraft's namespace, e.g. sat1 (both nodes)
  params_file        the advisor's parameter file (default the installed
                     config/microsat_500km.yaml)
  plant_params_file  the plant's (default the installed config/basilisk_plant.yaml)
  log_dir            record the advisor to <log_dir>/<namespace>_advisor (as advisor.launch.py)
  real_time_factor   simulated seconds per wall second of the plant (0: as fast as the graph
                     allows)

The advisor is advisor.launch.py's, with use_sim_time:=true.  This file imports only launch
and launch_ros.
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, IncludeLaunchDescription, OpaqueFunction
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare

PACKAGE = 'sat_equilibria_ros'
PLANT_EXECUTABLE = 'basilisk_plant'

ARGUMENTS = {
    'namespace': ('', 'namespace of the advisor and the plant, e.g. sat1'),
    'params_file': (
        PathJoinSubstitution([FindPackageShare(PACKAGE), 'config', 'microsat_500km.yaml']),
        "the advisor's parameter file",
    ),
    'plant_params_file': (
        PathJoinSubstitution([FindPackageShare(PACKAGE), 'config', 'basilisk_plant.yaml']),
        "the plant's parameter file",
    ),
    'log_dir': (
        '',
        "directory for the advisor's MCAP bag (default: mcap.path of the parameter file)",
    ),
    'real_time_factor': (
        '0.0',
        'plant: simulated seconds per wall second (0: as fast as possible)',
    ),
}


def _plant(context, *args, **kwargs):
    namespace = LaunchConfiguration('namespace').perform(context).strip('/')
    rtf = float(LaunchConfiguration('real_time_factor').perform(context))
    return [
        Node(
            package=PACKAGE,
            executable=PLANT_EXECUTABLE,
            name=PLANT_EXECUTABLE,
            namespace=namespace,
            parameters=[
                LaunchConfiguration('plant_params_file').perform(context),
                {'real_time_factor': rtf},
            ],
            output='screen',
        )
    ]


def generate_launch_description() -> LaunchDescription:
    advisor = IncludeLaunchDescription(
        PythonLaunchDescriptionSource(
            PathJoinSubstitution([FindPackageShare(PACKAGE), 'launch', 'advisor.launch.py'])
        ),
        launch_arguments={
            'namespace': LaunchConfiguration('namespace'),
            'params_file': LaunchConfiguration('params_file'),
            'log_dir': LaunchConfiguration('log_dir'),
            'use_sim_time': 'true',
        }.items(),
    )
    return LaunchDescription(
        [
            DeclareLaunchArgument(name, default_value=default, description=text)
            for name, (default, text) in ARGUMENTS.items()
        ]
        + [advisor, OpaqueFunction(function=_plant)]
    )
