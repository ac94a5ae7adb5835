# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
All equilibrium attitudes under gravity-gradient + constant torque (seed 000).

``solve(a, b, c)`` — dimensionless, principal axes; ``solve_dimensional(...)`` — a full
inertia tensor, a torque in N·m and an orbit, answers in the user's body frame.
"""

import math

from .dimensional import DimensionalSolution, solve_dimensional
from .result import equilibrium_residual, EquilibriumSet, EquilibriumSolution, Status
from .spectral import solve_spectral
from ...errors import InputError


def solve(a: float, b: float, c: float) -> EquilibriumSet:
    """
    Every real equilibrium of (2.1)+(2.2) of seed 000 for the dimensionless torque (a, b, c).

    Raises ``InputError`` (a ValueError) unless a, b, c are finite.
    """
    a, b, c = float(a), float(b), float(c)
    if not (math.isfinite(a) and math.isfinite(b) and math.isfinite(c)):
        raise InputError(f'a, b, c must be finite, got {a!r}, {b!r}, {c!r}')
    dcm, degenerate, residual = solve_spectral(a, b, c)
    return EquilibriumSet(a, b, c, dcm, degenerate, residual, quadruples=True)


__all__ = [
    'DimensionalSolution',
    'EquilibriumSet',
    'EquilibriumSolution',
    'Status',
    'equilibrium_residual',
    'solve',
    'solve_dimensional',
    'solve_spectral',
]
