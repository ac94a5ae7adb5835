#!/usr/bin/env python3
# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Tightest bounds on (a, b, c) for which equilibria exist (seed 000 (4.1)).

Writes docs/existence_bound.md.

Proofs (checked here symbolically and numerically).  S = y yᵀ − 3 z zᵀ with y ⊥ z unit
has off-diagonals (S23, S13, S12) = (a, b, c) (eq. 2.1), S² = y yᵀ + 9 z zᵀ, tr S = −2,
‖S‖_F² = 1 + 9 = 10.
(i)  a² + b² + c² = (‖S‖_F² − Σ dᵢ²)/2 ≤ (10 − (Σ dᵢ)²/3)/2 = 13/3, equality iff
     d = −2/3 (1, 1, 1); then det S = 0 reads 70/27 + 2abc = 0: attained on the curve
     a²+b²+c² = 13/3, abc = −35/27, e.g. (√7/3, √7/3, −5/3) (4 degenerate equilibria).
(ii) a² + b² = (S²)33 − d3² = y3² + 9 z3² − (y3² − 3 z3²)²; with p = y3², q = z3²,
     p, q ≥ 0, p + q ≤ 1 (x3² = 1 − p − q) the maximum is 4 at p = q = 1/2 (x3 = 0).
     Every attitude is an equilibrium for its own (a, b, c), so 4 is attained, e.g. at
     (±2, 0, 0).  The same with axes 1 and 2 gives b² + c² ≤ 4, a² + c² ≤ 4.
