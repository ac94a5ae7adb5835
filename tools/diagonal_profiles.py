#!/usr/bin/env python3
# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Exact equilibrium counts on the diagonals b = ±c at fixed a (seed 000 §4).

They settle the region counts of docs/bifurcation_table.md that the grids cannot decide.

On b = ±c = t the trigonometric polynomial of solve/spectral.py has Z = e^{-iπ/6}(a² − t²),
so with φ = θ − π/6 it is even in φ:

    f(φ) = F0 + F3 cos 3φ − F1 ε cos φ,   ε = a² − t²,  F0 = 70/27 ± 2 a t²,
    ρ² = 26/3 − 2a² − 4t²,  F1 = ρ√(2/3),  F3 = ρ³ (2/3)^{3/2}/4,  k = F1 ε/(3 F3) = 2ε/ρ².

Its critical points are φ = 0, π (values v0, vπ = F0 ± F3 (1 − 3k)) and, for −1 < k < 3, the
mirror pairs ±φ1, π ± φ1 with values m∓ = F0 ∓ F3 (1 + k)^{3/2} (each twice), in circular
order v0, m−, m+, vπ, m+, m−.  The count is 4 × (number of sign changes).  Hence every change
of the count along the diagonal happens at a real root s = t² of one of the polynomials

    Q_axis(s) = 54 F0² − ρ² (ρ² − 6ε)²      (v0 or vπ = 0: the count changes by 8),
    Q_pair(s) = 54 F0² − (ρ² + 2ε)³         (m+ or m− = 0: a double fold, by 16),

(or where k = −1, 3: the pairs are born on the axis, no sign change), which are found exactly
(sympy, algebraic a); the count in each interval between consecutive roots is evaluated at
its midpoint with 50-digit arithmetic.  Run: .venv/bin/python tools/diagonal_profiles.py
"""

from __future__ import annotations

import sys

import mpmath as mp
import sympy as sp

mp.mp.dps = 50
S = sp.Symbol('s', nonnegative=True)


def _parts(a, s, sign):
    eps = a**2 - s
    rho2 = sp.Rational(26, 3) - 2 * a**2 - 4 * s
    F0 = sp.Rational(70, 27) + sign * 2 * a * s
    return eps, rho2, F0


def count_at(a, t, sign: int = 1) -> int:
    """Exact-model count at (a, t, sign·t), in 50-digit arithmetic."""
    a, t = mp.mpf(a), mp.mpf(t)
    s = t * t
    eps, rho2, F0 = (
        a * a - s,
        mp.mpf(26) / 3 - 2 * a * a - 4 * s,
        mp.mpf(70) / 27 + sign * 2 * a * s,
    )
    if rho2 <= 0:
        return 0
    rho = mp.sqrt(rho2)
    F3 = rho**3 * (mp.mpf(2) / 3) ** mp.mpf(1.5) / 4
    k = 2 * eps / rho2
    v0, vpi = F0 + F3 * (1 - 3 * k), F0 - F3 * (1 - 3 * k)
    if -1 < k < 3:
        m = F3 * (1 + k) ** mp.mpf(1.5)
        seq = [v0, F0 - m, F0 + m, vpi, F0 + m, F0 - m]
    else:
        seq = [v0, vpi]
    sg = [mp.sign(v) for v in seq]
    if 0 in sg:
        return -1  # on a fold: not a region point
    return 4 * sum(1 for i in range(len(sg)) if sg[i] * sg[(i + 1) % len(sg)] < 0)


def profile(a, sign: int = 1):
    """
    Return the count profile on b = sign·c = t for t ≥ 0 up to the existence bound.

    The intervals [(t_lo, t_hi, count), …], and the breakpoints with the polynomial
    (axis/pair/birth) that vanishes there.
    """
    a = sp.nsimplify(a) if not isinstance(a, sp.Basic) else a
    eps, rho2, F0 = _parts(a, S, sign)
    polys = {
        'axis': sp.expand(54 * F0**2 - rho2 * (rho2 - 6 * eps) ** 2),
        'pair': sp.expand(54 * F0**2 - (rho2 + 2 * eps) ** 3),
        'k=-1': sp.expand(rho2 + 2 * eps),
        'k=3': sp.expand(2 * eps - 3 * rho2),
    }
    smax = (sp.Rational(13, 3) - a**2) / 2
    brk = []
    for name, P in polys.items():
        P = sp.Poly(P, S)
        if P.is_zero:
            continue
        for r, mult in (
            sp.roots(P, filter=None, multiple=False).items() if False else _real_roots(P)
        ):
            if 0 < r < float(smax):
                brk.append((r, name, mult))
    ts = sorted(
        {mp.sqrt(mp.mpf(r)) for r, _, _ in brk} | {mp.mpf(0), mp.sqrt(mp.mpf(sp.N(smax, 60)))}
    )
    out = []
    for lo, hi in zip(ts[:-1], ts[1:]):
        out.append((lo, hi, count_at(sp.N(a, 60), (lo + hi) / 2, sign)))
    return out, sorted((float(mp.sqrt(mp.mpf(r))), n, m) for r, n, m in brk)


def _real_roots(P: sp.Poly):
    """Real roots (as 60-digit floats) with multiplicity, exact for polynomials in Q(√22)[s]."""
    out = []
    try:
        for r, m in sp.roots(P, multiple=False).items():
            rv = complex(sp.N(r, 60))
            if abs(rv.imag) < 1e-30:
                out.append((sp.N(sp.re(r), 60), m))
        if sum(m for _, m in sp.roots(P, multiple=False).items()) == P.degree():
            return out
    except Exception:  # pragma: no cover
        pass
    return [(sp.N(r, 60), 1) for r in sp.Poly(P).nroots(n=60) if abs(sp.im(r)) < 1e-40]


def merged(prof):
    """Join neighbouring intervals with the same count."""
    out = []
    for lo, hi, c in prof:
        if out and out[-1][2] == c:
            out[-1] = (out[-1][0], hi, c)
        else:
            out.append((lo, hi, c))
    return out


CASES = [
    ('−7/6', sp.Rational(-7, 6)),
    ('−1.1409', sp.Rational(-11409, 10000)),
    ('−(2+√22)/6', -(2 + sp.sqrt(22)) / 6),
    ('−1.0575', sp.Rational(-10575, 10000)),
    ('−1', sp.Integer(-1)),
    ('−0.9487', sp.Rational(-9487, 10000)),
    ('−35/39', sp.Rational(-35, 39)),
    ('−0.78', sp.Rational(-78, 100)),
    ('−2/3', sp.Rational(-2, 3)),
    ('−0.6', sp.Rational(-6, 10)),
    ('−1.2', sp.Rational(-6, 5)),
]


def main(argv=None) -> int:
    for label, a in CASES:
        for sign, name in ((1, 'b = c'), (-1, 'b = −c')):
            prof, brk = profile(a, sign)
            segs = merged(prof)
            txt = ' | '.join(
                f'{int(c) if c >= 0 else "fold"} on ({float(lo):.9f}, {float(hi):.9f})'
                for lo, hi, c in segs
            )
            print(f'a = {label:>11} {name}: t ≥ 0: {txt}')
            print(
                f'{"":>17} breakpoints: '
                + ', '.join(f'{t:.12f} ({n}{"" if m == 1 else f", mult {m}"})' for t, n, m in brk)
            )
    return 0


if __name__ == '__main__':
    sys.exit(main())
