# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Regions of parameter space (seed 000 §3–§4): classification, folds, margins.

A region is a connected set of (a, b, c) with a fixed number of equilibria (24, 16, 8 or 0).
Its boundaries are folds: a critical value g = f(θc) of the trigonometric polynomial of
``solve/spectral.py`` crosses zero and a pair of roots (two equilibrium quadruples) appears
or disappears.  Because f'(θc) = 0, dg/dp = ∂f/∂p at fixed θc, known in closed form
(``f_gradient``), so the nearest point of a fold surface is found by minimum-norm Newton
steps (``project_to_fold``), in the dimensionless (a, b, c) or, with weights, in N·m.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from functools import partial
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import kernels
from .solve.spectral import FOLD_TOL, K1, K3, RHO2_ROUNDING, TrigPolynomial

_K1, _K3 = K1, K3
_SQ3 = math.sqrt(3.0)


def region_label(count: int, degenerate: bool) -> str:
    """``R24``, ``R16``, ``R8``, ``R0``; ``fold`` on a boundary (merged equilibria)."""
    return 'fold' if degenerate else f'R{count}'


def f_gradient(a: float, b: float, c: float, t: float) -> tuple[float, tuple[float, float, float]]:
    """
    f(θ; a, b, c) and ∂f/∂(a, b, c) at fixed θ (ρ > 0).

    The closed form of spectral.py, f = 70/27 + 2abc + F3 sin 3θ − F1 (Zr cos θ − Zi sin θ), F1 =
    K1 ρ, F3 = K3 ρ³, ρ² = 26/3 − 2(a²+b²+c²), Zr = (√3/2)(a² − b²), Zi = c² − (a²+b²)/2.  Scalar
    code (hot).
    """
    rho = math.sqrt(26.0 / 3.0 - 2.0 * (a * a + b * b + c * c))
    ct, st, s3 = math.cos(t), math.sin(t), math.sin(3.0 * t)
    Zr, Zi = 0.5 * _SQ3 * (a * a - b * b), c * c - 0.5 * (a * a + b * b)
    L = Zr * ct - Zi * st
    f = 70.0 / 27.0 + 2.0 * a * b * c + _K3 * rho**3 * s3 - _K1 * rho * L
    # ∂ρ/∂p = −2p/ρ;  ∂f/∂p = ∂F0/∂p + (3 K3 ρ² s3 − K1 L) ∂ρ/∂p − K1 ρ ∂L/∂p
    k = (3.0 * _K3 * rho * rho * s3 - _K1 * L) * (-2.0 / rho)
    m = _K1 * rho
    return f, (
        2.0 * b * c + k * a - m * (_SQ3 * a * ct + a * st),
        2.0 * a * c + k * b - m * (-_SQ3 * b * ct + b * st),
        2.0 * a * b + k * c - m * (-2.0 * c * st),
    )


#: Largest change of a, b or c per Newton step in ``project_to_fold``.
_MAX_STEP = 0.05


