# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Torque margins of one equilibrium.

How much the disturbance torque may change before the equilibrium vanishes (it merges with a
neighbour at a fold) or loses asymptotic stability.

Fold margin: the equilibrium is a root θ of f (``solve/spectral.py``) between two critical
points; it vanishes when one of their critical values reaches zero.  The smallest change of
(a, b, c) that does so is the distance to those fold surfaces (``regions.project_to_fold``);
in N·m the metric is that of the torque, T_k = s_k p_k with s = ω0² (C−B, A−C, B−A) in
principal axes (the body-frame norm is the same: a rotation).
Stability margin: first order, |max Re λ| / |∇_T max Re λ| from forward differences along
the principal axes, the equilibrium followed by continuity (nearest attitude).
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from .attitude import rotation_angle
from .regions import bracketing_critical_points, fold_distance, root_theta
from .solve import DimensionalSolution, solve_dimensional, Status
from .stability import assess_batch, DampingModel

#: Relative size of the forward-difference torque steps (of ω0²·|moment differences|).
_STEP = 1e-4
#: An equilibrium is "the same" after a small torque step when within this angle (rad).
_FOLLOW_RAD = 0.05


@dataclass(frozen=True)
class Margin:
    #: dimensionless distance in (a, b, c) to the fold where it vanishes (nan: not found)
    fold_abc: float
    #: the smallest torque change (N·m) that makes it vanish (nan: not found)
    fold_nm: float
    #: first-order torque change (N·m) that ends asymptotic stability (∞: not stable now)
    stability_nm: float

    @property
    def margin_nm(self) -> float:
        """Smaller known margin (an upper bound when the fold was not found)."""
        known = [v for v in (self.fold_nm, self.stability_nm) if not math.isnan(v)]
        return min(known) if known else math.nan

    def as_dict(self) -> dict[str, float | None]:
        """JSON-friendly: null for "none" (∞: e.g. not stable now) and for "not found" (nan)."""

        def f(v: float) -> float | None:
            return None if not math.isfinite(v) else float(v)

        return {
            'margin_nm': f(self.margin_nm),
            'fold_nm': f(self.fold_nm),
            'fold_abc': f(self.fold_abc),
            'stability_nm': f(self.stability_nm),
        }


def torque_scale(solution: DimensionalSolution) -> np.ndarray:
    """S with T_principal = s ⊙ (a, b, c): ω0² (C − B, A − C, B − A), N·m."""
    A, B, C = solution.spacecraft.principal_moments
    return solution.mean_motion**2 * np.array([C - B, A - C, B - A])


def equilibrium_margin(
    solution: DimensionalSolution,
    index: int,
    damping: DampingModel | float | np.ndarray | None,
    max_real_part: float | None = None,
) -> Margin:
    """
    Margins of equilibrium ``index`` of an isolated ``solution`` (body-frame DCMs).

    ``max_real_part`` (1/s) of its linearization with ``damping``; when negative (stable),
    the stability margin is estimated, else it is ∞.
    """
    if solution.status is not Status.ISOLATED or solution.abc is None:
        raise ValueError('margins need isolated equilibria')
    P = solution.spacecraft.body_from_principal
    dcm_body = solution.equilibria.dcm[index]
    theta = root_theta(dcm_body @ P)
    a, b, c = solution.abc
    thetas = bracketing_critical_points(a, b, c, theta)
    s = torque_scale(solution)
    # every equilibrium vanishes at some fold before the bound 13/3: "none found" is unknown
    fold_abc = _known(fold_distance(a, b, c, thetas=thetas))
    fold_nm = _known(fold_distance(a, b, c, weights=s * s, thetas=thetas))
    stability_nm = math.inf
    if max_real_part is not None and max_real_part < 0.0:
        stability_nm = _stability_margin(
            solution, dcm_body, damping, max_real_part, float(np.max(np.abs(s)))
        )
    return Margin(fold_abc, fold_nm, stability_nm)


def _known(distance: float) -> float:
    return math.nan if math.isinf(distance) else distance


def _stability_margin(
    solution: DimensionalSolution,
    dcm_body: np.ndarray,
    damping: DampingModel | float | np.ndarray | None,
    re0: float,
    s_max: float,
) -> float:
    P = solution.spacecraft.body_from_principal
    h = _STEP * s_max
    grad = np.zeros(3)
    for k in range(3):
        T = solution.torque_body + h * P[:, k]
        moved = solve_dimensional(solution.spacecraft, T, solution.mean_motion)
        if moved.count == 0:
            return 0.0
        angles = rotation_angle(moved.equilibria.dcm, dcm_body)
        j = int(np.argmin(angles))
        if angles[j] > _FOLLOW_RAD:
            return 0.0  # it vanished within one step: no stability margin to speak of
        re = (
            assess_batch(
                moved.equilibria.dcm[j:j + 1],
                damping,
                inertia=solution.spacecraft.inertia,
                mean_motion=solution.mean_motion,
            ).max_real_part_normalized[0]
            * solution.mean_motion
        )
        grad[k] = (re - re0) / h
    norm = float(np.linalg.norm(grad))
    return math.inf if norm == 0.0 else abs(re0) / norm
