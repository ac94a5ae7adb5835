#!/usr/bin/env python3
# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Re-derive the sextic (2.4) of seed 000 and check it against the printed one.

Seed 000: A. D. Guerman, S. A. Gutnik, V. A. Sarychev, "Dynamics of a
satellite subject to gravitational and constant torques" (2017).  Unknowns are
the direction cosines of the orbital axes Y and Z in the body principal axes,
``y = (a21, a22, a23)`` and ``z = (a31, a32, a33)``; the equilibria solve::

    (2.1)  a22*a23 - 3*a32*a33 = a,  a23*a21 - 3*a33*a31 = b,
           a21*a22 - 3*a31*a32 = c,
    (2.2)  |y|^2 = 1,  |z|^2 = 1,  y.z = 0.

Derivation (no printed formula is used):

1. ``S = y y^T - 3 z z^T`` is symmetric with off-diagonal entries
   ``S23 = a, S13 = b, S12 = c`` (this *is* (2.1)) and, by (2.2), eigenvalues
   ``{1, -3, 0}``, i.e. ``tr S = -2``, ``E2(S) = -3``, ``det S = 0`` for the
   unknown diagonal ``d1, d2, d3``.  Eliminating ``d2`` (trace) and then ``d1``
   (resultant) gives a monic sextic ``Q(d3)``.
2. ``S^2 - S`` kills ``y`` and the third eigenvector and maps ``z`` to
   ``12 z``, so ``z z^T = (S^2 - S)/12`` and
   ``12 a33^2 = a^2 + b^2 + d3^2 - d3``.
3. ``P(x) = Res_{d3}(Q(d3), d3^2 - d3 + a^2 + b^2 - 12 x)``, rescaled to the
   leading coefficient ``12^6``.

Independent checks (exact, at random rational ``(a, b, c)``): a grevlex
Groebner basis of the original six-variable system, converted to lex (FGLM)
with ``a33`` last; its univariate element must equal ``P(a33^2)/12^6`` and the
quotient must have dimension 24.  A numeric check (complex multistart Newton on
the six-variable system) is also run.  Finally the printed Groebner polynomials
(2.3) are tested for ideal membership over ``QQ(a, b, c)`` and the linear
system for ``(a31, a32)`` used by ``sat_equilibria_ros.core.solve.sextic`` is
derived and printed.

