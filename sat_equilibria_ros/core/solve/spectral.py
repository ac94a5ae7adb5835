# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
All equilibria of seed 000, eqs. (2.1)+(2.2), by the spectral reduction.

Derivation (checked symbolically in ``test/test_spectral.py``)
---------------------------------------------------------------
Let ``y = (a21, a22, a23)`` and ``z = (a31, a32, a33)`` be the orbital Y (orbit normal) and
Z (radial) axes in principal body axes, and ``S = y yᵀ − 3 z zᵀ``.  Equations (2.1) say
exactly that the off-diagonal entries of ``S`` are ``S23 = a, S13 = b, S12 = c``;
equations (2.2) say that ``y, z`` are orthonormal, i.e. that ``S`` has the spectrum
``{1, −3, 0}`` (eigenvectors ``y, z, x = y × z``).  Conversely a real symmetric ``S`` with
that spectrum and those off-diagonals gives exactly four equilibria ``(±y, ±z)`` (the
eigenvalues are simple, so the unit eigenvectors are unique up to sign).  Hence

    equilibria  <->  diagonals d = (d1, d2, d3) with
    tr S = −2,   σ2(S) = −3,   det S = 0.

The first two conditions put ``e = d + 2/3·(1,1,1)`` on the circle ``|e| = ρ`` in the plane
``Σ e_i = 0`` with ``ρ² = 26/3 − 2(a² + b² + c²)``; with ``e = ρ(cos θ u + sin θ w)``,
``u = (1,−1,0)/√2``, ``w = (1,1,−2)/√6``, the last condition becomes the trigonometric
polynomial of degree 3

    f(θ) = 70/27 + 2abc + F3 sin 3θ − F1 Re(Z e^{iθ}),
    F3 = ρ³ (2/3)^{3/2} / 4,   F1 = ρ √(2/3),
    Z  = a² e^{−iπ/6} + b² e^{−5iπ/6} + c² e^{iπ/2}.

Consequences used here:

* no parameter-dependent division anywhere: the torque along an axis, in a principal
  plane, ``|a| = |b|``, zero torque are ordinary points;
* for ``ρ > 0`` the coefficient ``F3`` is positive, so ``f`` is never identically zero:
  the real equilibria are always isolated and at most 6·4 = 24;
* ``a² + b² + c² > 13/3`` (ρ² < 0) admits no equilibrium (a tighter bound than (4.1));
* completeness is certified, not hoped for: the critical points of ``f`` are the roots on
  the unit circle of the cubic ``α s³ + β̄ s² + β s + α`` in ``s = e^{2iθ}``; between two
  consecutive critical points ``f`` is monotone, so every root is found by bracketing a
  sign change, and a critical value within the fold tolerance is a merged (degenerate)
  root.
