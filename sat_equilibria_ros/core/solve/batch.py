# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
All equilibria of seed 000, eqs. (2.1)+(2.2), for arrays of (a, b, c).

The vectorized form of ``solve/spectral.py``, step for step.

Per point, the spectral solver (module docstring of ``spectral.py``) finds the critical
points of the trigonometric polynomial f(θ) = F0 + F3 sin 3θ − Gr cos θ + Gi sin θ (the
unit-circle roots of the cubic α s³ + β̄ s² + β s + α, by Cardano polished by Newton, the
companion eigenvalues where that check fails), brackets every root of f between consecutive
critical points with a sign change, refines it by safeguarded Halley steps from the
Hermite-cubic start, flags a critical value within the fold tolerance as a merged
(degenerate) root, and turns each root θ into the four attitudes (±y, ±z) through the
adjugate null vectors of S − λI.  Here each of those steps runs on all points of a chunk at
once (numpy over (N, 6) arrays, the Halley loop over the live brackets only), with the same
constants, branch rules and order, so that point i of the batch is ``solve(a[i], b[i], c[i])``:
the same count, the same DCMs in the same order (to rounding), the same degenerate flags
(``test/core/test_batch.py`` checks it on random and special sets).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .result import EquilibriumSet
from .spectral import (
    _F3_FACTOR,
    _SQRT_2_3,
    D_CENTRE,
    equilibria_at,
    FOLD_TOL,
    point_has_root,
    RHO2_ROUNDING,
    RHO2_ZERO,
    TrigPolynomial,
)
from .. import kernels

_FAR_BEYOND = 1e100
_HALF_SQRT3 = math.sqrt(3.0) / 2.0
_TWO_PI = 2.0 * math.pi
_OMEGA = np.array(
    [1.0 + 0j, complex(-0.5, math.sqrt(3.0) / 2.0), complex(-0.5, -math.sqrt(3.0) / 2.0)]
)
_INV_SQRT2 = 1.0 / math.sqrt(2.0)
_INV_SQRT6 = 1.0 / math.sqrt(6.0)
#: points per chunk (the (N, 6, 3) work arrays of a chunk stay within a few tens of MB)
CHUNK = 65_536
#: sign quadruple of each root, in the scalar solver's order: (x, y, z), (−x, −y, z),
#: (−x, y, −z), (x, −y, −z)
_SIGNS = np.array([[1, 1, 1], [-1, -1, 1], [-1, 1, -1], [1, -1, -1]], dtype=float)


@dataclass(frozen=True, eq=False)
class EquilibriumBatch:
    """
    Every equilibrium of N points (a, b, c), principal axes (see :class:`EquilibriumSet`).

    Point i has ``n_roots[i]`` ≤ 6 roots θ of f (``theta[i, :n_roots[i]]``, NaN after), in the
    scalar solver's order; each gives the sign quadruple of attitudes 4k … 4k+3.  ``y``, ``z``
    (N, 6, 3) are the orbital Y and Z axes of the quadruple's first member (NaN padded);
    ``root_degenerate`` and ``residual`` (N, 6) as in the scalar solver.
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    n_roots: np.ndarray
    theta: np.ndarray
    root_degenerate: np.ndarray
    y: np.ndarray
    z: np.ndarray
    residual: np.ndarray

    @property
    def count(self) -> np.ndarray:
        """Count of equilibria of each point, (N,): 0, 8, 16, 24 (4·k at folds)."""
        return 4 * self.n_roots

    def __len__(self) -> int:
        return int(self.n_roots.shape[0])

    def dcm(self) -> np.ndarray:
        """
        (N, 24, 3, 3).

        Rows X, Y, Z of every equilibrium (v_orbital = dcm · v_principal), member 4k + m the sign
        pattern m of root k; NaN beyond ``count``. Memory: 1.7 kB a point.
        """
        x = np.cross(self.y, self.z)
        base = np.stack((x, self.y, self.z), axis=2)  # (N, 6, 3, 3)
        out = base[:, :, None, :, :] * _SIGNS[None, None, :, :, None]  # (N, 6, 4, 3, 3)
        result: np.ndarray = out.reshape(len(self), 24, 3, 3)
        return result

    @property
    def degenerate(self) -> np.ndarray:
        """(N, 24): the root's degenerate flag repeated over its quadruple (False beyond count)."""
        return np.repeat(self.root_degenerate, 4, axis=1)

    def point(self, i: int) -> EquilibriumSet:
        """Point i as the scalar solver's :class:`EquilibriumSet`."""
        k = int(self.n_roots[i])
        dcm = self.dcm()[i:i + 1].reshape(24, 3, 3)[: 4 * k] if k else np.empty((0, 3, 3))
        return EquilibriumSet(
            float(self.a[i]),
            float(self.b[i]),
            float(self.c[i]),
            dcm,
            np.repeat(self.root_degenerate[i, :k], 4),
            np.repeat(self.residual[i, :k], 4),
            quadruples=True,
        )