Run:  .venv/bin/python tools/existence_bound.py   (about 10 s)
"""

from __future__ import annotations

import math
from pathlib import Path
import sys

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sat_equilibria_ros.core.regions import classify_batch  # noqa: E402
from sat_equilibria_ros.core.solve import solve  # noqa: E402
from sat_equilibria_ros.core.solve.spectral import TrigPolynomial  # noqa: E402
from scipy.optimize import minimize  # noqa: E402
import sympy as sp  # noqa: E402


def symbolic_checks() -> dict:
    y = sp.Matrix(sp.symbols('y1:4'))
    z = sp.Matrix(sp.symbols('z1:4'))
    S = y * y.T - 3 * z * z.T
    a, b, c = S[1, 2], S[0, 2], S[0, 1]
    ortho = {'yy': y.dot(y) - 1, 'zz': z.dot(z) - 1, 'yz': y.dot(z)}
    G = sp.groebner(list(ortho.values()), *y, *z, order='grevlex')
    sphere = sp.expand(2 * (a**2 + b**2 + c**2) - (10 - sum(S[i, i] ** 2 for i in range(3))))
    pair = sp.expand(a**2 + b**2 - (y[2] ** 2 + 9 * z[2] ** 2 - (y[2] ** 2 - 3 * z[2] ** 2) ** 2))
    trace = sp.expand(S.trace() + 2)
    p, q = sp.symbols('p q', nonnegative=True)
    h = p + 9 * q - (p - 3 * q) ** 2
    # on the edge p + q = 1 (the maximum is there: ∂h/∂p + ... see doc) and inside
    crit_inside = sp.solve([sp.diff(h, p), sp.diff(h, q)], [p, q], dict=True)
    edge = sp.expand(h.subs(p, 1 - q))
    qstar = sp.solve(sp.diff(edge, q), q)
    return {
        '2(a²+b²+c²) = 10 − Σd² on y,z orthonormal': G.reduce(sphere)[1] == 0,
        'a²+b² = y3²+9z3²−(y3²−3z3²)²': G.reduce(pair)[1] == 0,
        'tr S = −2': G.reduce(trace)[1] == 0,
        'interior critical points of h(p,q)': crit_inside,
        'max on p+q=1 at q': qstar,
        'h there': [edge.subs(q, v) for v in qstar],
        'h at corners (0,0),(1,0),(0,1)': [
            h.subs({p: 0, q: 0}),
            h.subs({p: 1, q: 0}),
            h.subs({p: 0, q: 1}),
        ],
    }


def f_value(v):
    a, b, c, t = v
    return TrigPolynomial.from_abc(a, b, c).f(t)


def maximize_pair(i: int, j: int, starts: int = 30, seed: int = 0) -> tuple[float, np.ndarray]:
    """Max x_i² + x_j² subject to f(θ; a, b, c) = 0 (an equilibrium exists), SLSQP."""
    rng = np.random.default_rng(seed)
    best = (-1.0, None)
    for _ in range(starts):
        x0 = np.append(rng.uniform(-1.5, 1.5, 3), rng.uniform(0, 2 * np.pi))
        r = minimize(
            lambda v: -(v[i] ** 2 + v[j] ** 2),
            x0,
            method='SLSQP',
            constraints=[
                {'type': 'eq', 'fun': f_value},
                {'type': 'ineq', 'fun': lambda v: 13 / 3 - v[0] ** 2 - v[1] ** 2 - v[2] ** 2},
            ],
            options={'maxiter': 500, 'ftol': 1e-14},
        )
        if r.success and abs(f_value(r.x)) < 1e-10 and solve(*r.x[:3]).count > 0:
            val = r.x[i] ** 2 + r.x[j] ** 2
            if val > best[0]:
                best = (float(val), r.x[:3].copy())
    return best


def sampled_maxima(n: int = 2_000_000, seed: int = 1) -> dict:
    rng = np.random.default_rng(seed)
    P = rng.uniform(-2.1, 2.1, (n, 3))
    cnt = classify_batch(P[:, 0], P[:, 1], P[:, 2])
    E = P[cnt > 0]
    out = {'points': n, 'with equilibria': len(E), 'max a²+b²+c²': float((E**2).sum(axis=1).max())}
    for name, (i, j) in (('a²+b²', (0, 1)), ('a²+c²', (0, 2)), ('b²+c²', (1, 2))):
        out['max ' + name] = float((E[:, i] ** 2 + E[:, j] ** 2).max())
    d = rng.normal(size=(n // 4, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    beyond = d * math.sqrt(13 / 3) * (1 + rng.uniform(1e-9, 0.2, (len(d), 1)))
    out['points just beyond 13/3 with equilibria'] = int(
        np.count_nonzero(classify_batch(*beyond.T))
    )
    return out


def main() -> int:
    sym = symbolic_checks()
    samp = sampled_maxima()
    opt = {
        name: maximize_pair(i, j)
        for name, (i, j) in (('a²+b²', (0, 1)), ('a²+c²', (0, 2)), ('b²+c²', (1, 2)))
    }
    r = math.sqrt(7) / 3
    s = solve(r, r, -5 / 3)
    s2 = solve(2.0, 0.0, 0.0)
    L = [
        '# Where equilibria can exist: the tightest bounds (seed 000 (4.1))\n',
        'Generated by `tools/existence_bound.py`. Seed (4.1), quoted from its ref. [9]: '
        'a² + b² + c² ≤ 5, a² + b² ≤ 4, a² + c² ≤ 4, b² + c² ≤ 4.\n',
        '| bound | seed (4.1) | tightest | attained at | numeric max over the existence set |',
        '|---|---|---|---|---|',
        '| a² + b² + c² | 5 | **13/3 ≈ 4.3333** | the curve a²+b²+c² = 13/3, abc = −35/27, '
        'e.g. (√7/3, √7/3, −5/3) | '
        f'{samp["max a²+b²+c²"]:.4f} (sampled) |',
    ]
    for name in ('a²+b²', 'a²+c²', 'b²+c²'):
        v, x = opt[name]
        L.append(
            f'| {name} | 4 | **4** (seed right and tight) | e.g. (±2, 0, 0) for a²+b², a²+c²; '
            'every attitude with the third body axis in the orbit plane and at 45° to Y and Z | '
            f'sampled {samp["max " + name]:.4f}, '
            f'SLSQP {v:.10f} at ({x[0]:+.4f}, {x[1]:+.4f}, {x[2]:+.4f}) |'
        )
    L += [
        '',
        '## Proofs\n',
        'Let y, z be the orbital Y, Z axes in principal body axes and S = y yᵀ − 3 z zᵀ. '
        'Equations (2.1) say its off-diagonals are S23 = a, S13 = b, S12 = c; y ⊥ z unit gives '
        'S² = y yᵀ + 9 z zᵀ, tr S = −2 and ‖S‖_F² = tr S² = 10 (see `solve/spectral.py`).\n',
        '**(i) Sphere.** 2(a² + b² + c²) = ‖S‖_F² − Σ dᵢ² = 10 − Σ dᵢ², '
        'and Σ dᵢ² ≥ (Σ dᵢ)²/3 = 4/3, '
        'so a² + b² + c² ≤ 13/3 — the same as ρ² = 26/3 − 2(a² + b² + c²) ≥ 0 of spectral.py '
        '(ρ is the radius of the circle of admissible diagonals). Equality forces '
        'd = −2/3 (1, 1, 1); the remaining condition det S = 0 is then f ≡ F0 = 70/27 + 2abc = 0. '
        'So the bound is attained exactly on the curve {a²+b²+c² = 13/3, abc = −35/27} '
        '(non-empty: (√7/3, √7/3, −5/3) has abc = −7·5/27 = −35/27), where all equilibria merge '
        f'into one degenerate quadruple: the solver gives {s.count} equilibria there, '
        f'{int(s.degenerate.sum())} flagged degenerate, residual {s.residual.max():.0e}. '
        'Beyond 13/3 '
        f'nothing exists ({samp["points just beyond 13/3 with equilibria"]} of '
        f'{samp["points"] // 4} random points just outside the sphere have an equilibrium). The '
        "seed's 5 is valid but loose.\n",
        '**(ii) Pairs.** a² + b² = (S²)33 − d3² = y3² + 9 z3² − (y3² − 3 z3²)². With p = y3², '
        'q = z3² (p, q ≥ 0, p + q = 1 − x3² ≤ 1) put s = p − 3q: h = 12q + s − s² and '
        'p + q = s + 4q ≤ 1, so h ≤ 3(1 − s) + s − s² = 4 − (s + 1)² ≤ 4, with equality iff '
        's = −1, q = 1/2, p = 1/2, x3 = 0 (symbolic check below). Every attitude is an '
        'equilibrium for its own (a, b, c) (2.1), so the bound is attained; '
        'e.g. y = (0, 1, 1)/√2, '
        'z = (0, −1, 1)/√2 gives (a, b, c) = (2, 0, 0), where the solver finds '
        f'{s2.count} equilibria ({int(s2.degenerate.sum())} degenerate). The same argument with '
        'the rows of S for axes 1 and 2 gives b² + c² ≤ 4 and a² + c² ≤ 4 (attained e.g. '
        'at (0, ±2, 0) and (0, 0, ±2) for b² + c², at (±2, 0, 0) and (0, 0, ±2) for a² + c²). '
        "So the seed's pairwise bounds are right and "
        'tight; in particular |a|, |b|, |c| ≤ 2 and on the diagonal |b| = |c|: |b| ≤ √2, as the '
        'seed says for (4.2). The pairwise bounds do not imply the sphere: (√2, √2, √2) meets '
        'all three and has a²+b²+c² = 6 > 13/3.\n',
        '## Checks run by the script\n',
        'Symbolic (sympy, reduction modulo the Groebner basis of |y| = |z| = 1, y·z = 0):\n',
    ]
    for k, v in sym.items():
        L.append(f'- {k}: {v}')
    L += ['', 'Sampling with `classify_batch` (uniform in [−2.1, 2.1]³):\n']
    for k, v in samp.items():
        L.append(f'- {k}: {v}')
    L += [
        '',
        'Constrained maximization (SLSQP over (a, b, c, θ) with f(θ) = 0, 30 starts, each '
        'result confirmed by the solver) in the table above.',
        '',
    ]
    out = ROOT / 'docs' / 'existence_bound.md'
    out.write_text('\n'.join(L) + '\n', encoding='utf-8')
    print('\n'.join(L))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
