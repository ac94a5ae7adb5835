"""All equilibria of seed 000, eqs. (2.1)+(2.2), by the spectral reduction.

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
import math
from dataclasses import dataclass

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
#: Below this circle radius every root gives the same equilibria to ~1e-7: they are
#: reported once, as degenerate (a² + b² + c² within ~1e-14 of the bound 13/3).
RHO_POINT = 1e-7

_U = np.array([1.0, -1.0, 0.0]) / math.sqrt(2.0)
_W = np.array([1.0, 1.0, -2.0]) / math.sqrt(6.0)
_SQRT_2_3 = math.sqrt(2.0 / 3.0)
_F3_FACTOR = (2.0 / 3.0) ** 1.5 / 4.0
_HALF_SQRT3 = math.sqrt(3.0) / 2.0
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class TrigPolynomial:
    """f(θ) = F0 + F3 sin 3θ − Gr cos θ + Gi sin θ (``G = F1 Z``) and its circle radius ρ."""

    rho: float
    F0: float
    F3: float
    Gr: float
    Gi: float

    @classmethod
    def from_abc(cls, a: float, b: float, c: float) -> "TrigPolynomial":
        rho2 = RHO2_ZERO - 2.0 * (a * a + b * b + c * c)
        rho = math.sqrt(rho2) if rho2 > 0.0 else 0.0
        F1 = rho * _SQRT_2_3
        Zr = _HALF_SQRT3 * (a * a - b * b)
        Zi = c * c - 0.5 * (a * a + b * b)
        return cls(rho, 70.0 / 27.0 + 2.0 * a * b * c, _F3_FACTOR * rho**3, F1 * Zr, F1 * Zi)

    @property
    def scale(self) -> float:
        """Size of the terms of f; tolerances are relative to it."""
        return abs(self.F0) + self.F3 + math.hypot(self.Gr, self.Gi)

    def f(self, t: float) -> float:
        return self.F0 + self.F3 * math.sin(3.0 * t) - self.Gr * math.cos(t) + self.Gi * math.sin(t)

    def df(self, t: float) -> float:
        return 3.0 * self.F3 * math.cos(3.0 * t) + self.Gr * math.sin(t) + self.Gi * math.cos(t)

    def d2f(self, t: float) -> float:
        return -9.0 * self.F3 * math.sin(3.0 * t) + self.Gr * math.cos(t) - self.Gi * math.sin(t)

    def critical_points(self) -> list[float]:
        """Sorted θ in [0, 2π) that include every real zero of f' (extra points are harmless).

        f' is antiperiodic with period π, so its zeros come in pairs θ, θ + π and are the
        arguments/2 of the unit-circle roots of α s³ + β̄ s² + β s + α, α = 3F3/2,
        β = (Gi + i Gr)/2.  Roots are taken from the balanced companion eigenvalues (robust
        for any ρ), accepted within a generous band around |s| = 1 and polished by Newton.
        """
        alpha = 1.5 * self.F3
        beta = complex(0.5 * self.Gi, 0.5 * self.Gr)
        if alpha <= 1e-300:
            # f' = Gr sin θ + Gi cos θ: the cubic degenerates to its middle terms.
            roots = [-beta / beta.conjugate()] if beta != 0 else []
        else:
            comp = np.zeros((3, 3), dtype=complex)
            comp[0, :] = (-beta.conjugate() / alpha, -beta / alpha, -1.0)
            comp[1, 0] = comp[2, 1] = 1.0
            roots = np.linalg.eigvals(comp).tolist()
        pts: list[float] = []
        for s in roots:
            if abs(abs(s) - 1.0) > 1e-3:
                continue
            t = 0.5 * cmath.phase(s)
            t = self._polish_critical(t)
            pts.append(t % _TWO_PI)
            pts.append((t + math.pi) % _TWO_PI)
        pts.sort()
        return pts

    def _polish_critical(self, t: float) -> float:
        for _ in range(3):
            g, h = self.df(t), self.d2f(t)
            if h == 0.0:
                break
            step = g / h
            if abs(step) > 1e-2:  # not in Newton's basin: keep the eigenvalue estimate
                break
            t -= step
            if abs(step) < 1e-15:
                break
        return t

    def real_roots(self) -> tuple[list[float], list[bool]]:
        """All real roots θ of f in [0, 2π) and whether each is degenerate (merged at a fold)."""
        tol = FOLD_TOL * max(self.scale, 1e-300)
        if self.rho == 0.0:
            # The circle is a point: a root iff f vanishes there (boundary of existence).
            return ([0.0], [True]) if abs(self.F0) <= tol else ([], [])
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
        if roots and self.rho < RHO_POINT:
            return roots[:1], [True]  # the circle is a point to working precision
        return roots, degenerate

    def _bracketed_root(self, lo: float, hi: float, f_lo: float) -> float:
        """The single root of the monotone f on (lo, hi): safeguarded Newton (rtsafe)."""
        increasing = f_lo < 0.0
        f_hi = self.f(hi)
        t = lo + (hi - lo) * f_lo / (f_lo - f_hi)  # regula falsi start
        eps = 4e-16 * max(1.0, abs(hi))
        for _ in range(100):
            v = self.f(t)
            if v == 0.0:
                return t
            if (v < 0.0) == increasing:
                lo = t
            else:
                hi = t
            d = self.df(t)
            step = v / d if d != 0.0 else math.inf
            if abs(step) <= eps:
                return t - step
            t_new = t - step
            if not lo < t_new < hi:
                t_new = 0.5 * (lo + hi)
                if hi - lo <= eps:
                    return t_new
            t = t_new
        return t


def diagonals(rho: float, thetas: np.ndarray) -> np.ndarray:
    """d(θ) = −2/3 (1,1,1) + ρ (cos θ u + sin θ w), shape (k, 3)."""
    return D_CENTRE + rho * (np.cos(thetas)[:, None] * _U + np.sin(thetas)[:, None] * _W)


def frames_from_diagonals(a: float, b: float, c: float, d: np.ndarray) -> np.ndarray:
    """Four DCMs (±y, ±z) per diagonal, shape (4k, 3, 3), rows X, Y, Z in body axes.

    y and z are the unit eigenvectors of S for the eigenvalues 1 and −3 (``eigh`` sorts
    them last and first; the gaps are ≥ 1, so they are accurate to rounding); each is
    signed so that its largest component is positive, then X = Y × Z.
    """
    k = d.shape[0]
    S = np.empty((k, 3, 3))
    S[:] = ((0.0, c, b), (c, 0.0, a), (b, a, 0.0))
    S[:, _DIAG, _DIAG] = d
    V = np.linalg.eigh(S)[1]
    z, y = _positive_major(V[:, :, 0]), _positive_major(V[:, :, 2])
    ys = (y[:, None, :] * _SIGN_Y).reshape(4 * k, 3)
    zs = (z[:, None, :] * _SIGN_Z).reshape(4 * k, 3)
    out = np.empty((4 * k, 3, 3))
    out[:, 0] = ys[:, _P1] * zs[:, _P2] - ys[:, _P2] * zs[:, _P1]
    out[:, 1] = ys
    out[:, 2] = zs
    return out


_DIAG = np.arange(3)
_P1 = np.array([1, 2, 0])
_P2 = np.array([2, 0, 1])
_SIGN_Y = np.array([1.0, -1.0, 1.0, -1.0])[:, None]
_SIGN_Z = np.array([1.0, 1.0, -1.0, -1.0])[:, None]


def _positive_major(v: np.ndarray) -> np.ndarray:
    """Rows of v, each signed so that its component of largest magnitude is positive."""
    major = v[np.arange(v.shape[0]), np.argmax(np.abs(v), axis=1)]
    return v * np.sign(major)[:, None]


def solve_spectral(a: float, b: float, c: float) -> tuple[np.ndarray, np.ndarray]:
    """Every real equilibrium of (2.1)+(2.2) of seed 000 for any real (a, b, c).

    Returns ``(dcm, degenerate)``: ``dcm`` of shape (n, 3, 3) with rows = orbital axes X, Y, Z
    expressed in principal body axes (the seed's a_ij, table (1.1)), so that
    v_orbital = dcm · v_body; ``degenerate`` (n,) flags equilibria at which two or more
    solutions merge (a fold or cusp of the parameter space).  n is a multiple of 4, ≤ 24.
    """
    poly = TrigPolynomial.from_abc(a, b, c)
    thetas, degenerate = poly.real_roots()
    if not thetas:
        return np.empty((0, 3, 3)), np.empty(0, dtype=bool)
    d = diagonals(poly.rho, np.asarray(thetas))
    return frames_from_diagonals(a, b, c, d), np.repeat(np.asarray(degenerate, dtype=bool), 4)
