# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The inverse problem of seed 001.

The rotor momentum that makes a given attitude an equilibrium, (2.4)–(2.9), (4.8), and the families
(2.10), (2.11), (4.9), (4.10).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .conditions import sufficient_conditions
from ..attitude import quaternions_xyzw
from ..environment import TidalEnvironment
from ..libration import libration_point, MU_EARTH_MOON
from ..model import Spacecraft
from ...errors import InputError


@dataclass(frozen=True)
class InverseSolution:
    """
    One equilibrium of the inverse problem (seed 001 (2.4)–(2.8)), principal axes.

    ``alpha`` = the tidal axis in body axes (given), ``gamma`` = the rotation axis Y in body
    axes, ``k_reduced`` = k' of (2.7) (k'' of (4.8) at L4/L5) in kg·m² (the same units as A),
    sigma, lam, nu = the multipliers σ0, λ0, ν0.
    """

    alpha: np.ndarray
    gamma: np.ndarray
    k_reduced: np.ndarray
    sigma: float
    lam: float
    nu: float
    h: float


def lambda_squared(moments: ArrayLike, alpha: ArrayLike) -> float:
    """λ0² of (2.9) of seed 001: Σ_(123) (A2 − A3)² α2² α3² (= Σ A_s² α_s² − σ0²), ≥ 0."""
    A = np.asarray(moments, float)
    a = np.asarray(alpha, float)
    return float(
        sum(
            (A[(i + 1) % 3] - A[(i + 2) % 3]) ** 2 * a[(i + 1) % 3] ** 2 * a[(i + 2) % 3] ** 2
            for i in range(3)
        )
    )


def inverse_problem(
    moments: ArrayLike,
    alpha: ArrayLike,
    nu0: float,
    h: float = 1.0,
    *,
    gamma: ArrayLike | None = None,
    lambda_tol: float = 1e-12,
) -> list[InverseSolution]:
    """
    Seed 001 (2.4)–(2.8) (and (4.8) with h = κ).

    The orientations with the unit body direction ``alpha`` (principal axes) along the tidal axis
    and the rotor moments k' that make them equilibria, for the multiplier ν0.

    λ0 ≠ 0: two solutions, λ0 = ±√λ0², γ = λ0⁻¹(σ0 − A)α (2.6), k' = 3λ0 h α + (ν0 − A)γ (2.7);
    they differ by the half-turn about α and k' changes sign.  λ0 = 0 (α a principal axis,
    (2.9)): γ is any unit vector ⊥ α (``gamma``, default the two principal axes ⊥ α, ±) and
    k' = (ν0 − A)γ (2.8).
    """
    A = np.asarray(moments, dtype=float).reshape(3)
    a = np.asarray(alpha, dtype=float).reshape(3)
    a = a / np.linalg.norm(a)
    sigma = float(A @ (a * a))  # (2.4)
    lam2 = lambda_squared(A, a)  # (2.5), (2.9)
    scale = float(np.max(np.abs(A)))
    out = []
    if lam2 > (lambda_tol * scale) ** 2:
        lam0 = math.sqrt(lam2)
        for lam in (lam0, -lam0):
            g = (sigma - A) * a / lam  # (2.6)
            k = 3.0 * lam * h * a + (nu0 - A) * g  # (2.7)
            out.append(InverseSolution(a, g, k, sigma, lam, float(nu0), h))
        return out
    if gamma is None:
        i = int(np.argmax(np.abs(a)))
        gammas = []
        for j in range(3):
            if j != i:
                e = np.zeros(3)
                e[j] = 1.0
                gammas += [e, -e]
    else:
        gammas = [np.asarray(gamma, dtype=float).reshape(3)]
    for g in gammas:
        g = g - (g @ a) * a
        g = g / np.linalg.norm(g)
        out.append(InverseSolution(a, g, (nu0 - A) * g, sigma, 0.0, float(nu0), h))  # (2.8)
    return out


def family_2_10(moments: ArrayLike, theta: float, nu0: float) -> InverseSolution:
    """(2.10) of seed 001 (and (4.9)): x1 along the tidal axis, γ = (0, sin ϑ, cos ϑ)."""
    A = np.asarray(moments, float)
    g = np.array([0.0, math.sin(theta), math.cos(theta)])
    k = np.array([0.0, (nu0 - A[1]) * math.sin(theta), (nu0 - A[2]) * math.cos(theta)])
    return InverseSolution(np.array([1.0, 0.0, 0.0]), g, k, float(A[0]), 0.0, float(nu0), math.nan)


def family_2_11(moments: ArrayLike, theta: float, nu0: float, h: float = 1.0) -> InverseSolution:
    """
    Return the family (2.11) of seed 001 (and (4.10) with h = κ).

    α = (0, cos ϑ, −sin ϑ), γ = (0, sin ϑ, cos ϑ),

        k2' = [ν0 − A2 − 3(A2 − A3) h cos²ϑ] sin ϑ,   k3' = [ν0 − A3 − 3(A3 − A2) h sin²ϑ] cos ϑ.

    The transcription prints "+3(A2 − A3)" and "+3(A3 − A2)": with those signs (*) fails
    (``test_family_2_11_printed_signs_fail``); (2.7) with λ0 = −Σ A α γ = −(A2 − A3) sin ϑ cos ϑ
    gives the minus signs, i.e. k_i' = [ν0 − A_i − 3h(A_i − A_j) α_i²] γ_i.
    """
    A = np.asarray(moments, float)
    s, c = math.sin(theta), math.cos(theta)
    a = np.array([0.0, c, -s])
    g = np.array([0.0, s, c])
    k = np.array(
        [
            0.0,
            (nu0 - A[1] - 3.0 * (A[1] - A[2]) * h * c * c) * s,
            (nu0 - A[2] - 3.0 * (A[2] - A[1]) * h * s * s) * c,
        ]
    )
    sigma = float(A @ (a * a))
    lam = -float(np.sum(A * a * g))
    return InverseSolution(a, g, k, sigma, lam, float(nu0), h)


