# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The ROS-free decision layer.

What is in force (``state``), inputs → advice (``engine``), target tracking with hysteresis
(``tracking``), the parameter table (``parameters``). Imports only ``core``.
"""

from .engine import Advice, AdvisorEngine, EngineConfig, Level
from .parameters import check_parameters, engine_config, PARAMETERS
from .state import AdvisorState, InputSlot
from .tracking import nearest_stable, TargetTracker, TargetUpdate

__all__ = [
    'PARAMETERS',
    'Advice',
    'AdvisorEngine',
    'AdvisorState',
    'EngineConfig',
    'InputSlot',
    'Level',
    'TargetTracker',
    'TargetUpdate',
    'check_parameters',
    'engine_config',
    'nearest_stable',
]
