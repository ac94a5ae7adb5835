# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Libration points of the restricted circular three-body problem (seed 001 §1, §2, §4).

positions, the potentials W1, W2, the tidal tensor in the seed's frame, h°_α, κ, κ1.

Seed 001 (Rubanovsky) frame G0xyz: origin at the barycentre of the primaries M1, M2, x
through G1 → G2, z along the angular velocity Ω of the primaries, y along the motion of
G2; lengths in units of the primaries' distance a.  With μ = m2/(m1 + m2) the seed's
p = (1 − w)/(1 + w), w = m2/m1, is p = 1 − 2μ and (1.1) puts G1 at a1' = −μ, G2 at
a2' = 1 − μ; the mass fractions are μ1' = (1 + p)/2, μ2' = (1 − p)/2.

Frames: see ``environment.py`` (the rotating frame X, Y, Z, its relation to the seed's frame
G0xyz, and the tidal tensor H that lets ONE gravity-gradient model serve every environment).

Garbled in the transcription and re-derived here (see the functions below): (4.1) must read
W2° = ½ Σ {[¾(α_s² + 2√3 p α_s β_s sign y' + 3 β_s²) − γ_s²] A_s' − 2 k_s' γ_s}; (4.2) is
D_s = α_s² + 2√3 p α_s β_s sign y' + 3 β_s² ("d_s²" is α_s²); (4.3) is tg 2θ = −√3·p·sign y'
(not √(3p)); (4.5) is 2 κ κ1 = √(1 + 3p²), 4 κ1 = 10 − 3√(1 + 3p²), k_s' = κ1 k_s''.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

#: Earth–Moon mass ratio m_Moon / (m_Earth + m_Moon).
MU_EARTH_MOON = 0.012150584
#: Sun–(Earth + Moon) mass ratio.
MU_SUN_EARTH = 3.0404234e-6
#: Mean motion of the Moon about the Earth–Moon barycentre, rad/s (sidereal month 27.3217 d).
MEAN_MOTION_EARTH_MOON = 2.0 * math.pi / (27.321661 * 86400.0)
#: Mean motion of the Earth–Moon barycentre about the Sun, rad/s (sidereal year).
MEAN_MOTION_SUN_EARTH = 2.0 * math.pi / (365.256363004 * 86400.0)
#: Mean Earth–Moon distance, m.
DISTANCE_EARTH_MOON = 384400e3
#: 1 au, m.
DISTANCE_SUN_EARTH = 1.495978707e11

POINTS = ('L1', 'L2', 'L3', 'L4', 'L5')

#: v_seed = SEED_FROM_FRAME · v_frame: frame (X, Y, Z) = seed (y, z, x).
SEED_FROM_FRAME = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
#: v_frame = FRAME_FROM_SEED · v_seed.
FRAME_FROM_SEED = SEED_FROM_FRAME.T.copy()


def p_of_mu(mu: float) -> float:
    """Return the seed's p = (1 − w)/(1 + w), w = m2/m1, as 1 − 2μ ((1.1) of seed 001)."""
    return 1.0 - 2.0 * mu


def _check_mu(mu: float) -> float:
    mu = float(mu)
    if not (math.isfinite(mu) and 0.0 < mu <= 0.5):
        raise ValueError(f'mass ratio μ = m2/(m1 + m2) must be in (0, 1/2], got {mu!r}')
    return mu


# --------------------------------------------------------------------------- positions


def _f_collinear(x: float, mu: float) -> float:
    """∂W1/∂x' on the x axis ((1.6) of seed 001): −x + (1−μ)(x+μ)/|x+μ|³ + μ(x−1+μ)/|x−1+μ|³."""
    d1, d2 = x + mu, x - 1.0 + mu
    return -x + (1.0 - mu) * d1 / abs(d1) ** 3 + mu * d2 / abs(d2) ** 3


def _df_collinear(x: float, mu: float) -> float:
    d1, d2 = x + mu, x - 1.0 + mu
    return -1.0 - 2.0 * (1.0 - mu) / abs(d1) ** 3 - 2.0 * mu / abs(d2) ** 3


def collinear_point(mu: float, name: str) -> float:
    """
    X' of L1, L2 or L3 (barycentric, units of a) from the classical quintics, Newton-polished.

    γ = distance to the nearer primary (M2 for L1, L2; M1 for L3) is the single positive
    root (Descartes) of
      L1: γ⁵ − (3−μ)γ⁴ + (3−2μ)γ³ − μγ² + 2μγ − μ,           x = 1 − μ − γ,
      L2: γ⁵ + (3−μ)γ⁴ + (3−2μ)γ³ − μγ² − 2μγ − μ,           x = 1 − μ + γ,
      L3: γ⁵ + (2+μ)γ⁴ + (1+2μ)γ³ − (1−μ)γ² − 2(1−μ)γ − (1−μ),  x = −μ − γ.
    The root is polished by Newton on ∂W1/∂x' = 0, which is strictly monotone between the
    primaries and outside them (∂²W1/∂x'² = −1 − 2h⁰ < 0, (2.12) of seed 001).
    """
    mu = _check_mu(mu)
    to_x: Callable[[float], float]
    if name == 'L1':
        c, to_x = [1, -(3 - mu), 3 - 2 * mu, -mu, 2 * mu, -mu], lambda g: 1 - mu - g
    elif name == 'L2':
        c, to_x = [1, 3 - mu, 3 - 2 * mu, -mu, -2 * mu, -mu], lambda g: 1 - mu + g
    elif name == 'L3':
        c, to_x = [1, 2 + mu, 1 + 2 * mu, -(1 - mu), -2 * (1 - mu), -(1 - mu)], lambda g: -mu - g
    else:
        raise ValueError(f'not a collinear point: {name!r}')
    roots = np.roots(c)
    real = [r.real for r in roots if abs(r.imag) <= 1e-9 * max(1.0, abs(r)) and r.real > 0]
    g = max(real)
    x = to_x(g)
    for _ in range(50):
        step = _f_collinear(x, mu) / _df_collinear(x, mu)
        x -= step
        if abs(step) <= 1e-16 * max(1.0, abs(x)):
            break
    return float(x)


def point_position(mu: float, name: str) -> np.ndarray:
    """
    (x', y', z') of Lk in the seed's barycentric frame G0xyz, units of a.

    L4, L5 (section 4 of seed 001): x' = p/2, y' = ±√3/2 (L4: +, ahead of M2).
    """
    mu = _check_mu(mu)
    if name in ('L1', 'L2', 'L3'):
        return np.array([collinear_point(mu, name), 0.0, 0.0])
    if name in ('L4', 'L5'):
        return np.array(
            [0.5 * p_of_mu(mu), (1.0 if name == 'L4' else -1.0) * math.sqrt(3.0) / 2.0, 0.0]
        )
    raise ValueError(f'libration point must be one of {POINTS}, got {name!r}')


def libration_points(mu: float = MU_EARTH_MOON) -> dict[str, np.ndarray]:
    """All five points, seed frame, units of a: {"L1": (x', y', z'), ...}."""
    return {n: point_position(mu, n) for n in POINTS}


# --------------------------------------------------------------------------- potentials


def primaries(mu: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """((μ1', a1'), (μ2', a2')) of (1.1), (1.6) of seed 001."""
    return (1.0 - mu, -mu), (mu, 1.0 - mu)


def tidal_tensor_seed(mu: float, position: ArrayLike) -> np.ndarray:
    """
    H = Σ μ_i' d_i d_iᵀ / r_i^5 (d_i = position − G_i), seed (x, y, z) components.

    Its entries are h_α, h_β, h_γ, h_αβ, h_βγ, h_γα of (1.7) of seed 001 (H_xx = h_α, ...);
    tr H = h.  Dimensionless (units of Ω²).
    """
    P = np.asarray(position, dtype=float).reshape(3)
    H = np.zeros((3, 3))
    for m, a in primaries(mu):
        d = P - np.array([a, 0.0, 0.0])
        r = float(np.linalg.norm(d))
        H += m * np.outer(d, d) / r**5
    return H


def w1(mu: float, position: ArrayLike) -> float:
    """W1 of (1.6) of seed 001: −(x'² + y'²)/2 − Σ μ_i'/r_i'."""
    P = np.asarray(position, dtype=float).reshape(3)
    return float(
        -0.5 * (P[0] ** 2 + P[1] ** 2)
        - sum(m / np.linalg.norm(P - (a, 0.0, 0.0)) for m, a in primaries(mu))
    )


def hessian_w1(mu: float, position: ArrayLike) -> np.ndarray:
    """
    ∂²W1/∂x'_i∂x'_j (seed frame): −diag(1, 1, 0) − Σ μ_i' (3 d dᵀ − r² I)/r^5.

    On the x axis this is (2.12) of seed 001: diag(−1 − 2h⁰, −1 + h⁰, h⁰).
    """
    P = np.asarray(position, dtype=float).reshape(3)
    Hs = -np.diag([1.0, 1.0, 0.0])
    for m, a in primaries(mu):
        d = P - np.array([a, 0.0, 0.0])
        r = float(np.linalg.norm(d))
        Hs -= m * (3.0 * np.outer(d, d) - r * r * np.eye(3)) / r**5
    return Hs


def gradient_w2(mu: float, position: ArrayLike, N: np.ndarray, trace_J: float) -> np.ndarray:
    """
    ∂W2/∂(x', y', z') of (1.7) of seed 001 at fixed attitude, seed frame.

    W2 = Σ_i μ_i' [ (3/2) d_iᵀ N d_i / r_i^5 − ½ tr J / r_i^3 ] + (position-free terms), with
    N = R_s J R_sᵀ the inertia tensor in seed-frame components (R_s rows = seed axes in body).
    ∇ of one term: 3 N d r⁻⁵ − (15/2)(dᵀ N d) d r⁻⁷ + (3/2) tr J d r⁻⁵.
    """
    P = np.asarray(position, dtype=float).reshape(3)
    g = np.zeros(3)
    for m, a in primaries(mu):
        d = P - np.array([a, 0.0, 0.0])
        r = float(np.linalg.norm(d))
        g += m * (
            3.0 * N @ d / r**5 - 7.5 * float(d @ N @ d) * d / r**7 + 1.5 * trace_J * d / r**5
        )
    return g


# --------------------------------------------------------------------------- triangular quantities


def theta_triangular(mu: float, sign_y: float) -> float:
    """
    θ of (4.3) of seed 001: tg 2θ = −√3 p sign y'(0), θ ∈ (−π/4, π/4).

    (the transcription's "√3p" is √3·p: it is what cancels the α'β' term of D_s.)
    p: +1 → −1 takes θ from −π/6 to π/6 for L4 (y' > 0), as the seed says.
    """
    return 0.5 * math.atan(-math.sqrt(3.0) * p_of_mu(mu) * math.copysign(1.0, sign_y))


def kappa_triangular(mu: float) -> tuple[float, float]:
    """
    (κ, κ1) of (4.5) of seed 001, re-derived from W2 (the printed line is garbled).

    At L4/L5 H = ¼ [[1, √3 p s, 0], [√3 p s, 3, 0], [0, 0, 0]] (s = sign y'), eigenvalues
    (2 ∓ √(1+3p²))/4 along α', β' (rotation θ of (4.3)).  With α_s'² + β_s'² + γ_s² = 1,
    (3/2)Σ A_s c_sᵀ H c_s − ½ Σ A_s γ_s² = κ1 · ½ Σ (3κ A_s β_s'² − A_s γ_s²) + const, where

        4 κ1 = 10 − 3√(1 + 3p²),      2 κ κ1 = √(1 + 3p²),      k_s' = κ1 k_s''.

    Checks: p = 1 (one primary) gives κ = κ1 = 1, the circular orbit; p = 0 gives κ = 2/7.
    """
    p = p_of_mu(_check_mu(mu))
    s = math.sqrt(1.0 + 3.0 * p * p)
    kappa1 = (10.0 - 3.0 * s) / 4.0
    return s / (2.0 * kappa1), kappa1


def x_C(mu: float) -> float:
    """
    x'_C of section 4 of seed 001: x-axis crossing of the line through L4/L5 along β'.

    x'_C = (1 + p² − √(1+3p²))/(2p), evaluated as p(p² − 1)/(2(1 + p² + √(1+3p²))) (no 0/0
    at p = 0, equal masses, where C = G0).  x'_C − a1' runs from 0 (p = 1) to 1 (p = −1).
    """
    p = p_of_mu(_check_mu(mu))
    return p * (p * p - 1.0) / (2.0 * (1.0 + p * p + math.sqrt(1.0 + 3.0 * p * p)))


# --------------------------------------------------------------------------- environments


@dataclass(frozen=True)
class LibrationPoint:
    """Everything seed 001 uses about one point (seed frame, units of a and Ω)."""

    name: str
    mass_ratio: float
    position: np.ndarray  #: (x', y', z') seed frame
    p: float  #: (1.1)
    h0: float  #: h⁰ = Σ μ_i'/r_i'³ ((2.12)); = h°_α of (2.1) at L1–L3
    h_alpha: float | None  #: h°_α of (2.1) (collinear), None at L4/L5
    dh_dx: float | None  #: (∂h/∂x')₀ of (2.12) (collinear)
    theta: float | None  #: θ of (4.3) (triangular)
    kappa: float | None  #: κ of (4.5) (triangular)
    kappa1: float | None  #: κ1 of (4.5) (triangular)
    x_C: float | None  #: x'_C (triangular)
    tidal_seed: np.ndarray  #: H in seed components

    @property
    def collinear(self) -> bool:
        return self.name in ('L1', 'L2', 'L3')

    def to_dict(self) -> dict[str, Any]:
        d = {
            k: getattr(self, k)
            for k in (
                'name',
                'mass_ratio',
                'p',
                'h0',
                'h_alpha',
                'dh_dx',
                'theta',
                'kappa',
                'kappa1',
                'x_C',
            )
        }
        d['position'] = self.position.tolist()
        d['tidal_tensor_seed'] = self.tidal_seed.tolist()
        return d


def libration_point(name: str, mass_ratio: float = MU_EARTH_MOON) -> LibrationPoint:
    """
    Return the quantities of seed 001 at Lk.

    h°_α (2.1), (∂h/∂x')₀ (2.12), θ (4.3), κ, κ1 (4.5), x'_C.
    """
    mu = _check_mu(mass_ratio)
    pos = point_position(mu, name)
    H = tidal_tensor_seed(mu, pos)
    h0 = float(np.trace(H))
    p = p_of_mu(mu)
    if name in ('L1', 'L2', 'L3'):
        x = pos[0]
        dh = -3.0 * sum(m * (x - a) / abs(x - a) ** 5 for m, a in primaries(mu))
        return LibrationPoint(
            name, mu, pos, p, h0, float(H[0, 0]), float(dh), None, None, None, None, H
        )
    kap, kap1 = kappa_triangular(mu)
    return LibrationPoint(
        name, mu, pos, p, h0, None, None, theta_triangular(mu, pos[1]), kap, kap1, x_C(mu), H
    )


__all__ = [
    'DISTANCE_EARTH_MOON',
    'DISTANCE_SUN_EARTH',
    'FRAME_FROM_SEED',
    'LibrationPoint',
    'MEAN_MOTION_EARTH_MOON',
    'MEAN_MOTION_SUN_EARTH',
    'MU_EARTH_MOON',
    'MU_SUN_EARTH',
    'POINTS',
    'SEED_FROM_FRAME',
    'collinear_point',
    'gradient_w2',
    'hessian_w1',
    'kappa_triangular',
    'libration_point',
    'libration_points',
    'p_of_mu',
    'point_position',
    'primaries',
    'theta_triangular',
    'tidal_tensor_seed',
    'w1',
    'x_C',
]
