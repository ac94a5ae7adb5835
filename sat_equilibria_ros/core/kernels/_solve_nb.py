# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The numba port of the scalar spectral solver (``solve/spectral.py``), one point per iteration.

Operation for operation: the same floating-point operations in the same order, CPython's
complex arithmetic written out (``_Py_c_prod``, ``_Py_c_quot``, ``_Py_c_pow``,
``cmath.sqrt``), libm's sin/cos/asin/atan2/hypot/pow, Python's float ``%`` — so that a point's
roots, attitudes and residuals equal ``solve(a, b, c)``'s bit for bit (``test_kernels.py``
checks it).  No fastmath: contraction into FMA or reassociation would break that.

A point whose scalar solve leaves the Cardano path (the balanced companion eigenvalues, tiny
ρ), meets a non-finite or subnormal intermediate, or needs more than 6 roots is flagged
(``fallback[i] = 1``); the caller solves those with the Python scalar solver.  Import through
``kernels.load("solve")``.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ..solve.spectral import (
    _F3_FACTOR,
    _FAR_BEYOND,
    _HALF_SQRT3,
    _INV_SQRT2,
    _INV_SQRT6,
    _SQRT_2_3,
    _TWO_PI,
    D_CENTRE,
    FOLD_TOL,
    RHO2_ROUNDING,
    RHO2_ZERO,
)

#: the core modules whose code or constants are compiled here (``kernels._fresh`` keys the
#: cache on them)
DEPENDS = ('solve.spectral',)

_DBL_MIN = 2.2250738585072014e-308
_jit = nb.njit(cache=True, nogil=True, error_model='numpy')
_inline = nb.njit(cache=True, nogil=True, error_model='numpy', inline='always')
_W1R, _W1I = -0.5, math.sqrt(3.0) / 2.0  # _CUBE_ROOTS_OF_UNITY[1]; [2] is its conjugate


@_inline
def _prod(ar, ai, br, bi):  # pragma: no cover - compiled
    return ar * br - ai * bi, ar * bi + ai * br


@_inline
def _quot(ar, ai, br, bi):  # pragma: no cover - compiled
    """
    Divide two complex numbers as CPython's _Py_c_quot does.

    The caller never divides by zero: the scalar code would raise.
    """
    abr = -br if br < 0 else br
    abi = -bi if bi < 0 else bi
    if abr >= abi:
        ratio = bi / br
        denom = br + bi * ratio
        return (ar + ai * ratio) / denom, (ai - ar * ratio) / denom
    if abi >= abr:
        ratio = br / bi
        denom = br * ratio + bi
        return (ar * ratio + ai) / denom, (ai * ratio - ar) / denom
    return math.nan, math.nan


@_inline
def _fmod_py(x, m):  # pragma: no cover - compiled
    """Python's float x % m for m > 0."""
    r = np.fmod(x, m)  # exact in any implementation
    if r != 0.0:
        if r < 0.0:
            r += m
    else:
        r = math.copysign(0.0, m)
    return r


@_inline
def _f(F0, F3, Gr, Gi, t):  # pragma: no cover - compiled
    st = math.sin(t)
    return F0 + F3 * st * (3.0 - 4.0 * st * st) - Gr * math.cos(t) + Gi * st


@_jit
def _bracketed_root(F0, F3, Gr, Gi, lo, hi, f_lo):  # pragma: no cover - compiled
    increasing = f_lo < 0.0
    r = f_lo / (f_lo - _f(F0, F3, Gr, Gi, hi))
    x = 1.0 - 2.0 * r
    x = x if x > -1.0 else -1.0  # max(-1.0, x)
    x = x if x < 1.0 else 1.0  # min(1.0, x)
    t = lo + (hi - lo) * (0.5 - math.sin(math.asin(x) / 3.0))
    ah = abs(hi)
    eps = 4e-16 * (ah if ah > 1.0 else 1.0)
    for _ in range(100):
        st, ct = math.sin(t), math.cos(t)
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


