# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The interval of a crossing time from the trend's covariance (linearized, Fieller).

At the crossing found on the estimated path, τ* = τ0 + τ̇ t*, the boundary is replaced by its
tangent plane nᵀ(τ − τ*) = 0 (n its normal in body-frame torque, any scale).  A path with
other (τ0, τ̇) crosses that plane at t = N / D, N = nᵀ(τ* − τ0), D = nᵀτ̇: a ratio of two
jointly Gaussian linear functions of (τ0, τ̇) (the trend's covariance: ``trend.TrendEstimate``).
Fieller's confidence set is {t : (N̂ − t D̂)² ≤ q² Var(N − t D)}, a quadratic inequality in t,
exact for a plane boundary (with q the Student-t quantile of the trend's n − 2 degrees of
freedom: Var is a scaled χ² of those); unbounded when D is not clearly nonzero (the rate
toward the boundary could be zero or away from it).  Times are limited to t ≥ 0.

Normals.  A fold (a region boundary, or the target vanishing) is a critical value g = f(θc)
of the trigonometric polynomial f of ``solve/spectral.py`` reaching zero; dg/dp = ∂f/∂p at
fixed θc (``regions.f_gradient``, closed form), and with a = T_x/s_x … in principal axes
(seed 000 §2), n = P (∇_abc g ⊘ s).  The loss of asymptotic stability: the gradient of the
continuation's largest Re λ in torque, by central differences (the continuation followed from
the crossing's early end).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .path import follow, TorquePath
from ..regions import bracketing_critical_points, f_gradient, root_theta
from ..solve import solve_dimensional
from ..solve.spectral import TrigPolynomial
from ..stability_many import assess_many

FloatArray = NDArray[np.float64]

#: relative torque step (of the largest |s|) of the stability normal's differences
STABILITY_STEP = 1e-5


def t_quantile(confidence: float, dof: int | None) -> float:
    """Two-sided quantile: Student-t with ``dof`` degrees of freedom (normal when None)."""
    from scipy.special import ndtri, stdtrit  # (scipy.stats takes a second to import)

    p = 0.5 + 0.5 * confidence
    return float(ndtri(p) if dof is None else stdtrit(dof, p))


def fold_normal(
    path: TorquePath, t: float, target_dcm: FloatArray | None = None
) -> FloatArray | None:
    """
    Body-frame torque normal of the fold crossed at ``t``.

    Of the critical point whose value is nearest zero (among the target's two bracketing critical
    points when ``target_dcm`` is given); None when the gradient vanishes or is not finite.
    """
    a, b, c = (float(v) for v in path.abc(np.array([t]))[0])
    poly = TrigPolynomial.from_abc(a, b, c)
    if not poly.rho > 0.0:
        return None
    crit = poly.critical_points()
    if target_dcm is not None:
        P = path.spacecraft.body_from_principal
        crit = bracketing_critical_points(a, b, c, root_theta(target_dcm @ P)) or crit
    if not crit:
        return None
    theta = min(crit, key=lambda th: abs(poly.f(th)))
    grad = np.asarray(f_gradient(a, b, c, theta)[1])
    n = path.spacecraft.body_from_principal @ (grad / path.scale)
    return n if np.isfinite(n).all() and np.any(n) else None


def stability_normal(
    path: TorquePath, t: float, equilibria: FloatArray, index: int
) -> FloatArray | None:
    """
    ∇_τ of the continuation's largest Re λ at τ(t) (body axes), central differences.

    None when the continuation is lost within a step.
    """
    h = STABILITY_STEP * float(np.max(np.abs(path.scale)))
    tau = path.torque(t)
    grad = np.zeros(3)
    for k in range(3):
        re = []
        for sign in (1.0, -1.0):
            step = np.zeros(3)
            step[k] = sign * h
            sol = solve_dimensional(path.spacecraft, tau + step, path.mean_motion)
            eq = np.asarray(sol.equilibria.dcm, dtype=float)
            j = follow(equilibria, index, eq) if sol.count else None
            if j is None:
                return None
            many = assess_many(
                path.spacecraft.inertia[None],
                np.array([path.mean_motion]),
                eq[j:j + 1],
                path.damping.matrix[None],
            )
            re.append(float(many.max_real_part_normalized[0]))
        grad[k] = (re[0] - re[1]) / (2.0 * h)
    return grad if np.isfinite(grad).all() and np.any(grad) else None


def fieller(
    normal: FloatArray,
    tau_star: FloatArray,
    torque0: FloatArray,
    rate: FloatArray,
    covariance: FloatArray,
    q: float,
) -> tuple[float, float]:
    """
    (low, high) of {t ≥ 0 : (N̂ − t D̂)² ≤ q² Var(N − t D)} (module docstring).

    High = ∞ when unbounded. ``covariance`` (6, 6) of (τ0, τ̇).
    """
    n = np.asarray(normal, dtype=float)
    N = float(n @ (tau_star - torque0))
    D = float(n @ rate)
    C00, C01, C11 = covariance[:3, :3], covariance[:3, 3:], covariance[3:, 3:]
    vNN, vND, vDD = float(n @ C00 @ n), -float(n @ C01 @ n), float(n @ C11 @ n)
    q2 = q * q
    A = D * D - q2 * vDD  # Q(t) = A t² − 2 B t + Cq ≤ 0
    B = N * D - q2 * vND
    Cq = N * N - q2 * vNN
    if A > 0.0:
        root = math.sqrt(max(B * B - A * Cq, 0.0))
        r1, r2 = (B - root) / A, (B + root) / A
        return max(r1, 0.0), max(r2, 0.0)
    disc = B * B - A * Cq
    if A == 0.0 or disc <= 0.0:
        return 0.0, math.inf  # every t (a linear or everywhere-negative Q)
    root = math.sqrt(disc)
    r1, r2 = sorted(((B - root) / A, (B + root) / A))
    # the set is t ≤ r1 or t ≥ r2 (the second part always reaches beyond any horizon)
    return (0.0 if r1 >= 0.0 else max(r2, 0.0)), math.inf


__all__ = ['STABILITY_STEP', 'fieller', 'fold_normal', 'stability_normal', 't_quantile']
