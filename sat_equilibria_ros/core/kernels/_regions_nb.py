# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
numba kernel of ``regions._count_fast`` (import through ``kernels.load()``, never directly).

One point per iteration, the same tests as the numpy fast path with the same thresholds
(``regions._CLEAR_CIRCLE``, ``_CLEAR_VALUE``): Cardano's roots of s³ + p s² + q s + 1 (one
complex cube root: cbrt, atan2, sin, cos), then, for a unit-circle root s = e^{2iθ}, sin θ and
cos θ by the half-angle formulas (no atan2/sin/cos per root; θ ∈ [0, π) ⇔ sin θ ≥ 0, and cos θ
is decreasing there: the roots are sorted by −cos θ).  A point the fast path is not sure of
is flagged; ``regions`` counts those with the exact numpy path (``_count_chunk``), so a count
never depends on which path ran.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ..regions import _CLEAR_CIRCLE, _CLEAR_VALUE
from ..solve.spectral import K1, K3

#: the core modules whose code or constants are compiled here (``kernels._fresh`` keys the
#: cache on them)
DEPENDS = ('regions', 'solve.spectral')

_SQ3H = math.sqrt(3.0) / 2.0
_OFF_LO, _OFF_HI = _CLEAR_CIRCLE

# no nnan/ninf: the non-finite tests must stay
_FLAGS = {'nsz', 'arcp', 'contract', 'afn'}