Run:  python tools/derive_sextic.py   (needs sympy and numpy; ~10 s)
"""

from __future__ import annotations

from fractions import Fraction
import random
import sys
import time

import numpy as np
import sympy as sp

a, b, c = sp.symbols('a b c')
u, v = sp.symbols('u v')  # u = a*b, v = a^2 + b^2
d1, d2, d3, x = sp.symbols('d1 d2 d3 x')
A = sp.symbols('a21 a22 a23 a31 a32 a33')
a21, a22, a23, a31, a32, a33 = A


def system(pa, pb, pc) -> list[sp.Expr]:
    """Equations (2.1) + (2.2) with parameters ``pa, pb, pc``."""
    return [
        a22 * a23 - 3 * a32 * a33 - pa,
        a23 * a21 - 3 * a33 * a31 - pb,
        a21 * a22 - 3 * a31 * a32 - pc,
        a21**2 + a22**2 + a23**2 - 1,
        a31**2 + a32**2 + a33**2 - 1,
        a21 * a31 + a22 * a32 + a23 * a33,
    ]


# ---------------------------------------------------------------- derivation
def derive_q() -> sp.Poly:
    """Monic sextic in d3 = S33 from the spectrum {1, -3, 0} of S."""
    lam = sp.Symbol('lam')
    S = sp.Matrix([[d1, c, b], [c, d2, a], [b, a, d3]])
    charpoly = sp.expand((lam * sp.eye(3) - S).det())
    eqs = sp.Poly(charpoly - sp.expand(lam * (lam - 1) * (lam + 3)), lam).all_coeffs()
    # eqs[0]: -(trace + 2); eqs[1]: E2 + 3; eqs[2]: -det
    e2, e3 = (sp.expand(q.subs(d2, -2 - d1 - d3)) for q in eqs[1:])
    q = sp.Poly(sp.resultant(e2, e3, d1), d3)
    assert q.degree() == 6 and q.LC() == 1
    return q


def derive_p() -> sp.Poly:
    """Return the sextic in x = a33^2 with leading coefficient 12^6."""
    q = derive_q().as_expr()
    r = sp.Poly(sp.resultant(q, d3**2 - d3 + a**2 + b**2 - 12 * x, d3), x)
    assert r.degree() == 6
    return sp.Poly(sp.expand(r.as_expr() * 12**6 / r.LC()), x)


def to_uvc(expr: sp.Expr) -> sp.Expr:
    """Rewrite a polynomial in a, b, c as one in u = ab, v = a^2+b^2, c."""
    G = sp.groebner([u - a * b, v - a**2 - b**2], a, b, u, v, c, order='lex')
    r = sp.expand(G.reduce(sp.expand(expr))[1])
    if r.has(a) or r.has(b):
        raise ValueError('not a polynomial in u, v, c')
    assert sp.expand(r.subs({u: a * b, v: a**2 + b**2}) - expr) == 0
    return r


# The coefficients as printed in eq. (2.4) of seed 000 (transcribed verbatim).
PRINTED: list[sp.Expr] = [
    sp.Integer(12) ** 6,
    -2 * sp.Integer(12) ** 6,
    12**4 * (25 * v - 6 * u**2 - 28 * u * c + 144),
    -2
    * 12**3
    * (
        8 * c**2 * u**2
        + u**2 * v
        - 24 * u**2
        - 7 * c * u * v
        - 168 * u * c
        - c**2 * v**2
        + 150 * v
    ),
    12**2
    * (
        144 * v**2
        - 51 * u**2 * v
        + 337 * u**2
        + 28 * c * u * v**2
        - 28 * c * u**3
        + 25 * c**2 * v**2
        + 192 * c**2 * u**2
        + 518 * c * u * v
    ),
    24
    * (
        12 * u**2 * v**2
        - 62 * u**4
        - 150 * u**2 * v
        + 3 * u**4 * v
        + 3 * c**2 * u**2 * v**2
        + 84 * c * u * v**2
        + 182 * c * u**3
        - 7 * c * u**3 * v
        - 136 * c**2 * u**2
        + 14 * c**3 * u * v**2
    ),
    (c**2 * v**2 + v * u**2 + 12 * u**2 - 7 * c * u * v) ** 2,
]
# Bracket prefactors of the print, used to report terms inside the brackets.
PREFACTOR = [1, 1, 12**4, -2 * 12**3, 12**2, 24, 1]


def compare(derived: list[sp.Expr]) -> list[str]:
    """Term-by-term comparison; returns human-readable disagreements."""
    out = []
    for i, (mine, printed) in enumerate(zip(derived, PRINTED)):
        diff = sp.Poly(sp.expand(mine - printed), u, v, c)
        if diff.is_zero:
            print(f'  p{i}: printed = derived')
            continue
        pm = sp.Poly(sp.expand(printed / PREFACTOR[i]), u, v, c)
        dm = sp.Poly(sp.expand(mine / PREFACTOR[i]), u, v, c)
        monos = sorted(set(pm.monoms()) | set(dm.monoms()), reverse=True)
        for m in monos:
            cp, cd = pm.coeff_monomial(m), dm.coeff_monomial(m)
            if cp != cd:
                mono = sp.Mul(*(s**e for s, e in zip((u, v, c), m)))
                msg = f'p{i} (inside the bracket): term {mono}: printed {cp}, derived {cd}'
                out.append(msg)
                print('  ' + msg)
    return out


# --------------------------------------------------------- exact Groebner check
def standard_monomial_count(G: sp.polys.polytools.GroebnerBasis) -> int:
    """Dimension of Q[A]/I from the leading monomials of a Groebner basis."""
    lead = [sp.Poly(g, *A).monoms(order=G.order)[0] for g in G.exprs]
    bound = [0] * 6
    for m in lead:  # pure powers bound the staircase for a 0-dim ideal
        if sum(1 for e in m if e) == 1:
            k = next(j for j, e in enumerate(m) if e)
            bound[k] = m[k]
    count = 0
    for mono in np.ndindex(*bound):
        if not any(all(mono[j] >= m[j] for j in range(6)) for m in lead):
            count += 1
    return count


def groebner_check(P: sp.Poly, point: tuple[Fraction, Fraction, Fraction]) -> dict:
    """Compare P with the a33-eliminant of the 6-variable system at a point."""
    pa, pb, pc = (sp.Rational(t.numerator, t.denominator) for t in point)
    G = sp.groebner(system(pa, pb, pc), *A, order='grevlex')
    dim = standard_monomial_count(G)
    L = G.fglm('lex')
    uni = [g for g in L.exprs if g.free_symbols <= {a33}]
    assert len(uni) == 1
    elim = sp.Poly(uni[0], a33).monic()
    Px = sp.Poly(P.as_expr().subs({a: pa, b: pb, c: pc}).subs(x, a33**2), a33).monic()
    Pprinted = sp.Poly(
        sum(
            co.subs({u: pa * pb, v: pa**2 + pb**2, c: pc}) * a33 ** (2 * (6 - i))
            for i, co in enumerate(PRINTED)
        ),
        a33,
    ).monic()
    return {
        'point': (pa, pb, pc),
        'dim': dim,
        'elim_degree': elim.degree(),
        'derived_equal': elim == Px,
        'printed_equal': elim == Pprinted,
        'squarefree': sp.degree(sp.gcd(elim, elim.diff(a33)), a33) == 0,
    }


# ------------------------------------------------------------ numeric check
def _residual(w: np.ndarray, pa: float, pb: float, pc: float) -> np.ndarray:
    y1, y2, y3, z1, z2, z3 = w.T
    return np.stack(
        [
            y2 * y3 - 3 * z2 * z3 - pa,
            y3 * y1 - 3 * z3 * z1 - pb,
            y1 * y2 - 3 * z1 * z2 - pc,
            y1**2 + y2**2 + y3**2 - 1,
            z1**2 + z2**2 + z3**2 - 1,
            y1 * z1 + y2 * z2 + y3 * z3,
        ],
        -1,
    )


def _jacobian(w: np.ndarray) -> np.ndarray:
    y1, y2, y3, z1, z2, z3 = w.T
    o = np.zeros_like(y1)
    rows = [
        [o, y3, y2, o, -3 * z3, -3 * z2],
        [y3, o, y1, -3 * z3, o, -3 * z1],
        [y2, y1, o, -3 * z2, -3 * z1, o],
        [2 * y1, 2 * y2, 2 * y3, o, o, o],
        [o, o, o, 2 * z1, 2 * z2, 2 * z3],
        [z1, z2, z3, y1, y2, y3],
    ]
    return np.moveaxis(np.array(rows), -1, 0)


def numeric_solutions(
    pa: float, pb: float, pc: float, seed: int = 0, starts: int = 4000, iters: int = 60
) -> np.ndarray:
    """All complex solutions by multistart complex Newton (independent of P)."""
    rng = np.random.default_rng(seed)
    w = rng.normal(size=(starts, 6)) + 1j * rng.normal(size=(starts, 6))
    with np.errstate(all='ignore'):
        for _ in range(iters):
            F = _residual(w, pa, pb, pc)
            J = _jacobian(w)
            ok = np.isfinite(F).all(1) & (np.abs(np.linalg.det(J)) > 1e-14)
            w = w[ok]
            w = w - np.linalg.solve(J[ok], F[ok][..., None])[..., 0]
        F = _residual(w, pa, pb, pc)
    w = w[np.isfinite(F).all(1) & (np.abs(F).max(1) < 1e-11)]
    sols: list[np.ndarray] = []
    for s in w:
        if all(np.abs(s - t).max() > 1e-7 for t in sols):
            sols.append(s)
    return np.array(sols)


def numeric_check(Pnum, pa: float, pb: float, pc: float) -> float:
    """Max |x_i - nearest root of P| over all numeric solutions; asserts 24."""
    sols = numeric_solutions(pa, pb, pc)
    assert len(sols) == 24, f'found {len(sols)} solutions'
    xs = sols[:, 5] ** 2
    roots = np.roots(Pnum(pa, pb, pc))
    err = max(np.abs(roots - xi).min() for xi in xs)
    # each root must carry exactly 4 solutions
    counts = [int(np.sum(np.abs(xs - r) < 1e-6)) for r in roots]
    assert counts == [4] * 6, counts
    return float(err)


# ------------------------------------------------------------ (2.3) and linear
PRINTED_23 = [
    b * a22**2 - 3 * b * a32**2 + 12 * a31 * a33 - a * c + 3 * b,
    144 * a32**2 * a33**2
    + (84 * a - 24 * b * c) * a32 * a33
    + 12 * a**2 * (a32**2 + a33**2)
    + a**2 * c**2
    + a**2 * b**2
    + b**2 * c**2
    - 7 * a * b * c,
    12 * c * a33**3
    + 12 * b * a32 * a33**2
    - b * (c**2 + 12) * a32
    - c * (b**2 + 12) * a33
    + 12 * c * a33 * a32**2
    + 12 * b * a32**3
    + (a * c**2 + a * b**2 - 7 * b * c) * a31,
    12 * a * a31 * a33**2
    + 12 * b * a32 * a33**2
    + a**2 * b * a32
    + a * b**2 * a31
    - (c * b**2 + c * a**2 - 7 * a * b) * a33,
]


def check_23() -> tuple[list[bool], sp.Poly]:
    """Ideal membership of printed (2.3) over QQ(a,b,c); derive linear row."""
    G = sp.groebner(system(a, b, c), *A, order='grevlex', domain=sp.QQ.frac_field(a, b, c))
    member = [sp.simplify(G.reduce(p)[1]) == 0 for p in PRINTED_23]
    # Second linear equation in (a31, a32): pseudo-remainder of (2.3c) by
    # (2.3b) w.r.t. a32 (a combination of ideal members, so a member itself).
    lin = sp.Poly(sp.expand(sp.prem(PRINTED_23[2], PRINTED_23[1], a32) / 144), a31, a32)
    assert lin.total_degree() == 1
    assert sp.simplify(G.reduce(lin.as_expr())[1]) == 0
    return member, lin


def check_23_special() -> dict[tuple, list[bool]]:
    """Exact membership of printed (2.3) at special rational parameters."""
    h, t = sp.Rational(1, 3), sp.Rational(2, 5)
    out = {}
    for pt in [
        (0, h, t),
        (h, 0, t),
        (h, t, 0),
        (h, h, t),
        (h, -h, t),
        (0, 0, 0),
        (sp.Rational(1, 2), 0, 0),
    ]:
        G = sp.groebner(system(*pt), *A, order='grevlex')
        sub = dict(zip((a, b, c), pt))
        out[pt] = [G.reduce(sp.expand(p.subs(sub)))[1] == 0 for p in PRINTED_23]
    return out


def main() -> int:
    t0 = time.time()
    print('Deriving Q(d3) and P(x) by resultants ...')
    P = derive_p()
    derived = [to_uvc(co) for co in P.all_coeffs()]
    for i, co in enumerate(derived):
        print(f'  p{i} = {sp.factor(co)}')
    sym = all(
        sp.expand(co.subs({a: b, b: a}, simultaneous=True) - co) == 0 for co in P.all_coeffs()
    )
    print(f'  symmetric under a<->b: {sym}; all p_i polynomials in (u, v, c): True')
    pab = sp.factor(P.as_expr().subs(b, a))
    print(f'  at b = a: P = {pab}')

    print('\nComparison with the printed coefficients of (2.4):')
    diffs = compare(derived)

    print('\nExact check vs lex Groebner basis of (2.1)+(2.2) at random rationals:')
    rng = random.Random(20170601)
    ok = True
    for _ in range(4):
        pt = tuple(Fraction(rng.randint(-19, 19), rng.randint(1, 11)) for _ in range(3))
        r = groebner_check(P, pt)
        ok &= r['derived_equal'] and r['dim'] == 24 and r['elim_degree'] == 12
        print(
            f'  (a,b,c)={r["point"]}: dim Q[A]/I={r["dim"]}, deg eliminant='
            f'{r["elim_degree"]}, squarefree={r["squarefree"]}, '
            f'eliminant == P(a33^2): {r["derived_equal"]}, '
            f'== printed P(a33^2): {r["printed_equal"]}'
        )

    print('\nNumeric check (complex multistart Newton, 24 solutions):')
    coeff_fns = [sp.lambdify((a, b, c), co, 'numpy') for co in P.all_coeffs()]

    def pnum(pa, pb, pc):
        return np.array([float(f(pa, pb, pc)) for f in coeff_fns])

    nrng = np.random.default_rng(7)
    for _ in range(3):
        pa, pb, pc = nrng.uniform(-1.5, 1.5, 3)
        err = numeric_check(pnum, pa, pb, pc)
        print(
            f'  (a,b,c)=({pa:+.4f},{pb:+.4f},{pc:+.4f}): 24 solutions, '
            f'4 per root of P, max |a33^2 - root| = {err:.1e}'
        )

    print('\nPrinted Groebner polynomials (2.3): ideal membership over QQ(a,b,c)')
    member, lin = check_23()
    for k, m in enumerate(member):
        print(f'  (2.3) polynomial {k + 1}: member = {m}')
    for pt, m in check_23_special().items():
        print(f'  at (a,b,c)={pt}: members = {m}')
    print('  Linear equation from prem((2.3)_3, (2.3)_2, a32)/144 (member = True):')
    for mono, co in zip(lin.monoms(), lin.coeffs()):
        name = {(1, 0): 'a31', (0, 1): 'a32', (0, 0): '1'}[mono]
        print(f'    [{name}]: {sp.factor(co)}')

    print(
        f'\nSummary: {len(diffs)} printed term(s) differ; '
        f'Groebner check {"passed" if ok else "FAILED"}; {time.time() - t0:.1f} s'
    )
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
