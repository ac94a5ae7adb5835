# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Sufficient stability conditions of seed 001, (3.1)–(3.6).

The second variation of the reduced potential on the manifold (3.2), the coefficients g0, g1, g2 of
(3.3)–(3.4), and the completed conditions of the families (2.10) and (2.11).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike


def multipliers(
    moments: ArrayLike, alpha: ArrayLike, gamma: ArrayLike, k_reduced: ArrayLike
) -> tuple[float, float, float]:
    """σ, λ, ν of (2.2), (2.3) at an equilibrium: σ = Σ A α², λ = −Σ A α γ, ν = Σ A γ² + k'·γ."""
    A = np.asarray(moments, float)
    a, g, k = (np.asarray(v, float) for v in (alpha, gamma, k_reduced))
    return float(A @ (a * a)), float(-np.sum(A * a * g)), float(A @ (g * g) + k @ g)


def second_variation(
    moments: ArrayLike,
    alpha: ArrayLike,
    gamma: ArrayLike,
    sigma: float,
    lam: float,
    nu: float,
    h: float,
) -> np.ndarray:
    """
    Return δ²W2* of (3.1) of seed 001 on the manifold (3.2) as a 3x3 matrix K.

    K is in the basis δφ = φ1 α + φ2 β + φ3 γ (β = γ × α) of the tangent rotations:
    ξ = φ2 γ − φ3 β, η = φ1 β − φ2 α.  K = K0 + ν diag(1, 1, 0), K33 = 3h Σ (A_s − σ) β_s² = 3h g0.
    """
    A = np.asarray(moments, float)
    a, g = np.asarray(alpha, float), np.asarray(gamma, float)
    b = np.cross(g, a)
    Q = np.zeros((6, 6))
    Q[:3, :3] = np.diag(3.0 * h * (A - sigma))
    Q[:3, 3:] = Q[3:, :3] = np.diag(3.0 * lam * h * np.ones(3))
    Q[3:, 3:] = np.diag(nu - A)
    B = np.zeros((6, 3))
    B[:3, 1], B[:3, 2] = g, -b
    B[3:, 0], B[3:, 1] = b, -a
    return B.T @ Q @ B


@dataclass(frozen=True)
class SufficientConditions:
    """
    (3.3)/(3.4) of seed 001 for one equilibrium.

    Δ(ν) = g0 ν² + g1 ν + g2 = det K(ν)/(3h); ``stable`` ⇔ g0 > 0, 2 g0 ν0 + g1 > 0, Δ(ν0) > 0 ⇔ g0
    > 0 and ν0 > ν2 (largest root).
    """

    g0: float
    g1: float
    g2: float
    nu0: float
    nu1: float
    nu2: float
    stable: bool
    hessian_eigenvalues: np.ndarray

    def to_dict(self) -> dict[str, Any]:
        return {
            'g0': self.g0,
            'g1': self.g1,
            'g2': self.g2,
            'nu0': self.nu0,
            'nu1': self.nu1,
            'nu2': self.nu2,
            'stable': self.stable,
            'hessian_eigenvalues': self.hessian_eigenvalues.tolist(),
        }


def sufficient_conditions(
    moments: ArrayLike, alpha: ArrayLike, gamma: ArrayLike, k_reduced: ArrayLike, h: float
) -> SufficientConditions:
    """
    Return the conditions (3.3)–(3.4) of seed 001 (triangular points: α → β', h → κ, k' → k'').

    g0, g1, g2 are computed as the coefficients of det K(ν)/(3h) (``second_variation``); they
    agree with the printed (3.3) (``seed_g_coefficients``, tested on random cases), but this
    form has no division, so it also covers λ0 = 0 (the families (2.10), (2.11)), where the
    printed g0 = λ0⁻² Π(σ0 − A_s) and β_s0 = λ0⁻¹(...) are 0/0.
    """
    A = np.asarray(moments, float)
    sigma, lam, nu = multipliers(A, alpha, gamma, k_reduced)
    K0 = second_variation(A, alpha, gamma, sigma, lam, 0.0, h)
    c2 = K0[2, 2]
    c1 = K0[0, 0] * K0[2, 2] - K0[0, 2] ** 2 + K0[1, 1] * K0[2, 2] - K0[1, 2] ** 2
    c0 = float(np.linalg.det(K0))
    g0, g1, g2 = c2 / (3.0 * h), c1 / (3.0 * h), c0 / (3.0 * h)
    disc = g1 * g1 - 4.0 * g0 * g2
    if g0 != 0.0 and disc >= 0.0:
        r = math.sqrt(disc)
        nu1, nu2 = sorted(((-g1 - r) / (2 * g0), (-g1 + r) / (2 * g0)))
    else:
        nu1 = nu2 = math.nan
    ev = np.linalg.eigvalsh(K0 + nu * np.diag([1.0, 1.0, 0.0]))
    stable = bool(g0 > 0 and 2 * g0 * nu + g1 > 0 and g0 * nu * nu + g1 * nu + g2 > 0)
    return SufficientConditions(float(g0), float(g1), float(g2), nu, nu1, nu2, stable, ev)


