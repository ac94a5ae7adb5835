# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Path tracking of the gyrostat's parameter homotopy (the direct problem, not in the seeds).

Parameter homotopy for (*) in principal axes.  Unknowns w = (y, z) ∈ C⁶ (z = α, the tidal
axis).  Dimensionless system (Â = A/s, κ = k/(q ω0 s), τ = T/(q ω0² s)):

    F_i = d_i (y_j y_k − 3h z_j z_k) + y_j κ_k − y_k κ_j − τ_i   (i, j, k) cyclic,
          d = (Â3 − Â2, Â1 − Â3, Â2 − Â1);   F_4 = y·y − 1, F_5 = z·z − 1, F_6 = y·z.

msolve (test/test_gyrostat.py) gives 24 complex solutions counted with multiplicity at
generic (A, h, κ, τ) — κ = 0 included, where this is (2.1)+(2.2) of seed 000.  The start
system is the core problem at a fixed generic point whose 24 solutions are all real
(``solve_spectral``); every target is reached along the complex arc

    P(t) = P0 + s(t)(P1 − P0),   s(t) = γ t / (1 + (γ − 1) t),   t ∈ [0, 1]

with a fixed random complex γ (the gamma trick): the arc misses the discriminant of the
family with probability one, so the paths stay nonsingular on [0, 1) and their finite
endpoints include every isolated solution of the target.  Completeness certificate: the
number of isolated solutions of any member of the family is at most the generic number
24, so 24 distinct nonsingular zeros are all of them; each endpoint is certified to be
within 2β of a distinct nonsingular zero by Smale's α-theory (below), so the certificate
does not depend on how well the paths were tracked.  The parameters are
(A, h, κ, τ) with e = 3 h d formed from them: the segment must stay in this family (with
e free the generic count is 40).  Tracking: RK4 predictor on dw/dt = −F_w⁻¹ F_t, three
Newton corrections with a contraction test down to the rounding floor of F (estimated
per path as |J⁻¹ r|, r = a few ulps of F's terms: it reaches ~1e-10 relative at
|κ| ~ 1e3 because of the ~|κ|² conditioning there), per-path adaptive steps, vectorized.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .system import _d, _jacobian, _Params, _residual, _residual_t, _term_size
from ..solve.spectral import solve_spectral

#: Generic start point (principal moments, h, torque as seed-000 (a, b, c)): 24 real roots.
_START_MOMENTS = np.array([0.9137, 1.2461, 0.8402])
_START_ABC = (0.1173, -0.0821, 0.0637)
_GAMMAS = tuple(
    complex(math.cos(t), math.sin(t)) for t in (2.113, -1.271, 0.731, -2.437, 1.509, -0.389)
)
GENERIC_COUNT = 24