def solve_batch(
    a: ArrayLike,
    b: ArrayLike,
    c: ArrayLike,
    chunk: int = CHUNK,
    progress: Callable[[int, int], None] | None = None,
) -> EquilibriumBatch:
    """
    Every real equilibrium for arrays (broadcast together, flattened) of (a, b, c).

    The vectorized ``solve`` (module docstring). Non-finite entries raise ``ValueError``.
    ``progress(done, total)`` is called after each chunk.  Batches of ``kernels.MIN_POINTS`` or
    more run the compiled scalar solver when numba is there and loaded (``kernels.for_batch``):
    then point i equals ``solve()`` bit for bit (else numpy, equal to it to rounding).
    """
    a, b, c = (
        np.ascontiguousarray(v, dtype=float).ravel()
        for v in np.broadcast_arrays(
            np.asarray(a, dtype=float), np.asarray(b, dtype=float), np.asarray(c, dtype=float)
        )
    )
    if not (np.isfinite(a).all() and np.isfinite(b).all() and np.isfinite(c).all()):
        raise ValueError('a, b, c must be finite')
    n = a.size
    n_roots = np.zeros(n, dtype=np.int64)
    theta = np.full((n, 6), np.nan)
    degenerate = np.zeros((n, 6), dtype=bool)
    y = np.full((n, 6, 3), np.nan)
    z = np.full((n, 6, 3), np.nan)
    residual = np.full((n, 6), np.nan)
    compiled = kernels.for_batch('solve', n)
    for start in range(0, n, chunk):
        sl = slice(start, min(start + chunk, n))
        if compiled is not None:
            _solve_compiled(
                compiled.solve_points,
                a[sl],
                b[sl],
                c[sl],
                n_roots[sl],
                theta[sl],
                degenerate[sl],
                y[sl],
                z[sl],
                residual[sl],
            )
        else:
            roots = _roots_chunk(a[sl], b[sl], c[sl])
            n_roots[sl], theta[sl], degenerate[sl] = roots.n, roots.theta, roots.degenerate
            y[sl], z[sl], residual[sl] = _attitudes(
                a[sl], b[sl], c[sl], roots.rho, roots.theta, roots.n
            )
        if progress is not None:
            progress(sl.stop, n)
    return EquilibriumBatch(a, b, c, n_roots, theta, degenerate, y, z, residual)