@nb.njit(cache=True, nogil=True, error_model='numpy', fastmath=_FLAGS)
def count_fast(a, b, c, count, exact):  # pragma: no cover - compiled
    """
    count[i] (4 × sign changes) for the points the fast path is sure of.

    exact[i] = 1 (and count[i] = 0) for the others. Returns the number flagged.
    """
    n_exact = 0
    hs = np.empty(3)
    ks = np.empty(3)
    for i in range(a.size):
        ai, bi, ci = a[i], b[i], c[i]
        count[i] = 0
        exact[i] = 0
        r2 = ai * ai + bi * bi + ci * ci
        rho2 = 26.0 / 3.0 - 2.0 * r2
        if abs(rho2) <= 1e-6:
            exact[i] = 1
            n_exact += 1
            continue
        if not rho2 > 0.0:
            continue
        F0 = 70.0 / 27.0 + 2.0 * ai * bi * ci
        rho = math.sqrt(rho2)
        F1 = rho * K1
        F3 = K3 * (rho * rho * rho)
        Gr = F1 * _SQ3H * (ai * ai - bi * bi)
        Gi = F1 * (ci * ci - 0.5 * (ai * ai + bi * bi))
        hyp = math.sqrt(Gr * Gr + Gi * Gi)
        if not abs(F0) <= F3 + hyp * (1 + 1e-12) + 1e-15:
            continue
        # q = β/α, p = q̄ (α = 1.5 F3, β = (Gi + i Gr)/2), in real arithmetic
        inv = 1.0 / (3.0 * F3)
        qr, qi = Gi * inv, Gr * inv
        pr, pi = qr, -qi
        p2r, p2i = pr * pr - pi * pi, 2.0 * pr * pi
        # P = q − p²/3;  Q = 2p³/27 − p q/3 + 1 (p q = |q|²)
        Pr, Pi = qr - p2r / 3.0, qi - p2i / 3.0
        p3r, p3i = p2r * pr - p2i * pi, p2r * pi + p2i * pr
        Qr, Qi = 2.0 * p3r / 27.0 - (qr * qr + qi * qi) / 3.0 + 1.0, 2.0 * p3i / 27.0
        # disc = √(Q²/4 + P³/27) (either root: both signs are tried)
        P2r, P2i = Pr * Pr - Pi * Pi, 2.0 * Pr * Pi
        P3r, P3i = P2r * Pr - P2i * Pi, P2r * Pi + P2i * Pr
        zr = (Qr * Qr - Qi * Qi) / 4.0 + P3r / 27.0
        zi = (2.0 * Qr * Qi) / 4.0 + P3i / 27.0
        zm = math.sqrt(zr * zr + zi * zi)
        dr = math.sqrt(0.5 * (zm + zr)) if zm + zr > 0.0 else 0.0
        di = math.sqrt(0.5 * (zm - zr)) if zm - zr > 0.0 else 0.0
        if zi < 0.0:
            di = -di
        w1r, w1i = -0.5 * Qr + dr, -0.5 * Qi + di
        w2r, w2i = -0.5 * Qr - dr, -0.5 * Qi - di
        m1, m2 = w1r * w1r + w1i * w1i, w2r * w2r + w2i * w2i
        if m1 >= m2:
            wr, wi, wm2 = w1r, w1i, m1
        else:
            wr, wi, wm2 = w2r, w2i, m2
        # C: a cube root of w;  D = (P/3)/C;  s_k = C ω^k − D ω^−k − p/3
        phi = math.atan2(wi, wr) / 3.0
        cm = np.cbrt(math.sqrt(wm2))
        Cr, Ci = cm * math.cos(phi), cm * math.sin(phi)
        ic = 1.0 / (3.0 * (Cr * Cr + Ci * Ci))
        Dr, Di = (Pr * Cr + Pi * Ci) * ic, (Pi * Cr - Pr * Ci) * ic
        unsure = False
        m = 0
        for k in range(3):
            if k == 0:
                ur, ui = 1.0, 0.0
            elif k == 1:
                ur, ui = -0.5, _SQ3H
            else:
                ur, ui = -0.5, -_SQ3H
            # C ω − D ω̄ − p/3
            sr = (Cr * ur - Ci * ui) - (Dr * ur + Di * ui) - pr / 3.0
            si = (Cr * ui + Ci * ur) - (Di * ur - Dr * ui) - pi / 3.0
            r = math.sqrt(sr * sr + si * si)
            off = abs(r - 1.0)
            if not math.isfinite(off):
                unsure = True
                break
            if off > _OFF_LO and off < _OFF_HI:
                unsure = True
                break
            if off < 1e-6:
                x, y = sr / r, si / r  # cos 2θ, sin 2θ
                if x >= 0.0:
                    ct = math.sqrt(0.5 * (1.0 + x))
                    st = abs(y) / (2.0 * ct)
                    if y < 0.0:
                        ct = -ct
                else:
                    st = math.sqrt(0.5 * (1.0 - x))
                    ct = y / (2.0 * st)
                hs[m] = F3 * st * (3.0 - 4.0 * st * st) - Gr * ct + Gi * st
                ks[m] = -ct
                m += 1
        if unsure or m == 0:
            exact[i] = 1
            n_exact += 1
            continue
        # sort the m ≤ 3 critical values by θ (key −cos θ)
        if m >= 2 and ks[1] < ks[0]:
            ks[0], ks[1] = ks[1], ks[0]
            hs[0], hs[1] = hs[1], hs[0]
        if m == 3:
            if ks[2] < ks[1]:
                ks[1], ks[2] = ks[2], ks[1]
                hs[1], hs[2] = hs[2], hs[1]
                if ks[1] < ks[0]:
                    ks[0], ks[1] = ks[1], ks[0]
                    hs[0], hs[1] = hs[1], hs[0]
        tol = _CLEAR_VALUE * (abs(F0) + F3 + hyp)
        # circular sequence F0 + h1..hm, F0 − h1..hm: its sign changes
        last = (F0 - hs[m - 1]) > 0.0
        changes = 0
        for j in range(2 * m):
            v = F0 + hs[j] if j < m else F0 - hs[j - m]
            if abs(v) <= tol:
                unsure = True
                break
            pos = v > 0.0
            if pos != last:
                changes += 1
            last = pos
        if unsure:
            exact[i] = 1
            n_exact += 1
            continue
        count[i] = 4 * changes
    return n_exact


def warm() -> None:
    """Run the kernel once (compiles, or loads the cache)."""
    x = np.array([0.1, 0.0, 2.5, 0.0])
    count_fast(x, x, x, np.empty(4, dtype=np.int64), np.empty(4, dtype=np.uint8))