def project_to_fold(
    p0: Iterable[float],
    theta0: float,
    weights: Iterable[float] | None = None,
    iterations: int = 80,
    give_up_beyond: float = math.inf,
    cov: ArrayLike | None = None,
    start: Iterable[float] | None = None,
) -> tuple[tuple[float, float, float], float] | None:
    """
    Find the nearest point of the fold surface of the critical point that starts at θ0 for p0.

    Nearest in the weighted norm √Σ wᵢ Δpᵢ², found by minimum-norm Newton steps tracking
    that critical point (steps ≤ 0.05 so that the tracking holds).  Returns (p_fold,
    distance), or None when the critical point disappears on the way (it merges with
    another: a cusp, not a fold), the iteration does not settle, or the path leaves
    ``give_up_beyond``.

    ``cov`` (3×3, symmetric positive semidefinite) instead of ``weights``: the Mahalanobis
    distance √(Δpᵀ cov⁻¹ Δp) (a covariance of (a, b, c)); the steps are Δp = −λ cov ∇g, so a
    singular ``cov`` moves only within its range (directions without uncertainty are never
    taken), where the metric is its pseudo-inverse.  ``start``: begin the iteration there
    instead of at p0 (θ0 a critical point at ``start``; e.g. a sampled point near the fold,
    when every gradient vanishes at p0).
    """
    a0, b0, c0 = (float(v) for v in p0)
    w = (1.0, 1.0, 1.0) if weights is None else tuple(float(v) for v in weights)
    Minv = (
        np.diag([1.0 / w[0], 1.0 / w[1], 1.0 / w[2]])
        if cov is None
        else np.asarray(cov, dtype=float)
    )
    # the metric itself (cov's pseudo-inverse: every step stays in cov's range, where it is exact)
    M = np.diag(w) if cov is None else np.linalg.pinv(Minv, hermitian=True)

    def norm(da: float, db: float, dc: float) -> float:
        d = np.array([da, db, dc])
        return math.sqrt(max(float(d @ M @ d), 0.0))

    a, b, c = (a0, b0, c0) if start is None else (float(v) for v in start)
    theta = theta0
    two_pi = 2.0 * math.pi
    kind = TrigPolynomial.from_abc(a, b, c).d2f(theta0) > 0.0  # a minimum or a maximum of f
    for _ in range(iterations):
        poly = TrigPolynomial.from_abc(a, b, c)
        if poly.rho <= 1e-9:
            return None
        crit = [t for t in poly.critical_points() if (poly.d2f(t) > 0.0) == kind]
        if not crit:
            return None
        theta_new = min(crit, key=lambda t: abs((t - theta + math.pi) % two_pi - math.pi))
        if abs((theta_new - theta + math.pi) % two_pi - math.pi) > 0.3:
            return None  # the tracked critical point vanished (merged: a cusp, not a fold)
        theta = theta_new
        g, grad = f_gradient(a, b, c, theta)
        mg = Minv @ np.asarray(grad)
        denom = float(grad[0] * mg[0] + grad[1] * mg[1] + grad[2] * mg[2])
        if not denom > 0.0 or not math.isfinite(denom):
            return None
        lam = (g + grad[0] * (a0 - a) + grad[1] * (b0 - b) + grad[2] * (c0 - c)) / denom
        na, nb, nc = a0 - lam * mg[0], b0 - lam * mg[1], c0 - lam * mg[2]
        step = max(abs(na - a), abs(nb - b), abs(nc - c))
        if step > _MAX_STEP:  # damp long jumps: the linear model is local
            f = _MAX_STEP / step
            na, nb, nc = a + (na - a) * f, b + (nb - b) * f, c + (nc - c) * f
        a, b, c = na, nb, nc
        dist = norm(a - a0, b - b0, c - c0)
        if abs(g) <= 1e-12 and step <= 1e-12:
            return (a, b, c), dist
        if dist > 1.5 * give_up_beyond:
            return None  # already farther than a fold found before
    if TrigPolynomial.from_abc(a, b, c).rho <= 0.0 or abs(f_gradient(a, b, c, theta)[0]) > 1e-9:
        return None
    return (a, b, c), norm(a - a0, b - b0, c - c0)