@_jit
def _critical_points(F3, Gr, Gi, pts):  # pragma: no cover - compiled
    """TrigPolynomial.critical_points into pts (sorted); returns their number, −1 to fall back."""
    alpha = 1.5 * F3
    br, bi = 0.5 * Gi, 0.5 * Gr
    rr = np.empty(3)
    ri = np.empty(3)
    nr = 0
    if alpha <= 1e-300:
        if br != 0.0 or bi != 0.0:
            rr[0], ri[0] = _quot(-br, -bi, br, -bi)
            nr = 1
    else:
        pr, pi = _quot(br, -bi, alpha, 0.0)
        qr, qi = _quot(br, bi, alpha, 0.0)
        # P = q − p p / 3
        t1r, t1i = _prod(pr, pi, pr, pi)
        t1r, t1i = _quot(t1r, t1i, 3.0, 0.0)
        Pr, Pi = qr - t1r, qi - t1i
        # Q = 2 p p p / 27 − p q / 3 + 1
        ur, ui = _prod(2.0, 0.0, pr, pi)
        ur, ui = _prod(ur, ui, pr, pi)
        ur, ui = _prod(ur, ui, pr, pi)
        ur, ui = _quot(ur, ui, 27.0, 0.0)
        vr, vi = _prod(pr, pi, qr, qi)
        vr, vi = _quot(vr, vi, 3.0, 0.0)
        Qr, Qi = (ur - vr) + 1.0, (ui - vi) + 0.0
        # disc = cmath.sqrt(Q Q / 4 + P P P / 27)
        ar_, ai_ = _prod(Qr, Qi, Qr, Qi)
        ar_, ai_ = _quot(ar_, ai_, 4.0, 0.0)
        cr, ci = _prod(Pr, Pi, Pr, Pi)
        cr, ci = _prod(cr, ci, Pr, Pi)
        cr, ci = _quot(cr, ci, 27.0, 0.0)
        zr, zi = ar_ + cr, ai_ + ci
        if not (math.isfinite(zr) and math.isfinite(zi)):
            return -1
        if zr == 0.0 and zi == 0.0:
            dr, di = 0.0, zi
        else:
            ax, ay = abs(zr), abs(zi)
            if ax < _DBL_MIN and ay < _DBL_MIN:
                return -1
            ax /= 8.0
            s = 2.0 * math.sqrt(ax + math.hypot(ax, ay / 8.0))
            d = ay / (2.0 * s)
            if zr >= 0.0:
                dr, di = s, math.copysign(d, zi)
            else:
                dr, di = d, math.copysign(s, zi)
        hr, hi_ = _quot(-Qr, -Qi, 2.0, 0.0)
        wr, wi = hr + dr, hi_ + di
        w2r, w2i = hr - dr, hi_ - di
        if math.hypot(w2r, w2i) > math.hypot(wr, wi):
            wr, wi = w2r, w2i
        scale = 1.0 + math.hypot(pr, pi) + math.hypot(qr, qi)
        p3r, p3i = _quot(pr, pi, 3.0, 0.0)
        zero_w = wr == 0.0 and wi == 0.0
        Cr, Ci = 0.0, 0.0
        if not zero_w:  # C = w ** (1/3): CPython's _Py_c_pow
            ln = math.pow(math.hypot(wr, wi), 1.0 / 3.0)
            ph = math.atan2(wi, wr) * (1.0 / 3.0)
            Cr, Ci = ln * math.cos(ph), ln * math.sin(ph)
        for k in range(3):
            if zero_w:
                uir, uii = 0.0, 0.0
            else:
                if k == 0:
                    kr, ki = 1.0, 0.0
                elif k == 1:
                    kr, ki = _W1R, _W1I
                else:
                    kr, ki = _W1R, -_W1I
                ckr, cki = _prod(Cr, Ci, kr, ki)
                er, ei = _prod(3.0, 0.0, Cr, Ci)
                er, ei = _prod(er, ei, kr, ki)
                fr, fi = _quot(Pr, Pi, er, ei)
                uir, uii = ckr - fr, cki - fi
            sr, si = uir - p3r, uii - p3i
            for _ in range(2):  # _newton_cubic
                gr, gi = _prod(3.0, 0.0, sr, si)
                hr2, hi2 = _prod(2.0, 0.0, pr, pi)
                gr, gi = _prod(gr + hr2, gi + hi2, sr, si)
                dgr, dgi = gr + qr, gi + qi
                if dgr == 0.0 and dgi == 0.0:
                    break
                nr_, ni_ = _prod(sr + pr, si + pi, sr, si)
                nr_, ni_ = _prod(nr_ + qr, ni_ + qi, sr, si)
                nr_, ni_ = nr_ + 1.0, ni_ + 0.0
                xr, xi = _quot(nr_, ni_, dgr, dgi)
                sr, si = sr - xr, si - xi
            nr_, ni_ = _prod(sr + pr, si + pi, sr, si)
            nr_, ni_ = _prod(nr_ + qr, ni_ + qi, sr, si)
            nr_, ni_ = nr_ + 1.0, ni_ + 0.0
            ab = math.hypot(sr, si)
            if not math.hypot(nr_, ni_) <= 1e-10 * scale * math.pow(ab if ab > 1.0 else 1.0, 3.0):
                return -1  # Cardano fails its check (or NaN): the scalar solver takes eigenvalues
            rr[k], ri[k] = sr, si
        nr = 3
    m = 0
    for k in range(nr):
        if abs(math.hypot(rr[k], ri[k]) - 1.0) > 1e-3:
            continue
        t = 0.5 * math.atan2(ri[k], rr[k])
        pts[m] = _fmod_py(t, _TWO_PI)
        pts[m + 1] = _fmod_py(t + math.pi, _TWO_PI)
        m += 2
    for i in range(1, m):  # insertion sort (m ≤ 6)
        v = pts[i]
        j = i - 1
        while j >= 0 and pts[j] > v:
            pts[j + 1] = pts[j]
            j -= 1
        pts[j + 1] = v
    return m


