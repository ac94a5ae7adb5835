# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The ``basilisk_plant`` node's parameters: name → (default, description with units, range).

Every one is read-only (the scenario is built once, at start); config/basilisk_plant.yaml sets
them, ``ros.basilisk_plant.BasiliskPlant`` declares them with ``descriptor``.
"""

from __future__ import annotations

from typing import Any

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor

from ..core.environment import MU_EARTH, R_EARTH

#: name → (default, description, (min, max) or None); units in the descriptions
PARAMETERS: dict[str, tuple[Any, str, tuple[float, float] | None]] = {
    'orbit.altitude_m': (
        500000.0,
        'circular orbit altitude above orbit.body_radius_m, m',
        (-1e6, 1e9),
    ),
    'orbit.mu': (
        MU_EARTH,
        "gravitational parameter of the point-mass Earth, m^3/s^2 (the advisor's)",
        (1.0, 1e22),
    ),
    'orbit.body_radius_m': (R_EARTH, "Earth radius, m (the advisor's)", (0.0, 1e9)),
    'orbit.inclination_deg': (
        51.6,
        'orbit inclination, deg (the attitude dynamics do not depend on it)',
        (0.0, 180.0),
    ),
    'inertia_tensor': (
        [10.2, 11.5, 1.8, 0.05, -0.03, 0.02],
        'ixx iyy izz ixy ixz iyz, kg*m^2, body axes',
        None,
    ),
    'damping': (
        5.0e-3,
        'rate damper D on the motion relative to the orbital frame, N*m*s',
        (0.0, 1e9),
    ),
    'initial_pitch_yaw_roll_deg': (
        [12.0, -8.0, 10.0],
        'initial attitude, deg (YZX Euler angles of R)',
        None,
    ),
    'torque_nm': ([-3.6e-6, 2.0e-7, 1.0e-8], 'disturbance at t = 0, body axes, N*m', None),
    'torque_end_nm': (
        [-1.2e-5, 2.0e-7, 1.0e-8],
        'disturbance after the ramp, body axes, N*m',
        None,
    ),
    'ramp_orbits': (
        8.0,
        'linear ramp torque_nm -> torque_end_nm over this many orbits (0: torque_end_nm)',
        (0.0, 1e6),
    ),
    'step_s': (1.0, 'Basilisk integration step (RK4) and FSW rate, s', (1e-3, 100.0)),
    'output_period_s': (
        60.0,
        'simulated time between outputs (clock, attitude, torque), s',
        (1e-3, 1e5),
    ),
    'inertia_period_s': (600.0, 'simulated time between inertia messages, s', (1e-3, 1e7)),
    'real_time_factor': (
        0.0,
        'simulated seconds per wall second when self-driven (0: as fast as possible)',
        (0.0, 1e9),
    ),
    'lockstep': (
        True,
        "wait for the advisor's classification of each output before advancing",
        None,
    ),
    'lockstep_timeout_s': (
        10.0,
        'wall seconds to wait in lockstep before advancing anyway',
        (0.0, 1e6),
    ),
    'duration_orbits': (0.0, 'stop advancing after this many orbits (0: never)', (0.0, 1e9)),
    'torque_noise_nm': (0.0, 'white noise on the published torque, std per axis, N*m', (0.0, 1.0)),
    'torque_bias_nm': ([0.0, 0.0, 0.0], 'bias on the published torque, body axes, N*m', None),
    'inertia_error': (
        [0.0] * 6,
        'added to the published tensor (ixx iyy izz ixy ixz iyz), kg*m^2',
        None,
    ),
    'noise_seed': (0, 'seed of the torque noise', None),
    'body_frame_id': ('base_link', 'frame of torque and inertia', None),
    'orbital_frame_id': ('orbital', 'frame of the attitude', None),
    'slew.natural_frequency_rad_s': (
        0.02,
        'slew controller bandwidth on the largest moment, rad/s',
        (1e-6, 10.0),
    ),
    'slew.damping_ratio': (0.9, 'slew controller damping ratio', (0.05, 10.0)),
    'slew.off_angle_deg': (0.002, 'switch control off below this error, deg', (0.0, 180.0)),
    'slew.off_rate_rad_s': (
        2e-7,
        '... and below this rate relative to the target, rad/s',
        (0.0, 10.0),
    ),
    'slew.settle_s': (60.0, '... held for this long, simulated s', (0.0, 1e6)),
    'slew.retarget_deg': (
        0.02,
        "a target this far from the last slew's starts a new slew, deg",
        (0.0, 180.0),
    ),
}


def descriptor(description: str, bounds: tuple[float, float] | None) -> ParameterDescriptor:
    """Return the read-only descriptor of a plant parameter (its range, if any)."""
    d = ParameterDescriptor(description=description, read_only=True)
    if bounds is not None:
        d.floating_point_range = [
            FloatingPointRange(from_value=float(bounds[0]), to_value=float(bounds[1]))
        ]
    return d


__all__ = ['PARAMETERS', 'descriptor']