"""

from __future__ import annotations

import cmath
from dataclasses import dataclass
import math

import numpy as np

#: Centre of the diagonal circle: d = −2/3 (1, 1, 1) + e.
D_CENTRE = -2.0 / 3.0
#: ρ² = RHO2_ZERO − 2 (a² + b² + c²).
RHO2_ZERO = 26.0 / 3.0
#: Largest a² + b² + c² that admits an equilibrium (ρ = 0).
TORQUE_NORM2_MAX = 13.0 / 3.0
#: A critical value |f(θc)| below FOLD_TOL·scale counts as a root there (two or more
#: equilibria merged at a fold).  In parameter terms, torques within about 1e-12
#: (dimensionless) of a fold are reported as the merged, degenerate equilibrium.
FOLD_TOL = 1e-12
#: |ρ²| up to this is a point on the bound a² + b² + c² = 13/3 (to rounding): the circle
#: is the single diagonal −2/3 (1,1,1), an equilibrium iff ``point_has_root(F0)``.  The
#: scalar solver and ``regions.classify_batch`` share this rule.
RHO2_ROUNDING = 1e-13


def point_has_root(F0: float) -> bool:
    """
    Check whether a point on the bound (ρ = 0) is an equilibrium.

    True when F0 = 70/27 + 2abc is zero to the fold tolerance (absolute scale).
    """
    return abs(F0) <= FOLD_TOL * max(1.0, abs(F0))


#: f's constants: F1 = K1 ρ, F3 = K3 ρ³ (shared with regions.py)
K1 = _SQRT_2_3 = math.sqrt(2.0 / 3.0)
K3 = _F3_FACTOR = (2.0 / 3.0) ** 1.5 / 4.0
_HALF_SQRT3 = math.sqrt(3.0) / 2.0
#: |a|, |b| or |c| above this is far beyond the existence bound (√(13/3) ≈ 2.08).
_FAR_BEYOND = 1e100
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class TrigPolynomial:
    """
    The trigonometric polynomial f(θ) = F0 + F3 sin 3θ − Gr cos θ + Gi sin θ (``G = F1 Z``).

    With its circle radius ρ (ρ = −1: a² + b² + c² > 13/3, no circle at all).
    """

    rho: float
    F0: float
    F3: float
    Gr: float
    Gi: float

    @classmethod
    def from_abc(cls, a: float, b: float, c: float) -> TrigPolynomial:
        if max(abs(a), abs(b), abs(c)) > _FAR_BEYOND:
            return cls(-1.0, 0.0, 0.0, 0.0, 0.0)  # far beyond the bound (and a² could overflow)
        rho2 = RHO2_ZERO - 2.0 * (a * a + b * b + c * c)
        # beyond the bound (beyond rounding of it) nothing exists: ρ = −1 marks the empty case
        rho = (
            math.sqrt(rho2) if rho2 > RHO2_ROUNDING else (0.0 if rho2 >= -RHO2_ROUNDING else -1.0)
        )
        Zr = _HALF_SQRT3 * (a * a - b * b)
        Zi = c * c - 0.5 * (a * a + b * b)
        rho_pos = max(rho, 0.0)
        F1 = rho_pos * _SQRT_2_3
        return cls(rho, 70.0 / 27.0 + 2.0 * a * b * c, _F3_FACTOR * rho_pos**3, F1 * Zr, F1 * Zi)

    @property
    def scale(self) -> float:
        """Size of the terms of f; tolerances are relative to it."""
        return abs(self.F0) + self.F3 + math.hypot(self.Gr, self.Gi)

    def f(self, t: float) -> float:
        st = math.sin(t)
        return (
            self.F0 + self.F3 * st * (3.0 - 4.0 * st * st) - self.Gr * math.cos(t) + self.Gi * st
        )

    def df(self, t: float) -> float:
        return 3.0 * self.F3 * math.cos(3.0 * t) + self.Gr * math.sin(t) + self.Gi * math.cos(t)

    def d2f(self, t: float) -> float:
        return -9.0 * self.F3 * math.sin(3.0 * t) + self.Gr * math.cos(t) - self.Gi * math.sin(t)

    def critical_points(self) -> list[float]:
        """
        Sorted θ in [0, 2π) that include every real zero of f' (extra points are harmless).

        f' is antiperiodic with period π, so its zeros come in pairs θ, θ + π and are the
        arguments/2 of the unit-circle roots of α s³ + β̄ s² + β s + α, α = 3F3/2,
        β = (Gi + i Gr)/2.  The roots come from Cardano's formula polished by Newton, or
        from the balanced companion eigenvalues when that check fails (tiny ρ); they are
        accepted within a generous band around |s| = 1.
        """
        alpha = 1.5 * self.F3
        beta = complex(0.5 * self.Gi, 0.5 * self.Gr)
        if alpha <= 1e-300:
            # f' = Gr sin θ + Gi cos θ: the cubic degenerates to its middle terms.
            roots = [-beta / beta.conjugate()] if beta != 0 else []
        else:
            p, q = beta.conjugate() / alpha, beta / alpha
            cardano = _cubic_roots(p, q)
            if cardano is not None:
                roots = cardano
            else:
                comp = np.zeros((3, 3), dtype=complex)
                comp[0, :] = (-p, -q, -1.0)
                comp[1, 0] = comp[2, 1] = 1.0
                roots = [_newton_cubic(r, p, q) for r in np.linalg.eigvals(comp).tolist()]
        pts: list[float] = []
        for s in roots:
            if abs(abs(s) - 1.0) > 1e-3:
                continue
            t = 0.5 * cmath.phase(s)  # already Newton-polished on the cubic
            pts.append(t % _TWO_PI)
            pts.append((t + math.pi) % _TWO_PI)
        pts.sort()
        return pts

    def real_roots(self) -> tuple[list[float], list[bool]]:
        """All real roots θ of f in [0, 2π) and whether each is degenerate (merged at a fold)."""
        tol = FOLD_TOL * max(self.scale, 1e-300)
        if self.rho < 0.0:
            return [], []  # a² + b² + c² > 13/3
        if self.rho == 0.0:
            # The circle is a point: a root iff f vanishes there (boundary of existence).
            return ([0.0], [True]) if point_has_root(self.F0) else ([], [])
        if abs(self.F0) > self.F3 + math.hypot(self.Gr, self.Gi) + tol:
            return [], []  # |F0| beats every oscillating term: f has one sign
        crit = self.critical_points()
        fc = [self.f(t) for t in crit]
        sign = [0 if abs(v) <= tol else (1 if v > 0 else -1) for v in fc]
        roots: list[float] = []
        degenerate: list[bool] = []
        n = len(crit)
        for k in range(n):
            if sign[k] == 0:
                # a merged root at a critical point; skip if it continues a zero run
                if not (k > 0 and sign[k - 1] == 0 and crit[k] - crit[k - 1] < 1e-6):
                    roots.append(crit[k])
                    degenerate.append(True)
                continue
            j = (k + 1) % n
            if sign[k] * sign[j] < 0:
                lo, hi = crit[k], crit[j] if j > k else crit[j] + _TWO_PI
                roots.append(self._bracketed_root(lo, hi, fc[k]) % _TWO_PI)
                degenerate.append(False)
        if n > 1 and sign[0] == 0 and sign[-1] == 0 and crit[0] + _TWO_PI - crit[-1] < 1e-6:
            roots.pop(0)  # a zero run that wraps around 2π was reported twice
            degenerate.pop(0)
        return roots, degenerate

    def _bracketed_root(self, lo: float, hi: float, f_lo: float) -> float:
        """
        Return the single root of the monotone f on (lo, hi).

        Halley's method kept in the bracket (bisection when a step leaves it).  f, f', f'' are
        inlined (the hot loop).
        """
        F0, F3, Gr, Gi = self.F0, self.F3, self.Gr, self.Gi
        sin, cos = math.sin, math.cos
        increasing = f_lo < 0.0
        # start at the root of the Hermite cubic with zero slopes at both ends (the ends
        # are critical points): f_lo + (f_hi − f_lo)(3s² − 2s³) = 0
        r = f_lo / (f_lo - self.f(hi))
        t = lo + (hi - lo) * (0.5 - math.sin(math.asin(min(1.0, max(-1.0, 1.0 - 2.0 * r))) / 3.0))
        eps = 4e-16 * max(1.0, abs(hi))
        for _ in range(100):
            st, ct = sin(t), cos(t)
            s3 = st * (3.0 - 4.0 * st * st)
            g = Gr * ct - Gi * st
            v = F0 + F3 * s3 - g
            if v == 0.0:
                return t
            if (v < 0.0) == increasing:
                lo = t
            else:
                hi = t
            d1 = 3.0 * F3 * ct * (4.0 * ct * ct - 3.0) + Gr * st + Gi * ct
            den = 2.0 * d1 * d1 - v * (g - 9.0 * F3 * s3)
            step = 2.0 * v * d1 / den if den != 0.0 else math.inf
            if abs(step) <= eps:
                return t - step
            t_new = t - step
            if not lo < t_new < hi:
                t_new = 0.5 * (lo + hi)
                if hi - lo <= eps:
                    return t_new
            t = t_new
        return t


def _cubic_roots(p: complex, q: complex) -> list[complex] | None:
    """Roots of s³ + p s² + q s + 1 by Cardano, Newton-polished; None if they fail the check."""
    P = q - p * p / 3.0
    Q = 2.0 * p * p * p / 27.0 - p * q / 3.0 + 1.0
    disc = cmath.sqrt(Q * Q / 4.0 + P * P * P / 27.0)
    w = -Q / 2.0 + disc
    w2 = -Q / 2.0 - disc
    if abs(w2) > abs(w):
        w = w2
    if w == 0:
        u = [0j, 0j, 0j]
    else:
        C = w ** (1.0 / 3.0)
        u = [C * k - P / (3.0 * C * k) for k in _CUBE_ROOTS_OF_UNITY]
    roots = []
    scale = 1.0 + abs(p) + abs(q)
    for ui in u:
        s = _newton_cubic(ui - p / 3.0, p, q)
        if abs(((s + p) * s + q) * s + 1.0) > 1e-10 * scale * max(1.0, abs(s)) ** 3:
            return None
        roots.append(s)
    return roots


def _newton_cubic(s: complex, p: complex, q: complex) -> complex:
    for _ in range(2):
        dg = (3.0 * s + 2.0 * p) * s + q
        if dg == 0:
            break
        s -= (((s + p) * s + q) * s + 1.0) / dg
    return s


_CUBE_ROOTS_OF_UNITY = (
    1.0 + 0j,
    complex(-0.5, math.sqrt(3.0) / 2.0),
    complex(-0.5, -math.sqrt(3.0) / 2.0),
)


def equilibria_at(
    a: float, b: float, c: float, rho: float, thetas: list[float]
) -> tuple[np.ndarray, np.ndarray]:
    """
    Return the four equilibria (±y, ±z) of each root θ and their residuals: (4k, 3, 3), (4k,).

    S(θ) has the diagonal d = −2/3 (1,1,1) + ρ (cos θ u + sin θ w) and the off-diagonals
    S23 = a, S13 = b, S12 = c.  For an eigenvalue λ of S, adj(S − λI) = κ v vᵀ with
    κ = Π(μ − λ) over the other two eigenvalues (4 for λ = 1, 12 for λ = −3, both > 0), so
    the column with the largest diagonal entry, divided by its square root, is the unit
    eigenvector v (up to the factor √κ removed by normalizing) with its largest component
    positive.  Scalar code: k ≤ 6 and this is the hot path of every solve.  The residual is
    that of ``equilibrium_residual``: (2.1) and orthonormality, the same for all four signs.
    """
    rows: list[tuple[tuple[float, float, float], ...]] = []  # DCMs as rows X, Y, Z
    residuals: list[float] = []
    for t in thetas:
        cu, sw = rho * math.cos(t) * _INV_SQRT2, rho * math.sin(t) * _INV_SQRT6
        d1, d2, d3 = D_CENTRE + cu + sw, D_CENTRE - cu + sw, D_CENTRE - 2.0 * sw
        y1, y2, y3 = _null_vector(d1 - 1.0, d2 - 1.0, d3 - 1.0, a, b, c)
        z1, z2, z3 = _null_vector(d1 + 3.0, d2 + 3.0, d3 + 3.0, a, b, c)
        x1, x2, x3 = y2 * z3 - y3 * z2, y3 * z1 - y1 * z3, y1 * z2 - y2 * z1
        residuals.append(
            max(
                abs(y2 * y3 - 3.0 * z2 * z3 - a),
                abs(y3 * y1 - 3.0 * z3 * z1 - b),
                abs(y1 * y2 - 3.0 * z1 * z2 - c),
                abs(x1 * x1 + x2 * x2 + x3 * x3 - 1.0),
                abs(y1 * y1 + y2 * y2 + y3 * y3 - 1.0),
                abs(z1 * z1 + z2 * z2 + z3 * z3 - 1.0),
                abs(x1 * y1 + x2 * y2 + x3 * y3),
                abs(x1 * z1 + x2 * z2 + x3 * z3),
                abs(y1 * z1 + y2 * z2 + y3 * z3),
            )
        )
        x, y, z = (x1, x2, x3), (y1, y2, y3), (z1, z2, z3)
        mx, my, mz = (-x1, -x2, -x3), (-y1, -y2, -y3), (-z1, -z2, -z3)
        rows += ((x, y, z), (mx, my, z), (mx, y, mz), (x, my, mz))  # X = Y × Z in each
    return np.array(rows), np.repeat(residuals, 4)


def _null_vector(
    m11: float, m22: float, m33: float, a: float, b: float, c: float
) -> tuple[float, float, float]:
    """
    Return the unit null vector of the rank-2 symmetric [[m11, c, b], [c, m22, a], [b, a, m33]].

    The matrix has a positive-definite adjugate; the vector is the adjugate column with the
    largest diagonal entry.
    """
    A11, A22, A33 = m22 * m33 - a * a, m11 * m33 - b * b, m11 * m22 - c * c
    if A11 >= A22 and A11 >= A33:
        col = (A11, a * b - c * m33, c * a - b * m22)
    elif A22 >= A33:
        col = (a * b - c * m33, A22, c * b - a * m11)
    else:
        col = (c * a - b * m22, c * b - a * m11, A33)
    n = math.sqrt(col[0] * col[0] + col[1] * col[1] + col[2] * col[2])
    return col[0] / n, col[1] / n, col[2] / n


_INV_SQRT2 = 1.0 / math.sqrt(2.0)
_INV_SQRT6 = 1.0 / math.sqrt(6.0)


def solve_spectral(a: float, b: float, c: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Every real equilibrium of (2.1)+(2.2) of seed 000 for any real (a, b, c).

    Returns ``(dcm, degenerate, residual)``: ``dcm`` of shape (n, 3, 3) with rows = orbital
    axes X, Y, Z expressed in principal body axes (the seed's a_ij, table (1.1)), so that
    v_orbital = dcm · v_body; ``degenerate`` (n,) flags equilibria at which two or more
    solutions merge (a fold or cusp of the parameter space); ``residual`` (n,) is that of
    (2.1)+(2.2) (``equilibrium_residual``; sign flips leave it unchanged bit for bit).
    n is a multiple of 4, ≤ 24.
    """
    poly = TrigPolynomial.from_abc(a, b, c)
    thetas, degenerate = poly.real_roots()
    if not thetas:
        return np.empty((0, 3, 3)), np.empty(0, dtype=bool), np.empty(0)
    dcm, residual = equilibria_at(a, b, c, poly.rho, thetas)
    return dcm, np.repeat(np.asarray(degenerate, dtype=bool), 4), residual