def _solve_compiled(
    kernel: Any,
    a: np.ndarray,
    b: np.ndarray,
    c: np.ndarray,
    n_roots: np.ndarray,
    theta: np.ndarray,
    degenerate: np.ndarray,
    y: np.ndarray,
    z: np.ndarray,
    residual: np.ndarray,
) -> None:
    """
    Run the compiled scalar solver per point into the given rows.

    The solver is ``kernels._solve_nb`` (``solve()`` bit for bit); the points it hands back
    (the companion-eigenvalue path of tiny ρ) are solved here by the scalar solver itself.
    """
    fallback = np.empty(a.size, dtype=np.uint8)
    kernel(a, b, c, n_roots, theta, degenerate, y, z, residual, fallback)
    for i in np.flatnonzero(fallback).tolist():
        poly = TrigPolynomial.from_abc(float(a[i]), float(b[i]), float(c[i]))
        thetas, degs = poly.real_roots()
        k = len(thetas)
        n_roots[i] = k
        if k:
            dcm, res = equilibria_at(float(a[i]), float(b[i]), float(c[i]), poly.rho, thetas)
            theta[i, :k], degenerate[i, :k], residual[i, :k] = thetas, degs, res[0::4]
            y[i, :k], z[i, :k] = dcm[0::4, 1], dcm[0::4, 2]


# --------------------------------------------------------------------------------------
# the steps of TrigPolynomial.real_roots, vectorized
# --------------------------------------------------------------------------------------


@dataclass
class _Roots:
    rho: np.ndarray
    n: np.ndarray
    theta: np.ndarray
    degenerate: np.ndarray