def fold_distance(
    a: float,
    b: float,
    c: float,
    weights: Iterable[float] | None = None,
    thetas: Iterable[float] | None = None,
    limit: float = math.inf,
    axis_fallback: bool = True,
    cov: ArrayLike | None = None,
) -> float:
    """
    Distance from (a, b, c) to the nearest fold (∞ if none is found).

    The minimum over the critical points θc (or the given ``thetas``) of the distance to
    that critical point's fold surface (``project_to_fold``), nearest first-order candidates
    first, abandoning paths longer than 1.5× the best so far.  Zero on a fold; beyond the bound
    a² + b² + c² > 13/3, the distance to that sphere.  ``weights``: metric Σ wᵢ Δpᵢ² (for
    N·m: wᵢ = sᵢ² with Tᵢ = sᵢ pᵢ).  ``limit``: folds farther than this are not searched
    for (∞ is returned when none is nearer): the cheap question "is a fold within ...?".
    ``cov``: the Mahalanobis metric of a covariance of (a, b, c) instead of ``weights`` (see
    ``project_to_fold``); no axis fallback then (``uncertainty.margin`` scans instead).
    """
    poly = TrigPolynomial.from_abc(a, b, c)
    if poly.rho < 0.0:
        return math.nan  # beyond the bound: no fold to speak of (see boundary_distance)
    if poly.rho == 0.0:
        return 0.0
    w = (1.0, 1.0, 1.0) if weights is None else tuple(float(v) for v in weights)
    Minv = (
        np.diag([1.0 / w[0], 1.0 / w[1], 1.0 / w[2]])
        if cov is None
        else np.asarray(cov, dtype=float)
    )
    candidates = []
    for t in poly.critical_points() if thetas is None else thetas:
        g, grad = f_gradient(a, b, c, t)
        norm = math.sqrt(max(float(np.asarray(grad) @ Minv @ np.asarray(grad)), 0.0))
        candidates.append((abs(g) / norm if norm > 0 else math.inf, t))
    best = math.inf
    for _, t in sorted(candidates):  # nearest first-order estimate first: prunes the rest early
        found = project_to_fold((a, b, c), t, w, give_up_beyond=min(best, limit), cov=cov)
        if found is not None:
            best = min(best, found[1])
    if (
        cov is None
        and best == math.inf
        and axis_fallback
        and thetas is None
        and all(math.isinf(fo) for fo, _ in candidates)
    ):
        best = _axis_search(
            a, b, c, reach=min(2.2, limit)
        )  # every gradient vanishes (zero torque)
    return best if best <= limit else math.inf


def _axis_search(a: float, b: float, c: float, reach: float = 2.2) -> float:
    """
    Find the smallest step along ±a, ±b, ±c that changes the number of equilibria.

    It is an upper bound of the distance to the nearest fold; found by scanning then
    bisecting.
    """
    from .solve.spectral import solve_spectral

    n0 = len(solve_spectral(a, b, c)[0])
    best = math.inf
    steps = [reach * k / 64 for k in range(1, 65)]  # reach: how far to look
    for k in range(3):
        for sign in (1.0, -1.0):
            lo = 0.0
            for t in steps:
                if t >= best:
                    break
                if len(solve_spectral(*_shift(a, b, c, k, sign * t))[0]) != n0:
                    hi = t
                    for _ in range(40):
                        mid = 0.5 * (lo + hi)
                        if len(solve_spectral(*_shift(a, b, c, k, sign * mid))[0]) != n0:
                            hi = mid
                        else:
                            lo = mid
                    best = min(best, hi)
                    break
                lo = t
    return best


def _shift(a: float, b: float, c: float, k: int, h: float) -> tuple[float, float, float]:
    v = [a, b, c]
    v[k] += h
    return v[0], v[1], v[2]


def classify_batch(
    a: ArrayLike,
    b: ArrayLike,
    c: ArrayLike,
    chunk: int = 16_384,
    progress: Callable[[int, int], None] | None = None,
) -> np.ndarray:
    """
    Count the equilibria (0, 8, 16, 24; 4·k at folds within tolerance) for arrays a, b, c.

    Vectorized form of the certified count of ``solve/spectral.py``: the critical points of
    f come from the cubic s³ + p s² + q s + 1 (p = β̄/α, q = β/α) solved by Cardano for all
    points at once, its unit-circle roots give θ₁..θₘ in [0, π) (m = 1 or 3); since f' is
    antiperiodic, f(θ + π) = 2 F0 − f(θ), so the six critical values in circular order are
    F0 + h(θ₁..θₘ), F0 − h(θ₁..θₘ), h = f − F0.  f is monotone between them: the number of
    roots is the number of sign changes around the circle.  ``progress(done, total)`` is
    called after each chunk (long sweeps).

    Batches of ``kernels.MIN_POINTS`` or more run the compiled kernel when numba is there and
    loaded (``kernels.for_batch``: the same count point for point; ``SAT_EQUILIBRIA_NUMBA=0``
    forces numpy).
    """
    a, b, c = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (a, b, c)))
    shape = a.shape
    a, b, c = a.ravel(), b.ravel(), c.ravel()
    out = np.empty(a.size, dtype=np.int64)
    count = _count_fast
    if (mod := kernels.for_batch('regions', a.size)) is not None:
        a, b, c = (np.ascontiguousarray(v) for v in (a, b, c))
        count = partial(_count_compiled, mod.count_fast)
        chunk = max(chunk, 65_536)  # the compiled kernel holds no per-chunk temporaries
    for start in range(0, a.size, chunk):
        sl = slice(start, start + chunk)
        out[sl] = count(a[sl], b[sl], c[sl])
        if progress is not None:
            progress(min(start + chunk, a.size), a.size)
    return out.reshape(shape)


