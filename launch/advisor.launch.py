# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Launch the equilibrium advisor, plain or managed (lifecycle), in any namespace.

    ros2 launch sat_equilibria_ros advisor.launch.py
    ros2 launch sat_equilibria_ros advisor.launch.py namespace:=sat1 log_dir:=/data/logs
    ros2 launch sat_equilibria_ros advisor.launch.py lifecycle:=true autostart:=false

Arguments (ros2 launch ... --show-args):
  namespace     the spacecraft's namespace, e.g. sat1 (topics /sat1/target_attitude, ...)
  params_file   parameter file; default the installed config/microsat_500km.yaml (keyed /**,
                so it applies in any namespace)
  use_sim_time  true: run on /clock
  log_dir       record to the MCAP bag directory <log_dir>/<namespace>_advisor (mcap.enabled
                := true); default: the mcap settings of the parameter file
  lifecycle     true: the managed node (equilibrium_advisor_lifecycle), which publishes only
                when active
  autostart     with lifecycle: configure, then activate, at launch (false: leave it
                unconfigured for a lifecycle manager)

This file imports only launch, launch_ros and lifecycle_msgs (launch_ros' own dependency).
"""

import os

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, EmitEvent, OpaqueFunction, RegisterEventHandler
from launch.events import matches_action
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import LifecycleNode, Node
from launch_ros.event_handlers import OnStateTransition
from launch_ros.events.lifecycle import ChangeState
from launch_ros.substitutions import FindPackageShare
from lifecycle_msgs.msg import Transition

PACKAGE = 'sat_equilibria_ros'
NODE_NAME = 'equilibrium_advisor'
PLAIN_EXECUTABLE = 'equilibrium_advisor'
LIFECYCLE_EXECUTABLE = 'equilibrium_advisor_lifecycle'
DEFAULT_CONFIG = ('config', 'microsat_500km.yaml')

ARGUMENTS = {
    'namespace': ('', 'namespace of the advisor (one per spacecraft), e.g. sat1'),
    'params_file': (
        PathJoinSubstitution([FindPackageShare(PACKAGE), *DEFAULT_CONFIG]),
        'parameter file (default: the installed config/microsat_500km.yaml)',
    ),
    'use_sim_time': ('false', 'run on /clock'),
    'log_dir': ('', 'directory for the MCAP bag (default: mcap.path of the parameter file)'),
    'lifecycle': ('false', 'run the managed (lifecycle) node'),
    'autostart': ('true', 'with lifecycle:=true, configure and activate at launch'),
}


def _true(context, name: str) -> bool:
    return LaunchConfiguration(name).perform(context).strip().lower() in ('true', '1', 'yes')


def _advisor(context, *args, **kwargs):
    namespace = LaunchConfiguration('namespace').perform(context).strip('/')
    parameters = [
        LaunchConfiguration('params_file').perform(context),
        {'use_sim_time': _true(context, 'use_sim_time')},
    ]
    log_dir = LaunchConfiguration('log_dir').perform(context)
    if log_dir:
        bag = f'{namespace.replace("/", "_")}_advisor' if namespace else 'advisor'
        parameters.append({'mcap.enabled': True, 'mcap.path': os.path.join(log_dir, bag)})
    common = {
        'package': PACKAGE,
        'name': NODE_NAME,
        'namespace': namespace,
        'parameters': parameters,
        'output': 'screen',
    }
    if not _true(context, 'lifecycle'):
        return [Node(executable=PLAIN_EXECUTABLE, **common)]
    node = LifecycleNode(executable=LIFECYCLE_EXECUTABLE, **common)
    if not _true(context, 'autostart'):
        return [node]

    def change(transition_id: int) -> EmitEvent:
        return EmitEvent(
            event=ChangeState(
                lifecycle_node_matcher=matches_action(node), transition_id=transition_id
            )
        )

    activate_when_configured = RegisterEventHandler(
        OnStateTransition(
            target_lifecycle_node=node,
            start_state='configuring',
            goal_state='inactive',
            entities=[change(Transition.TRANSITION_ACTIVATE)],
        )
    )
    return [node, activate_when_configured, change(Transition.TRANSITION_CONFIGURE)]


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription(
        [
            DeclareLaunchArgument(name, default_value=default, description=text)
            for name, (default, text) in ARGUMENTS.items()
        ]
        + [OpaqueFunction(function=_advisor)]
    )