@_inline
def _null_vector(m11, m22, m33, a, b, c):  # pragma: no cover - compiled
    A11, A22, A33 = m22 * m33 - a * a, m11 * m33 - b * b, m11 * m22 - c * c
    if A11 >= A22 and A11 >= A33:
        c0, c1, c2 = A11, a * b - c * m33, c * a - b * m22
    elif A22 >= A33:
        c0, c1, c2 = a * b - c * m33, A22, c * b - a * m11
    else:
        c0, c1, c2 = c * a - b * m22, c * b - a * m11, A33
    n = math.sqrt(c0 * c0 + c1 * c1 + c2 * c2)
    return c0 / n, c1 / n, c2 / n


@_jit
def solve_points(
    a, b, c, n_roots, theta, degenerate, y, z, residual, fallback
):  # pragma: no cover
    """
    Per point i.

    n_roots[i], theta[i, :k], degenerate[i, :k], y/z[i, :k] (the first member of each sign
    quadruple), residual[i, :k] as ``solve_spectral``; fallback[i] = 1 where the caller must run
    the scalar solver. Rows are fully written (NaN / False padding).
    """
    crit = np.empty(6)
    fc = np.empty(6)
    sign = np.empty(6, dtype=np.int64)
    roots = np.empty(8)
    degs = np.empty(8, dtype=np.bool_)
    for i in range(a.size):
        ai, bi, ci = a[i], b[i], c[i]
        n_roots[i] = 0
        fallback[i] = 0
        for k in range(6):
            theta[i, k] = math.nan
            degenerate[i, k] = False
            residual[i, k] = math.nan
            for j in range(3):
                y[i, k, j] = math.nan
                z[i, k, j] = math.nan
        if not (math.isfinite(ai) and math.isfinite(bi) and math.isfinite(ci)):
            fallback[i] = 1
            continue
        # TrigPolynomial.from_abc
        mx = abs(ai)
        if abs(bi) > mx:
            mx = abs(bi)
        if abs(ci) > mx:
            mx = abs(ci)
        if mx > _FAR_BEYOND:
            continue
        rho2 = RHO2_ZERO - 2.0 * (ai * ai + bi * bi + ci * ci)
        if rho2 > RHO2_ROUNDING:
            rho = math.sqrt(rho2)
        elif rho2 >= -RHO2_ROUNDING:
            rho = 0.0
        else:
            continue  # ρ = −1: beyond the bound, nothing
        Zr = _HALF_SQRT3 * (ai * ai - bi * bi)
        Zi = ci * ci - 0.5 * (ai * ai + bi * bi)
        F1 = rho * _SQRT_2_3
        F0 = 70.0 / 27.0 + 2.0 * ai * bi * ci
        F3 = _F3_FACTOR * math.pow(rho, 3.0)
        Gr, Gi = F1 * Zr, F1 * Zi
        hyp = math.hypot(Gr, Gi)
        scale = abs(F0) + F3 + hyp
        tol = FOLD_TOL * (scale if scale > 1e-300 else 1e-300)
        nroot = 0
        if rho == 0.0:
            af = abs(F0)
            if af <= FOLD_TOL * (af if af > 1.0 else 1.0):  # point_has_root
                roots[0] = 0.0
                degs[0] = True
                nroot = 1
        elif abs(F0) > F3 + hyp + tol:
            continue
        else:
            n = _critical_points(F3, Gr, Gi, crit)
            if n < 0:
                fallback[i] = 1
                continue
            for k in range(n):
                fc[k] = _f(F0, F3, Gr, Gi, crit[k])
                v = fc[k]
                sign[k] = 0 if abs(v) <= tol else (1 if v > 0 else -1)
            for k in range(n):
                if sign[k] == 0:
                    if not (k > 0 and sign[k - 1] == 0 and crit[k] - crit[k - 1] < 1e-6):
                        roots[nroot] = crit[k]
                        degs[nroot] = True
                        nroot += 1
                    continue
                j = (k + 1) % n
                if sign[k] * sign[j] < 0:
                    lo = crit[k]
                    hi = crit[j] if j > k else crit[j] + _TWO_PI
                    roots[nroot] = _fmod_py(
                        _bracketed_root(F0, F3, Gr, Gi, lo, hi, fc[k]), _TWO_PI
                    )
                    degs[nroot] = False
                    nroot += 1
            first = 0
            if (
                n > 1
                and sign[0] == 0
                and sign[n - 1] == 0
                and crit[0] + _TWO_PI - crit[n - 1] < 1e-6
            ):
                first = 1  # roots.pop(0)
            if first:
                for k in range(1, nroot):
                    roots[k - 1] = roots[k]
                    degs[k - 1] = degs[k]
                nroot -= 1
        if nroot > 6:
            fallback[i] = 1
            continue
        # equilibria_at
        for k in range(nroot):
            t = roots[k]
            cu, sw = rho * math.cos(t) * _INV_SQRT2, rho * math.sin(t) * _INV_SQRT6
            d1, d2, d3 = D_CENTRE + cu + sw, D_CENTRE - cu + sw, D_CENTRE - 2.0 * sw
            y1, y2, y3 = _null_vector(d1 - 1.0, d2 - 1.0, d3 - 1.0, ai, bi, ci)
            z1, z2, z3 = _null_vector(d1 + 3.0, d2 + 3.0, d3 + 3.0, ai, bi, ci)
            x1, x2, x3 = y2 * z3 - y3 * z2, y3 * z1 - y1 * z3, y1 * z2 - y2 * z1
            r = abs(
                y2 * y3 - 3.0 * z2 * z3 - ai
            )  # Python's max(): the first largest, NaN kept first
            for v in (
                abs(y3 * y1 - 3.0 * z3 * z1 - bi),
                abs(y1 * y2 - 3.0 * z1 * z2 - ci),
                abs(x1 * x1 + x2 * x2 + x3 * x3 - 1.0),
                abs(y1 * y1 + y2 * y2 + y3 * y3 - 1.0),
                abs(z1 * z1 + z2 * z2 + z3 * z3 - 1.0),
                abs(x1 * y1 + x2 * y2 + x3 * y3),
                abs(x1 * z1 + x2 * z2 + x3 * z3),
                abs(y1 * z1 + y2 * z2 + y3 * z3),
            ):
                if v > r:
                    r = v
            theta[i, k] = t
            degenerate[i, k] = degs[k]
            residual[i, k] = r
            y[i, k, 0], y[i, k, 1], y[i, k, 2] = y1, y2, y3
            z[i, k, 0], z[i, k, 1], z[i, k, 2] = z1, z2, z3
        n_roots[i] = nroot


def warm() -> None:
    """Run the kernel once (compiles, or loads the cache)."""
    x = np.array([0.1, 0.0, 2.5, 0.3])
    n = x.size
    solve_points(
        x,
        x * 0.5,
        -x,
        np.empty(n, dtype=np.int64),
        np.empty((n, 6)),
        np.empty((n, 6), dtype=np.bool_),
        np.empty((n, 6, 3)),
        np.empty((n, 6, 3)),
        np.empty((n, 6)),
        np.empty(n, dtype=np.uint8),
    )
