# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The verdict of an advice: its level (OK, WARN, ERROR) and the message that says why."""

from __future__ import annotations

from .advice import EngineConfig, Level
from ..core.solve import EquilibriumSolution, Status
from ..core.stability import DEFAULT_TOL


def verdict(
    sol: EquilibriumSolution,
    n_stable: int,
    index: int | None,
    distance: float,
    degenerate: bool,
    cfg: EngineConfig,
    undecided: int = 0,
) -> tuple[Level, str]:
    """
    Return the level and message of a classification.

    ERROR when the solver failed or no equilibrium exists; WARN with no stable equilibrium,
    near a region boundary (``cfg.near_boundary`` in a, b, c) or with equilibria whose
    stability rounding could decide (``undecided``, never a target); OK otherwise.
    """
    if sol.status is Status.INCOMPLETE:
        return Level.ERROR, f'solver failed: {sol.message}; no target'
    if sol.status is not Status.ISOLATED:
        return Level.ERROR, f'{sol.status.value}: {sol.message}'
    if sol.count == 0:
        return Level.ERROR, f'no equilibrium exists: {sol.message}; no new target'
    base = f'{sol.count} equilibria, {n_stable} asymptotically stable'
    if n_stable == 0:
        level, message = Level.WARN, base + '; no stable equilibrium with this damping: no target'
    elif degenerate or distance < cfg.near_boundary:  # (nan: not yet known)
        level = Level.WARN
        message = base + f'; near a region boundary (distance {distance:.3g} in a, b, c)'
    else:
        level, message = Level.OK, base + f'; target #{index}'
    if undecided:
        # counted apart, never a target: the error bound straddles an edge of the band
        message += (
            f'; {undecided} undecided (rounding could decide their stability: the error bound '
            f'straddles the ±{DEFAULT_TOL:g} ω0 band; never a target)'
        )
        level = Level.WARN
    return level, message


__all__ = ['verdict']
