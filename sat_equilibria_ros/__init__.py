# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
sat_equilibria_ros: attitude equilibria under gravity-gradient and constant torque.

The tree is the architecture (each layer imports only the ones below it):

* ``core/``     — numpy/scipy physics: model, environment, attitude, libration, solve/,
  stability, dynamics, regions, margins, maps, gyrostat/ (seeds 000 and 001);
* ``advisor/``  — ROS-free decisions: the input gate (state), inputs → advice (engine),
  target tracking, the parameter table;
* ``logs/``     — MCAP recorder and reader (rosbag2 layout), offline replay, review report;
* ``ros/``      — rclpy wiring: the node, QoS, the demo graph, the log player;
* ``cli/``      — the ``sat-equilibria`` subcommands;
* ``msg_adapters`` (top level) — ROS messages ⇄ core types, the only module that knows both.

The public API below is the core's and the advisor's, loaded lazily on first use; importing it
loads no ROS module.
"""

__version__ = '0.1.0'

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the same names for type checkers and IDEs
    from .advisor import Advice, AdvisorEngine, AdvisorState, EngineConfig, Level, TargetTracker
    from .core.attitude import (
        dcm_from_quaternion_xyzw,
        pitch_yaw_roll,
        quaternions_xyzw,
        rotation_angle,
    )
    from .core.environment import CircularOrbit, TidalEnvironment
    from .core.gyrostat import assess_gyrostat, libration_inverse, solve_gyrostat
    from .core.margins import equilibrium_margin, Margin
    from .core.model import Spacecraft
    from .core.regions import boundary_distance, classify_batch, fold_distance
    from .core.solve import DimensionalSolution, EquilibriumSet, solve, solve_dimensional, Status
    from .core.stability import (
        assess,
        assess_batch,
        DampingModel,
        StabilityBatch,
        StabilityResult,
        Verdict,
    )
    from .errors import (
        InputError,
        InvalidDamping,
        InvalidInertia,
        LogError,
        RecorderError,
        SatEquilibriaError,
        SolverError,
        UsageError,
    )


# The public API is loaded on first use (module __getattr__, PEP 562): ``import
# sat_equilibria_ros.core`` or ``sat-equilibria solve`` pays only for what it uses.
_LAZY = {
    'advisor': (
        'Advice',
        'AdvisorEngine',
        'AdvisorState',
        'EngineConfig',
        'Level',
        'TargetTracker',
    ),
    'core.attitude': (
        'dcm_from_quaternion_xyzw',
        'pitch_yaw_roll',
        'quaternions_xyzw',
        'rotation_angle',
    ),
    'core.environment': ('CircularOrbit', 'TidalEnvironment'),
    'core.gyrostat': ('assess_gyrostat', 'libration_inverse', 'solve_gyrostat'),
    'core.margins': ('Margin', 'equilibrium_margin'),
    'core.model': ('Spacecraft',),
    'core.regions': ('boundary_distance', 'classify_batch', 'fold_distance'),
    'core.solve': (
        'DimensionalSolution',
        'EquilibriumSet',
        'Status',
        'solve',
        'solve_dimensional',
    ),
    'core.stability': (
        'DampingModel',
        'StabilityBatch',
        'StabilityResult',
        'Verdict',
        'assess',
        'assess_batch',
    ),
    'errors': (
        'InputError',
        'InvalidDamping',
        'InvalidInertia',
        'LogError',
        'RecorderError',
        'SatEquilibriaError',
        'SolverError',
        'UsageError',
    ),
}
_WHERE = {name: module for module, names in _LAZY.items() for name in names}


def __getattr__(name: str):
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f'module {__name__!r} has no attribute {name!r}')
    import importlib

    value = getattr(importlib.import_module(f'.{module}', __name__), name)
    globals()[name] = value  # once
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_WHERE))


__all__ = [
    'Advice',
    'AdvisorEngine',
    'AdvisorState',
    'CircularOrbit',
    'DampingModel',
    'DimensionalSolution',
    'EngineConfig',
    'EquilibriumSet',
    'InputError',
    'InvalidDamping',
    'InvalidInertia',
    'Level',
    'LogError',
    'Margin',
    'RecorderError',
    'SatEquilibriaError',
    'SolverError',
    'Spacecraft',
    'StabilityBatch',
    'StabilityResult',
    'Status',
    'TargetTracker',
    'TidalEnvironment',
    'UsageError',
    'Verdict',
    '__version__',
    'assess',
    'assess_batch',
    'assess_gyrostat',
    'boundary_distance',
    'classify_batch',
    'dcm_from_quaternion_xyzw',
    'equilibrium_margin',
    'fold_distance',
    'libration_inverse',
    'pitch_yaw_roll',
    'quaternions_xyzw',
    'rotation_angle',
    'solve',
    'solve_dimensional',
    'solve_gyrostat',
]