def _count_compiled(kernel: Any, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """
    ``_count_fast``'s count by the compiled kernel (``kernels._regions_nb.count_fast``).

    The same tests and thresholds; the rows it is not sure of go to the same exact
    ``_count_chunk``.
    """
    count = np.empty(a.size, dtype=np.int64)
    exact = np.empty(a.size, dtype=np.uint8)
    if kernel(a, b, c, count, exact):
        e = exact.view(bool)
        count[e] = _count_chunk(a[e], b[e], c[e])
    return count


_OMEGA = np.exp(2j * np.pi * np.arange(3) / 3)
#: the fast path trusts a row when every unit-circle test is this clear of its threshold and
#: every critical value this far (relative to f's scale) from zero; else the exact path
_CLEAR_CIRCLE = (1e-9, 1e-4)
_CLEAR_VALUE = 1e-7


def _count_fast(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """
    ``_count_chunk``'s count, about twice as fast for points with equilibria.

    Cardano's roots unpolished (a critical value's error is second order in the critical point's),
    the cube root in polar form, sign changes of values known to be nonzero. A row where any of
    that could matter — a root near the unit-circle threshold, a critical value within 1e-7 of zero
    (relative), the Cardano breakdown at tiny ρ — is counted by ``_count_chunk``.
    """
    r2 = a * a + b * b + c * c
    rho2 = 26.0 / 3.0 - 2.0 * r2
    count = np.zeros(a.size, dtype=np.int64)
    F0 = 70.0 / 27.0 + 2.0 * a * b * c
    rho = np.sqrt(np.maximum(rho2, 0.0))
    F1 = rho * K1
    F3 = K3 * rho**3
    Gr = F1 * (math.sqrt(3.0) / 2.0) * (a * a - b * b)
    Gi = F1 * (c * c - 0.5 * (a * a + b * b))
    hyp = np.hypot(Gr, Gi)
    exact = np.abs(rho2) <= 1e-6  # the bound's rounding band and tiny ρ: the careful path
    live = ~exact & (rho2 > 0.0) & (np.abs(F0) <= F3 + hyp * (1 + 1e-12) + 1e-15)
    idx = np.flatnonzero(live)
    if idx.size:
        F0l, F3l, Grl, Gil, hl = F0[idx], F3[idx], Gr[idx], Gi[idx], hyp[idx]
        with np.errstate(divide='ignore', invalid='ignore'):
            alpha = 1.5 * F3l
            beta = 0.5 * (Gil + 1j * Grl)
            p, q = np.conj(beta) / alpha, beta / alpha
            P = q - p * p / 3.0
            Q = 2.0 * p**3 / 27.0 - p * q / 3.0 + 1.0
            disc = np.sqrt(Q * Q / 4.0 + P**3 / 27.0)
            w1, w2 = -Q / 2 + disc, -Q / 2 - disc
            w = np.where(np.abs(w1) >= np.abs(w2), w1, w2)
            C = np.cbrt(np.abs(w)) * np.exp(1j * (np.angle(w) / 3.0))
            Ck = C[:, None] * _OMEGA
            s = Ck - (P[:, None] / 3.0) / Ck - p[:, None] / 3.0
        off = np.abs(np.abs(s) - 1.0)
        on = off < 1e-6
        unsure = (
            ((off > _CLEAR_CIRCLE[0]) & (off < _CLEAR_CIRCLE[1])).any(axis=1)
            | ~on.any(axis=1)
            | ~np.isfinite(off).all(axis=1)
        )
        theta = np.where(on, np.mod(0.5 * np.angle(s), np.pi), np.inf)
        theta.sort(axis=1)
        valid = np.isfinite(theta)
        t = np.where(valid, theta, 0.0)
        st = np.sin(t)
        h = (
            F3l[:, None] * st * (3.0 - 4.0 * st * st)
            - Grl[:, None] * np.cos(t)
            + Gil[:, None] * st
        )
        h[:, 1] = np.where(valid[:, 1], h[:, 1], h[:, 0])
        h[:, 2] = np.where(valid[:, 2], h[:, 2], h[:, 1])
        seq = np.concatenate([F0l[:, None] + h, F0l[:, None] - h], axis=1)
        scale = np.abs(F0l) + F3l + hl
        unsure |= (np.abs(seq) <= _CLEAR_VALUE * scale[:, None]).any(axis=1)
        pos = seq > 0.0
        changes = (pos != np.roll(pos, -1, axis=1)).sum(axis=1)
        count[idx] = 4 * changes
        exact[idx[unsure]] = True
    if exact.any():
        count[exact] = _count_chunk(a[exact], b[exact], c[exact])
    return count


def _count_chunk(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    r2 = a * a + b * b + c * c
    rho2 = 26.0 / 3.0 - 2.0 * r2
    rho = np.sqrt(np.maximum(rho2, 0.0))
    F0 = 70.0 / 27.0 + 2.0 * a * b * c
    F1 = rho * K1
    F3 = K3 * rho**3
    Gr = F1 * (math.sqrt(3.0) / 2.0) * (a * a - b * b)
    Gi = F1 * (c * c - 0.5 * (a * a + b * b))
    count = np.zeros(a.size, dtype=np.int64)
    # on the bound a²+b²+c² = 13/3 (to rounding) the circle is a point: a root iff F0 ≈ 0
    point = np.abs(rho2) <= RHO2_ROUNDING  # the rule of spectral.point_has_root, vectorized
    count[point] = np.where(
        np.abs(F0[point]) <= FOLD_TOL * np.maximum(np.abs(F0[point]), 1.0), 4, 0
    )
    live = (rho2 > RHO2_ROUNDING) & (np.abs(F0) <= F3 + np.hypot(Gr, Gi) * (1 + 1e-12) + 1e-15)
    if not live.any():
        return count
    F0, F3, Gr, Gi = F0[live], F3[live], Gr[live], Gi[live]
    with np.errstate(divide='ignore', invalid='ignore'):
        alpha = 1.5 * F3
        beta = 0.5 * (Gi + 1j * Gr)
        p, q = np.conj(beta) / alpha, beta / alpha
        P = q - p * p / 3.0
        Q = 2.0 * p**3 / 27.0 - p * q / 3.0 + 1.0
        disc = np.sqrt(Q * Q / 4.0 + P**3 / 27.0)
        w = np.where(np.abs(-Q / 2 + disc) >= np.abs(-Q / 2 - disc), -Q / 2 + disc, -Q / 2 - disc)
        C = w ** (1.0 / 3.0)
        Ck = C[:, None] * _OMEGA
        s = Ck - (P[:, None] / 3.0) / Ck - p[:, None] / 3.0
        for _ in range(2):  # Newton polish on the cubic
            g = ((s + p[:, None]) * s + q[:, None]) * s + 1.0
            dg = (3.0 * s + 2.0 * p[:, None]) * s + q[:, None]
            s = s - g / dg
    valid = np.abs(np.abs(s) - 1.0) < 1e-6
    # f' always has a zero; none found means Cardano broke down (tiny ρ: α ~ ρ³ ≪ |β|), where
    # f' → Gr sin θ + Gi cos θ, zero at θ = atan2(−Gi, Gr) (mod π)
    lost = ~valid.any(axis=1)
    if lost.any():
        s[lost, 0] = np.exp(2j * np.arctan2(-Gi[lost], Gr[lost]))
        valid[lost, 0] = True
    theta = np.where(valid, np.mod(0.5 * np.angle(s), np.pi), np.inf)
    theta.sort(axis=1)
    valid = np.isfinite(theta)
    t = np.where(valid, theta, 0.0)
    st = np.sin(t)
    h = F3[:, None] * st * (3.0 - 4.0 * st * st) - Gr[:, None] * np.cos(t) + Gi[:, None] * st
    # forward-fill invalid slots with the previous valid value: no spurious sign change
    h[:, 1] = np.where(valid[:, 1], h[:, 1], h[:, 0])
    h[:, 2] = np.where(valid[:, 2], h[:, 2], h[:, 1])
    seq = np.concatenate([F0[:, None] + h, F0[:, None] - h], axis=1)
    tol = FOLD_TOL * (np.abs(F0) + F3 + np.hypot(Gr, Gi))
    sg = np.where(np.abs(seq) <= tol[:, None], 0.0, np.sign(seq))
    changes = (sg * np.roll(sg, -1, axis=1) < 0).sum(axis=1)
    # a run of zero critical values is one merged root (as in TrigPolynomial.real_roots)
    zero = sg == 0
    runs = (zero & ~np.roll(zero, 1, axis=1)).sum(axis=1) + (zero.all(axis=1))
    count[live] = 4 * (changes + runs)
    return count


def root_theta(dcm_principal: np.ndarray) -> float:
    """
    θ of the root of f that an equilibrium (DCM in principal axes) belongs to.

    The diagonal of S = y yᵀ − 3 z zᵀ is −2/3 (1,1,1) + ρ (cos θ u + sin θ w).
    """
    y, z = dcm_principal[1], dcm_principal[2]
    d = y * y - 3.0 * z * z + 2.0 / 3.0
    u = (d[0] - d[1]) / math.sqrt(2.0)
    w = (d[0] + d[1] - 2.0 * d[2]) / math.sqrt(6.0)
    return math.atan2(w, u) % (2.0 * math.pi)


def bracketing_critical_points(a: float, b: float, c: float, theta: float) -> list[float]:
    """Return the two critical points of f on either side of the root θ (its fold partners)."""
    crit = TrigPolynomial.from_abc(a, b, c).critical_points()
    if not crit:
        return []
    after = [t for t in crit if t > theta]
    before = [t for t in crit if t <= theta]
    hi = after[0] if after else crit[0]
    lo = before[-1] if before else crit[-1]
    return [lo, hi] if lo != hi else [lo]


def _fibonacci_sphere(n: int) -> np.ndarray:
    i = np.arange(n) + 0.5
    phi = np.arccos(1.0 - 2.0 * i / n)
    theta = math.pi * (1.0 + math.sqrt(5.0)) * i
    return np.stack(
        [np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)], axis=1
    )


_DIRECTIONS = _fibonacci_sphere(512)


def boundary_distance(
    a: float, b: float, c: float, near: float = 0.02, limit: float = 0.25
) -> float:
    """
    Distance (dimensionless) to the nearest region boundary, ∞ if none within ``limit``.

    The minimum of (i) ``fold_distance`` (projection onto the folds of the existing critical
    points: exact to first order and beyond) and (ii) a sampled search for any change of the
    equilibrium count on spheres of radii near·(¼, ½, 1, 2, 4, …) ≤ limit around the point,
    512 directions each (``classify_batch``) — this catches boundaries where new equilibria
    are born, as an upper bound at the shell radius.  NaN beyond the bound 13/3.
    """
    d = fold_distance(
        a, b, c, limit=limit, axis_fallback=False
    )  # the shells below cover that case
    if math.isnan(d) or d == 0.0:
        return d
    n0 = int(classify_batch(a, b, c))
    radii = [near * f for f in (0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0) if near * f <= limit]
    if radii and radii[-1] < limit:
        radii.append(limit)
    p = np.array([a, b, c])
    pts = (p[None, None, :] + np.asarray(radii)[:, None, None] * _DIRECTIONS[None, :, :]).reshape(
        -1, 3
    )
    changed = (
        (classify_batch(pts[:, 0], pts[:, 1], pts[:, 2]) != n0).reshape(len(radii), -1).any(axis=1)
    )
    if changed.any():
        d = min(d, radii[int(np.argmax(changed))])
    return d
