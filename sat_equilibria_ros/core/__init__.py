# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The physics core: numpy/scipy only — no ROS, no mcap, nothing of this package above it.

``model`` (spacecraft, principal frame, dimensionless torque), ``environment`` (circular orbit,
the rotating frame and tidal tensor of every environment), ``attitude`` (DCM/quaternion
conventions, the skew operator), ``libration`` (the points of seed 001), ``solve/`` (every
equilibrium of seed 000), ``stability`` (linearization, verdicts), ``dynamics`` (the full
nonlinear equations, simulation), ``regions``, ``margins``, ``maps``, ``gyrostat/`` (seed 001).
"""

#: the physics core's public modules (imported on use: ``import sat_equilibria_ros.core``
#: stays light)
__all__ = [
    'attitude',
    'dynamics',
    'environment',
    'forecast',
    'gyrostat',
    'libration',
    'maps',
    'margins',
    'model',
    'regions',
    'solve',
    'stability',
    'trend',
    'uncertainty',
]