def _coefficients(
    a: np.ndarray, b: np.ndarray, c: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """TrigPolynomial.from_abc for arrays: (rho, F0, F3, Gr, Gi); ρ = −1: no circle."""
    with np.errstate(over='ignore', invalid='ignore'):
        rho2 = RHO2_ZERO - 2.0 * (a * a + b * b + c * c)
        rho = np.where(
            rho2 > RHO2_ROUNDING,
            np.sqrt(np.maximum(rho2, 0.0)),
            np.where(rho2 >= -RHO2_ROUNDING, 0.0, -1.0),
        )
        far = np.maximum(np.maximum(np.abs(a), np.abs(b)), np.abs(c)) > _FAR_BEYOND
        rho[far] = -1.0
        rho_pos = np.maximum(rho, 0.0)
        F1 = rho_pos * _SQRT_2_3
        Zr = _HALF_SQRT3 * (a * a - b * b)
        Zi = c * c - 0.5 * (a * a + b * b)
        F0 = 70.0 / 27.0 + 2.0 * a * b * c
        F3 = _F3_FACTOR * rho_pos**3
        Gr, Gi = F1 * Zr, F1 * Zi
    F0[far] = F3[far] = Gr[far] = Gi[far] = 0.0
    return rho, F0, F3, Gr, Gi


def _newton2(s: np.ndarray, p: np.ndarray, q: np.ndarray) -> np.ndarray:
    for _ in range(2):
        dg = (3.0 * s + 2.0 * p) * s + q
        ok = dg != 0
        s = np.where(ok, s - (((s + p) * s + q) * s + 1.0) / np.where(ok, dg, 1.0), s)
    return s


def _critical_points(F3: np.ndarray, Gr: np.ndarray, Gi: np.ndarray) -> np.ndarray:
    """TrigPolynomial.critical_points for arrays: (M, 6) sorted θ in [0, 2π), +inf padded."""
    m = F3.size
    alpha = 1.5 * F3
    beta = 0.5 * Gi + 0.5j * Gr
    roots = np.full((m, 3), np.inf + 0j)
    tiny = alpha <= 1e-300
    if tiny.any():  # f' = Gr sin θ + Gi cos θ: one root pair (none when β = 0)
        bt = beta[tiny]
        nz = bt != 0
        r = np.full(bt.shape, np.inf + 0j)
        r[nz] = -bt[nz] / np.conj(bt[nz])
        roots[tiny, 0] = r
    big = ~tiny
    if big.any():
        with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
            al = alpha[big]
            p, q = np.conj(beta[big]) / al, beta[big] / al
            P = q - p * p / 3.0
            Q = 2.0 * p * p * p / 27.0 - p * q / 3.0 + 1.0
            disc = np.sqrt(Q * Q / 4.0 + P * P * P / 27.0)
            w1, w2 = -Q / 2.0 + disc, -Q / 2.0 - disc
            w = np.where(np.abs(w2) > np.abs(w1), w2, w1)
            zero_w = w == 0
            C = np.where(zero_w, 1.0, w) ** (1.0 / 3.0)
            Ck = C[:, None] * _OMEGA[None, :]
            u = np.where(zero_w[:, None], 0j, Ck - P[:, None] / (3.0 * Ck))
            pp, qq = p[:, None], q[:, None]
            s = _newton2(u - pp / 3.0, pp, qq)
            scale = 1.0 + np.abs(p) + np.abs(q)
            bad = (
                np.abs(((s + pp) * s + qq) * s + 1.0)
                > 1e-10 * scale[:, None] * np.maximum(1.0, np.abs(s)) ** 3
            ).any(axis=1)
        if bad.any():  # the balanced companion eigenvalues, polished the same way
            comp = np.zeros((int(bad.sum()), 3, 3), dtype=complex)
            comp[:, 0, 0], comp[:, 0, 1], comp[:, 0, 2] = -p[bad], -q[bad], -1.0
            comp[:, 1, 0] = comp[:, 2, 1] = 1.0
            s[bad] = _newton2(np.linalg.eigvals(comp), p[bad][:, None], q[bad][:, None])
        roots[big] = s
    on_circle = np.abs(np.abs(roots) - 1.0) <= 1e-3
    t = np.where(on_circle, 0.5 * np.angle(roots), 0.0)
    pts = np.concatenate(
        (
            np.where(on_circle, np.mod(t, _TWO_PI), np.inf),
            np.where(on_circle, np.mod(t + math.pi, _TWO_PI), np.inf),
        ),
        axis=1,
    )
    pts.sort(axis=1)
    return pts


def _f(
    F0: np.ndarray, F3: np.ndarray, Gr: np.ndarray, Gi: np.ndarray, t: np.ndarray
) -> np.ndarray:
    st = np.sin(t)
    result: np.ndarray = F0 + F3 * st * (3.0 - 4.0 * st * st) - Gr * np.cos(t) + Gi * st
    return result


def _roots_chunk(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> _Roots:
    n_pts = a.size
    rho, F0, F3, Gr, Gi = _coefficients(a, b, c)
    n = np.zeros(n_pts, dtype=np.int64)
    theta = np.full((n_pts, 6), np.nan)
    degenerate = np.zeros((n_pts, 6), dtype=bool)
    hyp = np.hypot(Gr, Gi)
    tol = FOLD_TOL * np.maximum(np.abs(F0) + F3 + hyp, 1e-300)
    point = rho == 0.0  # the circle is a point: a root at θ = 0 iff f vanishes there
    if point.any():
        has = np.array([point_has_root(v) for v in F0[point].tolist()], dtype=bool)
        idx = np.flatnonzero(point)[has]
        n[idx], theta[idx, 0], degenerate[idx, 0] = 1, 0.0, True
    live = np.flatnonzero((rho > 0.0) & ~(np.abs(F0) > F3 + hyp + tol))
    if live.size == 0:
        return _Roots(rho, n, theta, degenerate)
    F0l, F3l, Grl, Gil, tl = F0[live], F3[live], Gr[live], Gi[live], tol[live]
    crit = _critical_points(F3l, Grl, Gil)  # (M, 6), +inf padded
    m = np.isfinite(crit).sum(axis=1)  # 0, 2, 4 or 6
    cv = _f(
        F0l[:, None],
        F3l[:, None],
        Grl[:, None],
        Gil[:, None],
        np.where(np.isfinite(crit), crit, 0.0),
    )
    sign = np.where(np.abs(cv) <= tl[:, None], 0, np.where(cv > 0.0, 1, -1))
    k = np.arange(6)[None, :]
    valid = k < m[:, None]
    sign = np.where(valid, sign, 9)  # padding: never a root, never a sign change
    rows = np.arange(live.size)[:, None]
    nxt = np.where(k + 1 < m[:, None], k + 1, 0)
    prev_zero = np.concatenate((np.zeros((live.size, 1), bool), sign[:, :-1] == 0), axis=1)
    dcrit = np.concatenate(
        (np.full((live.size, 1), np.inf), np.diff(np.where(valid, crit, 0.0), axis=1)), axis=1
    )
    merged = valid & (sign == 0) & ~(prev_zero & (dcrit < 1e-6))
    s_next = sign[rows, nxt]
    bracket = valid & (sign != 0) & (sign * s_next < 0) & (s_next != 9)
    is_root = merged | bracket
    # a zero run that wraps around 2π was reported twice: drop the first root of the row
    last = np.maximum(m - 1, 0)
    wrap = (
        (m > 1)
        & (sign[:, 0] == 0)
        & (sign[rows[:, 0], last] == 0)
        & (crit[:, 0] + _TWO_PI - crit[rows[:, 0], last] < 1e-6)
    )
    first_root = np.argmax(is_root, axis=1)
    is_root[wrap & is_root.any(axis=1), first_root[wrap & is_root.any(axis=1)]] = False
    root_theta = np.where(merged, crit, np.nan)
    if bracket.any():
        r, kk = np.nonzero(bracket & is_root)
        lo = crit[r, kk]
        j = nxt[r, kk]
        hi = np.where(j > kk, crit[r, j], crit[r, j] + _TWO_PI)
        root_theta[r, kk] = np.mod(
            _halley(lo, hi, cv[r, kk], F0l[r], F3l[r], Grl[r], Gil[r]), _TWO_PI
        )
    # compact each row's roots to the front, in the scalar solver's order (k ascending)
    order = np.argsort(~is_root, axis=1, kind='stable')
    count = is_root.sum(axis=1)
    th = np.take_along_axis(root_theta, order, axis=1)
    dg = np.take_along_axis(merged & is_root, order, axis=1)
    keep = k < count[:, None]
    theta[live] = np.where(keep, th, np.nan)
    degenerate[live] = dg & keep
    n[live] = count
    return _Roots(rho, n, theta, degenerate)


def _halley(
    lo: np.ndarray,
    hi: np.ndarray,
    f_lo: np.ndarray,
    F0: np.ndarray,
    F3: np.ndarray,
    Gr: np.ndarray,
    Gi: np.ndarray,
) -> np.ndarray:
    """
    TrigPolynomial._bracketed_root on arrays of brackets.

    Halley's method kept inside each bracket (bisection when a step leaves it), the same start,
    steps and stopping rules.
    """
    lo, hi = lo.copy(), hi.copy()
    increasing = f_lo < 0.0
    r = f_lo / (f_lo - _f(F0, F3, Gr, Gi, hi))
    t = lo + (hi - lo) * (0.5 - np.sin(np.arcsin(np.clip(1.0 - 2.0 * r, -1.0, 1.0)) / 3.0))
    eps = 4e-16 * np.maximum(1.0, np.abs(hi))
    out: np.ndarray = t.copy()
    act = np.arange(t.size)
    for _ in range(100):
        if act.size == 0:
            break
        ta, F0a, F3a, Gra, Gia = t[act], F0[act], F3[act], Gr[act], Gi[act]
        st, ct = np.sin(ta), np.cos(ta)
        s3 = st * (3.0 - 4.0 * st * st)
        g = Gra * ct - Gia * st
        v = F0a + F3a * s3 - g
        exact = v == 0.0
        below = (v < 0.0) == increasing[act]
        lo[act] = np.where(below, ta, lo[act])
        hi[act] = np.where(below, hi[act], ta)
        d1 = 3.0 * F3a * ct * (4.0 * ct * ct - 3.0) + Gra * st + Gia * ct
        den = 2.0 * d1 * d1 - v * (g - 9.0 * F3a * s3)
        with np.errstate(divide='ignore', invalid='ignore'):
            step = np.where(den != 0.0, 2.0 * v * d1 / np.where(den != 0.0, den, 1.0), np.inf)
        conv = ~exact & (np.abs(step) <= eps[act])
        t_new = ta - step
        la, ha = lo[act], hi[act]
        outside = ~((la < t_new) & (t_new < ha))
        t_new = np.where(outside, 0.5 * (la + ha), t_new)
        tiny = ~exact & ~conv & outside & (ha - la <= eps[act])
        out[act[exact]] = ta[exact]
        out[act[conv]] = (ta - step)[conv]
        out[act[tiny]] = t_new[tiny]
        going = ~(exact | conv | tiny)
        t[act] = t_new
        act = act[going]
    out[act] = t[act]
    return out


def _attitudes(
    a: np.ndarray, b: np.ndarray, c: np.ndarray, rho: np.ndarray, theta: np.ndarray, n: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    spectral.equilibria_at for (N, 6) roots.

    y, z of each root's first quadruple member (the adjugate null vectors) and the residual of
    (2.1) and orthonormality.
    """
    y = np.full(theta.shape + (3,), np.nan)
    z = np.full(theta.shape + (3,), np.nan)
    res = np.full(theta.shape, np.nan)
    r, k = np.nonzero(np.arange(6)[None, :] < n[:, None])
    if r.size == 0:
        return y, z, res
    t = theta[r, k]
    ar, br, cr, rr = a[r], b[r], c[r], rho[r]
    cu, sw = rr * np.cos(t) * _INV_SQRT2, rr * np.sin(t) * _INV_SQRT6
    d1, d2, d3 = D_CENTRE + cu + sw, D_CENTRE - cu + sw, D_CENTRE - 2.0 * sw
    yv = _null_vector(d1 - 1.0, d2 - 1.0, d3 - 1.0, ar, br, cr)
    zv = _null_vector(d1 + 3.0, d2 + 3.0, d3 + 3.0, ar, br, cr)
    y1, y2, y3 = yv
    z1, z2, z3 = zv
    x1, x2, x3 = y2 * z3 - y3 * z2, y3 * z1 - y1 * z3, y1 * z2 - y2 * z1
    res[r, k] = np.max(
        np.abs(
            np.stack(
                (
                    y2 * y3 - 3.0 * z2 * z3 - ar,
                    y3 * y1 - 3.0 * z3 * z1 - br,
                    y1 * y2 - 3.0 * z1 * z2 - cr,
                    x1 * x1 + x2 * x2 + x3 * x3 - 1.0,
                    y1 * y1 + y2 * y2 + y3 * y3 - 1.0,
                    z1 * z1 + z2 * z2 + z3 * z3 - 1.0,
                    x1 * y1 + x2 * y2 + x3 * y3,
                    x1 * z1 + x2 * z2 + x3 * z3,
                    y1 * z1 + y2 * z2 + y3 * z3,
                )
            )
        ),
        axis=0,
    )
    y[r, k] = np.stack(yv, axis=1)
    z[r, k] = np.stack(zv, axis=1)
    return y, z, res


def _null_vector(
    m11: np.ndarray, m22: np.ndarray, m33: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """spectral._null_vector on arrays: the adjugate column with the largest diagonal entry."""
    A11, A22, A33 = m22 * m33 - a * a, m11 * m33 - b * b, m11 * m22 - c * c
    first = (A11 >= A22) & (A11 >= A33)
    second = ~first & (A22 >= A33)
    c1 = np.where(first, A11, np.where(second, a * b - c * m33, c * a - b * m22))
    c2 = np.where(first, a * b - c * m33, np.where(second, A22, c * b - a * m11))
    c3 = np.where(first, c * a - b * m22, np.where(second, c * b - a * m11, A33))
    norm = np.sqrt(c1 * c1 + c2 * c2 + c3 * c3)
    return c1 / norm, c2 / norm, c3 / norm