def seed_g_coefficients(
    moments: ArrayLike, alpha: ArrayLike, gamma: ArrayLike, sigma: float, lam: float, h: float
) -> tuple[float, float, float, float]:
    """
    g0 (both printed forms), g1, g2 of (3.3) of seed 001 exactly as printed (λ0 ≠ 0).

    Σ_(123) is the cyclic sum over (1, 2, 3); β = γ × α.  Note: the printed β_10 =
    λ0⁻¹(A2 − A3) α20 α30 has the wrong sign (γ_i = λ0⁻¹(σ0 − A_i)α_i gives (A3 − A2)); only
    β_s² enters.  Returns (g0 = Σ(A_s − σ0)β_s², g0 = λ0⁻²Π(σ0 − A_s), g1, g2).
    """
    A = np.asarray(moments, float)
    a, g = np.asarray(alpha, float), np.asarray(gamma, float)
    b = np.cross(g, a)
    g0 = float(np.sum((A - sigma) * b * b))
    g0b = float(np.prod(sigma - A) / lam**2)

    def cyc(f: Callable[[int, int, int], float]) -> float:
        return sum(f(i, (i + 1) % 3, (i + 2) % 3) for i in range(3))

    S = cyc(lambda i, j, k: (A[j] - sigma) * (A[k] - sigma) * a[i] ** 2)
    g1 = -g0 * cyc(lambda i, j, k: (A[j] + A[k]) * g[i] ** 2) + 3 * h * S - 3 * h * lam**2
    g2 = (
        g0 * cyc(lambda i, j, k: A[j] * A[k] * g[i] ** 2)
        - 3 * h * float(np.sum(A * b * b)) * S
        + 3 * h * lam**2 * (float(A @ (a * a)) - 3 * h * float(np.sum((A - sigma) * g * g)))
    )
    return g0, g0b, float(g1), float(g2)


def conditions_2_10(
    moments: ArrayLike, theta: float, nu0: float, h: float = 1.0
) -> tuple[bool, float, float, float]:
    """
    (3.5) of seed 001 for the family (2.10), completed.

    Returns (stable, g0, ν_a, ν_b).

    Printed: g0 = A2 cos ϑ + A3 sin ϑ − A1 > 0, ν0 > ν2 = A2 cos²ϑ + A3 sin²ϑ (the squares of
    g0 are lost in the transcription: g0 = Σ(A_s − σ0)β_s², β = γ × α = (0, cos ϑ, −sin ϑ),
    σ0 = A1).  Expanding (3.1) on (3.2) directly, with δφ = φ1 α + φ2 β + φ3 γ:

        δ²W2* = (ν0 − A2 cos²ϑ − A3 sin²ϑ) φ1²
              + [3h((A2 − A1) sin²ϑ + (A3 − A1) cos²ϑ) + ν0 − A1] φ2²
              + 6h (A3 − A2) sin ϑ cos ϑ φ2 φ3 + 3h g0 φ3²,

    so besides g0 > 0 and ν0 > ν_a = A2 cos²ϑ + A3 sin²ϑ (the printed ν2) it needs
    ν0 > ν_b = A1 − 3h((A2 − A1) sin²ϑ + (A3 − A1) cos²ϑ) + 3h (A3 − A2)² sin²ϑ cos²ϑ / g0,
    which the printed (3.5) omits (the test shows attitudes that satisfy the printed
    conditions and are saddles of W2).
    """
    A = np.asarray(moments, float)
    c2, s2 = math.cos(theta) ** 2, math.sin(theta) ** 2
    g0 = A[1] * c2 + A[2] * s2 - A[0]
    nu_a = A[1] * c2 + A[2] * s2
    nu_b = (
        A[0]
        - 3.0 * h * ((A[1] - A[0]) * s2 + (A[2] - A[0]) * c2)
        + (3.0 * h * (A[2] - A[1]) ** 2 * s2 * c2 / g0 if g0 != 0 else math.inf)
    )
    return bool(g0 > 0 and nu0 > nu_a and nu0 > nu_b), g0, nu_a, nu_b


def conditions_2_11(
    moments: ArrayLike, theta: float, nu0: float, h: float = 1.0
) -> tuple[bool, float, float, float]:
    """
    (3.6) of seed 001 for (2.11), α = (0, cos ϑ, −sin ϑ).

    g0 = A1 − A2 α2² − A3 α3² > 0, ν0 > ν1 = A1 + 3h (A2 − A3)² α2² α3² / g0, ν0 > ν2 = A2 α2² + A3
    α3² + 3h (A2 − A3)(α2² − α3²). Returns (stable, g0, ν1, ν2).
    """
    A = np.asarray(moments, float)
    a2, a3 = math.cos(theta) ** 2, math.sin(theta) ** 2
    g0 = A[0] - A[1] * a2 - A[2] * a3
    nu1 = A[0] + 3.0 * h * (A[1] - A[2]) ** 2 * a2 * a3 / g0 if g0 != 0 else math.inf
    nu2 = A[1] * a2 + A[2] * a3 + 3.0 * h * (A[1] - A[2]) * (a2 - a3)
    return bool(g0 > 0 and nu0 > nu1 and nu0 > nu2), g0, nu1, nu2