class _Segment:
    def __init__(self, P0: tuple[Any, ...], P1: tuple[Any, ...], gamma: complex) -> None:
        self.A0, self.h0, self.k0, self.t0 = (np.asarray(x, dtype=complex) for x in P0)
        A1, h1, k1, t1 = (np.asarray(x, dtype=complex) for x in P1)
        self.dA, self.dh, self.dk, self.dt = A1 - self.A0, h1 - self.h0, k1 - self.k0, t1 - self.t0
        self.gamma = gamma

    def s(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        g = self.gamma
        return g * t / (1.0 + (g - 1.0) * t), g / (1.0 + (g - 1.0) * t) ** 2

    def params(self, t: ArrayLike) -> tuple[_Params, _Params]:
        """Parameters and their t-derivatives at times t (m,)."""
        s, ds = self.s(np.asarray(t, dtype=float))
        s, ds = s[:, None], ds[:, None]
        A = self.A0 + s * self.dA
        h = self.h0 + s[:, 0] * self.dh
        d = _d(A)
        dd = ds * _d(self.dA)[None, :]
        e = 3.0 * h[:, None] * d
        de = 3.0 * (ds[:, 0, None] * self.dh * d + h[:, None] * dd)
        kap = self.k0 + s * self.dk
        tau = self.t0 + s * self.dt
        return _Params(d, e, kap, tau), _Params(dd, de, ds * self.dk, ds * self.dt)


#: Relative size of the rounding noise of F, and fixed unit phases for its direction.
_EPS_NOISE = 8.0 * np.finfo(float).eps
_NOISE_PHASES = np.exp(1j * np.array([0.3, 2.9, -1.7, 1.1, -2.6, 0.7]))


def _velocity(seg: _Segment, w: np.ndarray, t: ArrayLike) -> np.ndarray:
    P, dP = seg.params(t)
    return -np.linalg.solve(_jacobian(w, P), _residual_t(w, dP)[..., None])[..., 0]


def _norm(v: np.ndarray) -> np.ndarray:
    result: np.ndarray = np.max(np.abs(v), axis=-1)
    return result


@dataclass
class _TrackResult:
    w: np.ndarray  # (m, 6) endpoints (complex)
    reached: np.ndarray  # (m,) bool: tracked to t = 1
    diverged: np.ndarray  # (m,) bool: left every bounded set (solution at infinity)
    t: np.ndarray  # (m,) last accepted t
    steps: int


def _track(
    seg: _Segment,
    w0: np.ndarray,
    *,
    max_iter: int = 2000,
    dt0: float = 0.05,
    dt_max: float = 0.2,
    dt_min: float = 1e-9,
    big: float = 1e7,
) -> _TrackResult:
    m = w0.shape[0]
    w = w0.astype(complex).copy()
    t = np.zeros(m)
    dt = np.full(m, dt0)
    active = np.ones(m, bool)
    diverged = np.zeros(m, bool)
    it = 0
    while active.any() and it < max_iter:
        it += 1
        idx = np.flatnonzero(active)
        wi, ti = w[idx], t[idx]
        h = np.minimum(dt[idx], 1.0 - ti)
        hc = h[:, None]
        try:
            k1 = _velocity(seg, wi, ti)
            k2 = _velocity(seg, wi + 0.5 * hc * k1, ti + 0.5 * h)
            k3 = _velocity(seg, wi + 0.5 * hc * k2, ti + 0.5 * h)
            k4 = _velocity(seg, wi + hc * k3, ti + h)
        except np.linalg.LinAlgError:
            k1 = k2 = k3 = k4 = np.full_like(wi, np.nan)
        wp = wi + hc / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        tn = ti + h
        P, _ = seg.params(tn)
        scale = 1.0 + _norm(wp)
        ok = np.all(np.isfinite(wp), axis=1)
        first = last = floor = np.zeros(len(idx))
        for n in range(3):
            wq = np.where(ok[:, None], wp, 0)
            Jm = _jacobian(wq, P)
            F = _residual(wq, P)
            if n == 0:
                # rounding noise of F (a few ulps of its largest terms, fixed pseudo-random
                # phases) mapped through J⁻¹: the level below which Newton cannot converge
                rhs = np.stack([F, _NOISE_PHASES * _EPS_NOISE * _term_size(wq, P)], axis=-1)
            else:
                rhs = F[..., None]
            try:
                sol = np.linalg.solve(Jm, rhs)
            except np.linalg.LinAlgError:
                sol = np.stack(
                    [np.linalg.lstsq(Jm[i], rhs[i], rcond=None)[0] for i in range(len(F))]
                )
            delta = sol[..., 0]
            if n == 0:
                floor = _norm(sol[..., 1]) / scale
                floor = np.where(np.isfinite(floor), floor, np.inf)
            wp = wp - delta
            nd = _norm(delta) / scale
            nd = np.where(np.isfinite(nd), nd, np.inf)
            if n == 0:
                first = nd
            else:
                ok &= nd <= 0.5 * last + 1e-13 + floor  # contraction (down to the noise floor)
            last = nd
        ok &= (first < 1e-3) & (last < np.maximum(1e-10, floor)) & (floor < 1e-6)
        # accept / reject
        acc = idx[ok]
        w[acc] = wp[ok]
        t[acc] = tn[ok]
        dt[acc] = np.minimum(dt[acc] * 1.8, dt_max)
        rej = idx[~ok]
        dt[rej] *= 0.4
        done = t >= 1.0
        div = _norm(w) > big
        diverged |= div & active
        active &= ~done & ~div & (dt >= dt_min)
    reached = t >= 1.0
    return _TrackResult(w, reached, diverged, t, it)


_START_CACHE: dict[str, Any] = {}


def _start_system() -> tuple[tuple[Any, ...], np.ndarray]:
    """(P0, w0): the fixed start point and its 24 real solutions (core solver, seed 000)."""
    if not _START_CACHE:
        A0 = _START_MOMENTS
        a, b, c = _START_ABC
        dcm = solve_spectral(a, b, c)[0]
        assert len(dcm) == GENERIC_COUNT
        tau0 = _d(A0) * np.array([a, b, c])
        _START_CACHE['P0'] = (A0, 1.0, np.zeros(3), tau0)
        _START_CACHE['w0'] = np.concatenate([dcm[:, 1], dcm[:, 2]], axis=1)
    return _START_CACHE['P0'], _START_CACHE['w0']