def reduced_residual(
    moments: ArrayLike, alpha: ArrayLike, gamma: ArrayLike, k_reduced: ArrayLike, h: float
) -> np.ndarray:
    """(*) in reduced units, principal axes: y × Jy − 3h α × Jα + y × k' (zero at equilibrium)."""
    A = np.asarray(moments, float)
    a, g, k = (np.asarray(v, float) for v in (alpha, gamma, k_reduced))
    return np.cross(g, A * g) - 3.0 * h * np.cross(a, A * a) + np.cross(g, k)


def _spacecraft(inertia: Spacecraft | ArrayLike) -> Spacecraft:
    if isinstance(inertia, Spacecraft):
        return inertia
    J = np.asarray(inertia, dtype=float)
    if J.shape == (3,):
        return Spacecraft.from_principal(*J)
    if J.shape == (6,):
        return Spacecraft.from_tensor(*J)
    return Spacecraft(J)


def libration_inverse(
    inertia: Spacecraft | ArrayLike,
    direction: ArrayLike,
    nu0: float,
    *,
    point: str = 'L1',
    mass_ratio: float = MU_EARTH_MOON,
    mean_motion: float | None = None,
    gamma: ArrayLike | None = None,
    circular: bool = False,
) -> dict[str, Any]:
    """
    Return the inverse problem of seed 001 as a JSON-friendly dict (the CLI ``libration`` command).

    ``inertia``: principal moments (3,), tensor entries (6,: ixx iyy izz ixy ixz iyz) or 3x3,
    kg·m²; ``direction``: the body direction (body axes) to put along the x axis (L1–L3:
    pointing at the primaries), along β' (L4, L5: at the point C) or along the radial Z
    (``circular=True``); ``nu0`` kg·m².  Returns the point data, and per solution the frame
    DCM (rows X, Y, Z in body axes), quaternion, the rotor momentum k (N·m·s, body axes),
    the reduced k' / k'', multipliers, residual and the sufficient conditions.
    """
    sc = _spacecraft(inertia)
    from ..environment import check_mean_motion
    from ..libration import MEAN_MOTION_EARTH_MOON

    w0 = check_mean_motion(mean_motion if mean_motion is not None else MEAN_MOTION_EARTH_MOON)
    if not math.isfinite(nu0) or abs(nu0) > 1e6 * float(np.max(sc.principal_moments)):
        raise InputError(f'ν0 = {nu0!r} kg·m² is out of range (at most 1e6 × the largest moment)')
    env = (
        TidalEnvironment.circular(w0)
        if circular
        else TidalEnvironment.libration(point, mass_ratio, w0)
    )
    P = sc.body_from_principal
    A = sc.principal_moments
    alpha = P.T @ np.asarray(direction, float)
    sols = inverse_problem(
        A, alpha, nu0, env.h_eff, gamma=None if gamma is None else P.T @ np.asarray(gamma, float)
    )
    items = []
    for s in sols:
        Rt = np.array(
            [np.cross(s.gamma, s.alpha), s.gamma, s.alpha]
        )  # tidal frame, principal axes
        R = env.tidal_frame.T @ Rt @ P.T  # frame DCM, body axes
        k = env.q * w0 * (P @ s.k_reduced)  # N·m·s
        if not np.all(np.isfinite(k)):
            raise InputError(f'the rotor momentum for ν0 = {nu0!r} overflows: out of range')
        res = np.linalg.norm(env.equilibrium_residual(R, sc.inertia, k))
        cond = sufficient_conditions(A, s.alpha, s.gamma, s.k_reduced, env.h_eff)
        items.append(
            {
                'lambda0': s.lam,
                'sigma0': s.sigma,
                'nu0': s.nu,
                'dcm': R.tolist(),
                'quaternion_xyzw': quaternions_xyzw(R[None])[0].tolist(),
                'gamma_principal': s.gamma.tolist(),
                'alpha_principal': s.alpha.tolist(),
                'k_reduced': s.k_reduced.tolist(),
                'rotor_momentum_nms': k.tolist(),
                'torque_residual_nm': float(res),
                'sufficient_conditions': cond.to_dict(),
            }
        )
    info = {'circular': True} if circular else libration_point(point, mass_ratio).to_dict()
    return {
        'point': None if circular else point,
        'mass_ratio': None if circular else mass_ratio,
        'mean_motion': w0,
        'q': env.q,
        'h_eff': env.h_eff,
        'point_data': info,
        'principal_moments': A.tolist(),
        'lambda0_zero': len(sols) > 0 and sols[0].lam == 0.0,
        'solutions': items,
    }
