#!/usr/bin/env python3
# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Regenerate docs/bifurcation_table.md and docs/maps/*.png (seed 000 §3–§4).

1. For every bifurcation value a of the seed's table ("Бифуркационные значения a") count
   the connected regions with 24, 16, 8 and 0 equilibria in the (b, c) plane with
   ``sat_equilibria_ros.core.maps.count_regions`` at two resolutions (N and 2N: a count that
   changes is flagged), and on the open interval that follows (its midpoint);
   evaluate the exact solver at the special points the seed names.
2. Draw Figs. 1–8 of the seed (a = (−35+√193)/12, −3/2, −1, −2/3, −1/2, −0.495,
   (2−√22)/6, 0) and zooms of the small "star" near b = c ≈ 1.1, into docs/maps/.
3. Check the printed discriminant factors P1 (3.3) and P2 (3.4) against the discriminant
   of the re-derived sextic (sympy, exact, on rational lines) and numerically on fold
   points found by bisection with ``classify_batch``.

Run:  .venv/bin/python tools/bifurcation_table.py [--resolution 1201] [--quick]
(about 1–2 minutes at the default resolution; --quick: resolution 601, no 2N check).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
import sys
import time

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sat_equilibria_ros.core import maps  # noqa: E402
from sat_equilibria_ros.core.regions import classify_batch  # noqa: E402
from sat_equilibria_ros.core.solve import solve  # noqa: E402
import sympy as sp  # noqa: E402

S193, S73, S22 = math.sqrt(193), math.sqrt(73), math.sqrt(22)

#: The seed's table, transcribed: (label, a, {24, 16, 8, 0: entry}); "—" = none,
#: "n т" = n isolated points (точка/точки), "n о" = n regions (область/области/областей).
SEED_TABLE = [
    ('−2', -2.0, {24: '—', 16: '—', 8: '1 point', 0: '1'}),
    ('(−35+√193)/12', (-35 + S193) / 12, {24: '—', 16: '2 points', 8: '1', 0: '1'}),
    ('−3/2', -1.5, {24: '—', 16: '2', 8: '2', 0: '1'}),
    ('(−25+√73)/12', (-25 + S73) / 12, {24: '—', 16: '3', 8: '2', 0: '1'}),
    ('−7/6', -7 / 6, {24: '4', 16: '11', 8: '2', 0: '1'}),
    ('−(2+√22)/6', -(2 + S22) / 6, {24: '2', 16: '9', 8: '2', 0: '1'}),
    ('−1', -1.0, {24: '2', 16: '9', 8: '2', 0: '1'}),
    ('−35/39', -35 / 39, {24: '—', 16: '5', 8: '2 points', 0: '2 points'}),
    ('−2/3', -2 / 3, {24: '—', 16: '5', 8: '4', 0: '3'}),
    ('−1/2', -0.5, {24: '—', 16: '5', 8: '2', 0: '1'}),
    ('−1/2 (2nd row)', -0.5, {24: '2', 16: '6', 8: '2', 0: '2 points'}),
    ('(2−√22)/6', (2 - S22) / 6, {24: '1', 16: '4', 8: '2', 0: '1'}),
    ('0', 0.0, {24: '1', 16: '4', 8: '2', 0: '1'}),
    ('0 (2nd row)', 0.0, {24: '1', 16: '4', 8: '1', 0: '1'}),
]

#: Figs. 1–8 of the seed.
FIGURES = [
    (1, '(−35+√193)/12', (-35 + S193) / 12),
    (2, '−3/2', -1.5),
    (3, '−1', -1.0),
    (4, '−2/3', -2 / 3),
    (5, '−1/2', -0.5),
    (6, '−0.495', -0.495),
    (7, '(2−√22)/6', (2 - S22) / 6),
    (8, '0', 0.0),
]

#: Special points named by the seed (a, b, c, what the seed says).
SPECIAL_POINTS = [
    (-2.0, 0.0, 0.0, 'a = −2: 4 equilibria at b = c = 0'),
    (-1.5, 0.0, 0.0, 'a = −3/2: the regions meet at b = c = 0'),
    (-1.0, 1.0, 1.0, 'a = −1: isolated point b = c = 1 (seed: 8 equilibria)'),
    (-1.0, -1.0, -1.0, 'a = −1: isolated point b = c = −1 (seed: 8 equilibria)'),
    (-2 / 3, 2 / 3, 2 / 3, 'a = −2/3: the 0-regions shrink to b = c = 2/3'),
    (-2 / 3, -2 / 3, -2 / 3, 'a = −2/3: the 0-regions shrink to b = c = −2/3'),
    (-0.5, 0.0, 0.0, 'a = −1/2: the two 24-regions merge (at b = c = 0)'),
    (math.sqrt(7) / 3, math.sqrt(7) / 3, -5 / 3, 'on the sphere a²+b²+c² = 13/3'),
]


# ----------------------------------------------------------------------------- counts


def fmt_counts(d: dict[int, int]) -> dict[int, str]:
    return {k: (str(v) if v else '—') for k, v in d.items()}


def region_table(resolution: int, check_double: bool) -> list[dict]:
    values = sorted({row[1] for row in SEED_TABLE})
    rows = []
    for k, a in enumerate(values):
        t0 = time.time()
        exact = maps.count_regions(a, resolution=resolution)
        exact2 = maps.count_regions(a, resolution=2 * resolution - 1) if check_double else exact
        nxt = values[k + 1] if k + 1 < len(values) else None
        mid = (
            0.5 * (a + nxt) if nxt is not None else 0.25
        )  # a > 0 mirrors a < 0; 0.25 for the record
        after = maps.count_regions(mid, resolution=resolution)
        after2 = maps.count_regions(mid, resolution=2 * resolution - 1) if check_double else after
        rows.append(
            {
                'a': a,
                'exact': exact,
                'exact2': exact2,
                'mid': mid,
                'after': after,
                'after2': after2,
            }
        )
        print(
            f'  a = {a:+.5f}: exact {exact} (2N {exact2}); '
            f'on ({a:.4f}, next) at {mid:+.4f}: {after} '
            f'(2N {after2})  [{time.time() - t0:.1f} s]',
            flush=True,
        )
    return rows


def special_points() -> list[tuple]:
    out = []
    for a, b, c, what in SPECIAL_POINTS:
        s = solve(a, b, c)
        out.append((a, b, c, what, s.count, int(np.count_nonzero(s.degenerate))))
    return out


def birth_points(
    a: float, da: float, cnt: int, resolution: int = 801
) -> list[tuple[float, float]]:
    """Centres of the small components of class ``cnt`` just past a (a + da)."""
    b, c, counts = maps.region_map(a + da, 2.2, resolution)
    regs = [r for r in maps.label_regions(counts, 4) if r['count'] == cnt]
    return [(float(b[r['index'][0]]), float(c[r['index'][1]])) for r in regs]


# ----------------------------------------------------------------------------- figures


def draw_figures(out_dir: Path, resolution: int) -> list[tuple[int, str, float, dict, str]]:
    out_dir.mkdir(parents=True, exist_ok=True)
    made = []
    for n, label, a in FIGURES:
        png = out_dir / f'fig{n}_a{a:+.4f}.png'
        res = maps.draw_map(
            a,
            str(png),
            extent=2.2,
            resolution=resolution,
            title=f'Fig. {n}: a = {label} ≈ {a:.4f} (b vertical, c horizontal)',
        )
        made.append((n, label, a, res, png.name))
    for a, label in (
        (-1.0, '−1'),
        (-1.1409, '−1.1409'),
        (-1.0575, '−1.0575'),
        (-0.9487, '−0.9487'),
    ):
        png = out_dir / f'zoom_star_a{a:+.4f}.png'
        _draw_zoom(a, 1.07, 1.07, 0.3, png, f'a = {label}: zoom on the star near b = c ≈ 1.07')
    return made


def _draw_zoom(
    a: float, b0: float, c0: float, h: float, png: Path, title: str, n: int = 801
) -> None:
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from sat_equilibria_ros.core.maps import _draw_counts

    bg = np.linspace(b0 - h, b0 + h, n)
    cg = np.linspace(c0 - h, c0 + h, n)
    B, C = np.meshgrid(bg, cg, indexing='ij')
    counts = classify_batch(a, B, C)
    fig, ax = plt.subplots(figsize=(6, 6), dpi=100)
    _draw_counts(ax, cg, bg, counts, label_min_pixels=40)
    ax.set_xlabel('c')
    ax.set_ylabel('b')
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(png)
    plt.close(fig)


# ----------------------------------------------------------------------------- P1, P2

a_, b_, c_, x_ = sp.symbols('a b c x')


def printed_P1(fix: bool = False) -> sp.Expr:
    a, b, c = a_, b_, c_
    s = 1 if fix else -1  # the printed p_{1,1} has "− 2b²c²(…)"; the discriminant needs "+"
    co = [
        8 * b**3 * c**3,
        7 * (49 * (b**4 + c**4) + s * 2 * b**2 * c**2 * (12 * c**2 - 6 * b**2 - 1)),
        -4
        * b
        * c
        * (2 * b**4 * c**2 + 49 * (25 * c**2 - 72) + b**2 * (16 * c**4 + 636 * c**2 - 1813)),
        14
        * b**2
        * (
            b**4 * (12 * c**2 - 49)
            + b**2 * (100 * c**4 + 393 * c**2 - 2401)
            + 2 * c**4
            + 1035 * c**2
            - 3528
        ),
        -4
        * b**3
        * c
        * (2 * b**4 * c**2 + 2 * b**2 * (16 * c**4 + 932 * c**2 - 2989) - 1029 * c**2 + 5929),
        -7
        * b**4
        * (
            b**4 * (12 * c**2 - 49)
            - b**2 * (200 * c**4 + 786 * c**2 - 4802)
            + 90 * c**4
            + 2964 * c**2
            - 16513
        ),
        4
        * b**5
        * c
        * (2 * b**4 * c**2 - b**2 * (16 * c**4 + 636 * c**2 - 1813) + 49 * (21 * c**2 - 121)),
        14 * b**6 * (2 * c**4 * (6 * b**2 + 1) - c**2 * (b**2 - 1035) - 3528),
        196 * b**7 * c * (72 - 25 * c**2),
        343 * b**8 * c**4,
    ]
    return sp.expand(sum(k * a ** (9 - i) for i, k in enumerate(co)))


def printed_P2(fix: bool = False) -> sp.Expr:
    a, b, c = a_, b_, c_
    s = -1 if fix else 1  # the printed p_{2,8} has "b²(7456c⁸ + …)"; the discriminant needs −7456
    co = [
        729 * (b**2 + c**2) ** 4,
        15120 * b * c * (b**2 + c**2) ** 2,
        729 * b**10
        + 243 * b**8 * (24 * c**2 - 13)
        + 27 * b**6 * (513 * c**4 - 1638 * c**2 - 676)
        + b**4 * (13851 * c**6 - 82134 * c**4 + 91260 * c**2 + 27376)
        + b**2 * c**2 * (5832 * c**6 - 44226 * c**4 + 91260 * c**2 - 7456)
        + c**4 * (729 * c**6 - 3159 * c**4 - 18252 * c**2 + 27376),
        70
        * b
        * c
        * (
            405 * b**6
            + 9 * b**4 * (75 * c**2 - 338)
            + b**2 * (675 * c**4 - 3276 * c**2 + 2704)
            + 405 * c**6
            - 3042 * c**4
            + 2704 * c**2
            - 1152
        ),
        2916 * b**10 * c**2
        + 27 * b**8 * (513 * c**4 - 1638 * c**2 - 676)
        + b**6 * (21870 * c**6 - 167427 * c**4 + 314847 * c**2 + 132619)
        + b**4 * (13851 * c**8 - 167427 * c**6 + 771147 * c**4 - 903619 * c**2 - 118976)
        + b**2
        * (2916 * c**10 - 44226 * c**8 + 314847 * c**6 - 903619 * c**4 + 522288 * c**2 - 97344)
        - 18252 * c**8
        + 132619 * c**6
        - 118976 * c**4
        - 97344 * c**2
        + 20736,
        70
        * b
        * c
        * (
            216 * b**8
            + 9 * b**6 * (75 * c**2 - 338)
            + b**4 * (891 * c**4 - 3276 * c**2 + 15041)
            + b**2 * (675 * c**6 - 3276 * c**4 + 11492 * c**2 - 18440)
            + 216 * c**8
            - 3042 * c**6
            + 15041 * c**4
            - 18440 * c**2
            + 7488
        ),
        4374 * b**10 * c**4
        + b**8 * (13851 * c**6 - 82134 * c**4 + 91260 * c**2 + 27376)
        + b**6 * (13851 * c**8 - 167427 * c**6 + 771147 * c**4 - 903619 * c**2 - 118976)
        + b**4
        * (4374 * c**10 - 82134 * c**8 + 771147 * c**6 - 2647224 * c**4 + 3452995 * c**2 - 170183)
        + b**2 * (91260 * c**8 - 903619 * c**6 + 3452995 * c**4 - 3298542 * c**2 + 648288)
        + 27376 * c**8
        - 118976 * c**6
        - 170183 * c**4
        + 648288 * c**2
        - 134784,
        70
        * b
        * c
        * (
            432 * b**8 * c**2
            + b**6 * (675 * c**4 - 3276 * c**2 + 2704)
            + b**4 * (675 * c**6 - 3276 * c**4 + 11492 * c**2 - 18440)
            + b**2 * (432 * c**8 - 3276 * c**6 + 11492 * c**4 - 11306 * c**2 + 29497)
            + 2704 * c**6
            - 18440 * c**4
            + 29497 * c**2
            - 12168
        ),
        2916 * b**10 * c**6
        + b**8 * c**2 * (5832 * c**6 - 44226 * c**4 + 91260 * c**2 - 7456)
        + b**6
        * (2916 * c**10 - 44226 * c**8 + 314847 * c**6 - 903619 * c**4 + 522288 * c**2 - 97344)
        + b**4 * (91260 * c**8 - 903619 * c**6 + 3452995 * c**4 - 3298542 * c**2 + 648288)
        + b**2 * (s * 7456 * c**8 + 522288 * c**6 - 3298542 * c**4 + 4826593 * c**2 - 1045044)
        - 36 * (2704 * c**6 - 18008 * c**4 + 29029 * c**2 - 6084),
        70
        * b
        * c
        * (
            216 * b**8 * c**4
            + b**6 * (405 * c**6 - 3042 * c**4 + 2704 * c**2 - 1152)
            + b**4 * (216 * c**8 - 3042 * c**6 + 15041 * c**4 - 18440 * c**2 + 7488)
            + b**2 * (2704 * c**6 - 18440 * c**4 + 29497 * c**2 - 12168)
            - 72 * (c**2 * (4 * c**2 - 13) ** 2 - 54)
        ),
        729 * b**10 * c**8
        + b**8 * c**4 * (729 * c**6 - 3159 * c**4 - 18252 * c**2 + 27376)
        - b**6 * (18252 * c**8 - 132619 * c**6 + 118976 * c**4 + 97344 * c**2 - 20736)
        + b**4 * (27376 * c**8 - 118976 * c**6 - 170183 * c**4 + 648288 * c**2 - 134784)
        - 36 * b**2 * (2704 * c**6 - 18008 * c**4 + 29029 * c**2 - 6084)
        + 1296 * (c**2 * (4 * c**2 - 13) ** 2 - 36),
    ]
    return sp.expand(sum(k * a ** (10 - i) for i, k in enumerate(co)))


def sextic_expr(a0, b0, c0) -> sp.Expr:
    """Return the re-derived sextic (docs/sextic_derivation.md) in x = a33², exact."""
    u, v, c = a0 * b0, a0**2 + b0**2, c0
    p = [
        12**6,
        -2 * 12**6,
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
        144
        * (
            144 * v**2
            - 51 * u**2 * v
            + 337 * u**2
            + 9 * u**4
            + 28 * c * u * v**2
            - 28 * c * u**3
            + 25 * c**2 * v**2
            + 192 * c**2 * u**2
            - 518 * c * u * v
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
            - 100 * c**2 * u**2 * v
            - 12 * c**2 * v**3
            + 14 * c**3 * u * v**2
        ),
        (c**2 * v**2 + v * u**2 + 12 * u**2 - 7 * c * u * v) ** 2,
    ]
    return sum(pk * x_ ** (6 - k) for k, pk in enumerate(p))


def discriminant_check(
    lines=(
        (sp.Rational(-3, 2), sp.Rational(5, 4)),
        (sp.Rational(3, 7), sp.Integer(-3)),
        (sp.Rational(2, 5), sp.Integer(1)),
        (sp.Integer(2), sp.Rational(1, 2)),
    ),
) -> dict:
    """Exact: on lines (b, c) = const (a free) compare Disc_x(sextic) with (a²−b²)⁶ P1² P2."""
    P1, P2 = printed_P1(), printed_P2()
    P1f, P2f = printed_P1(True), printed_P2(True)
    a = a_
    out = {'lines': [], 'sym': {}}
    swaps = {'a↔b': {a_: b_, b_: a_}, 'b↔c': {b_: c_, c_: b_}, 'a↔c': {a_: c_, c_: a_}}
    for name, P in (
        ('P1 printed', P1),
        ('P1 corrected', P1f),
        ('P2 printed', P2),
        ('P2 corrected', P2f),
    ):
        out['sym'][name] = {
            k: sp.expand(P - P.subs(s, simultaneous=True)) == 0 for k, s in swaps.items()
        }
    for b0, c0 in lines:
        D = sp.Poly(sp.discriminant(sp.Poly(sextic_expr(a, b0, c0), x_)), a)
        fl = sp.factor_list(D.as_expr())[1]
        sq = sp.Poly(sp.prod([f for f, m in fl if m == 2]), a)
        simple = sp.Poly(sp.prod([f for f, m in fl if m == 1]), a)
        rec = {'b': b0, 'c': c0, 'factors': [(sp.Poly(f, a).degree(), m) for f, m in fl]}
        for tag, p1, p2 in (('printed', P1, P2), ('corrected', P1f, P2f)):
            q1 = sp.Poly(p1.subs({b_: b0, c_: c0}), a)
            q2 = sp.Poly(p2.subs({b_: b0, c_: c0}), a)
            rec[tag + ' P1 ∝ squared factor'] = _proportional(q1, sq)
            rec[tag + ' P2 ∝ simple factor'] = _proportional(q2, simple)
            ratio = sp.cancel(
                D.as_expr() / ((a**2 - b0**2) ** 6 * q1.as_expr() ** 2 * q2.as_expr())
            )
            rec[tag + ' Disc/((a²−b²)⁶P1²P2) constant'] = bool(ratio.free_symbols == set())
        out['lines'].append(rec)
    return out


def _proportional(p: sp.Poly, q: sp.Poly) -> bool:
    if p.degree() != q.degree():
        return False
    return sp.expand(p.as_expr() * q.LC() - q.as_expr() * p.LC()) == 0


def fold_points(n_rays: int = 60, a_values=(-1.5, -1.0, -0.5, 0.0), seed: int = 3) -> np.ndarray:
    """
    Points (a, b, c) on fold boundaries.

    Bisection with classify_batch along random segments in the (b, c) plane whose ends have
    different counts.
    """
    rng = np.random.default_rng(seed)
    pts = []
    for a in a_values:
        found = 0
        while found < n_rays:
            p, q = rng.uniform(-1.8, 1.8, 2), rng.uniform(-1.8, 1.8, 2)
            n0, n1 = classify_batch(a, [p[0], q[0]], [p[1], q[1]])
            if n0 == n1:
                continue
            lo, hi = p, q
            for _ in range(60):
                m = 0.5 * (lo + hi)
                if int(classify_batch(a, m[0], m[1])) == n0:
                    lo = m
                else:
                    hi = m
            pts.append((a, *(0.5 * (lo + hi))))
            found += 1
    return np.array(pts)


def numeric_fold_check(pts: np.ndarray) -> dict:
    """|P| / Σ|terms| of printed and corrected P2 (and P1) on fold points, and on random points."""
    out = {}
    rng = np.random.default_rng(5)
    rand = np.column_stack(
        [rng.choice([-1.5, -1.0, -0.5, 0.0], len(pts)), rng.uniform(-1.8, 1.8, (len(pts), 2))]
    )
    for name, P in (
        ('P2 printed', printed_P2()),
        ('P2 corrected', printed_P2(True)),
        ('P1 printed', printed_P1()),
        ('P1 corrected', printed_P1(True)),
    ):
        terms = sp.Add.make_args(P)
        f = sp.lambdify((a_, b_, c_), P, 'numpy')
        fabs = sp.lambdify((a_, b_, c_), sum(sp.Abs(t) for t in terms), 'numpy')
        rel_fold = np.abs(f(*pts.T)) / fabs(*pts.T)
        rel_rand = np.abs(f(*rand.T)) / fabs(*rand.T)
        out[name] = (
            float(np.max(rel_fold)),
            float(np.median(rel_fold)),
            float(np.median(rel_rand)),
        )
    return out


# ----------------------------------------------------------------------------- document

NOTES_TEXT = """## Row by row

How to read the seed's rows. Each row describes the picture *at* that value, with
the measure-zero features born or dying there given as "points"; what the text says about
the following interval is what we put under "just past a". The two rows for −1/2 are the
value itself and just past it (the text: at −1/2 the two 24-regions merge into one central
region, "an example of which is Fig. 6 for a = −0.495", and the number of 16-regions is then
six); the two rows for 0 are, by the same reading, just before 0 (the interval from
(2−√22)/6) and 0 itself (the text: at a = 0 the number of 8-regions drops from two to one).

- **−2.** Agrees. The only equilibria are 4 degenerate ones at b = c = 0 (exact solver: 4,
  all degenerate); the seed files this point under 8 because the 8-region is born there.
- **(−35+√193)/12.** Agrees at the value (one 8-region, and the two 16-points: our grid
  cannot see points; the births list above shows the two 16-regions appearing just after).
  *Text vs. us:* the seed's text says the interval up to −3/2 has "one region with 16"; we
  find two (the two newborn lenses), which touch at b = c = 0 exactly at −3/2.
- **−3/2.** Agrees (2 × 16, 2 × 8 meeting at b = c = 0, where the solver finds 12
  equilibria with a degenerate quadruple). Just past, the lenses overlap: one 16-region.
- **(−25+√73)/12.** Seed 3 × 16; we find 1 at the value and 3 just past it: the two new
  16-regions on the diagonal b = ±c are born at this value (points), as the seed's text says.
  Same reading as the −2 and (−35+√193)/12 rows, but here the seed counts the newborn ones
  as regions.
- **−7/6.** Seed 4 × 24, 11 × 16, 2 × 8. At the value our 16-count is not stable under
  doubling the resolution (10 vs 9: cusps of width below a pixel; **open**), and just past it
  we find 2 × 24, 11–12 × 16, 4 × 8. The 4 × 24 of the seed are the four points at which the
  24-regions are born (births list above: two pairs near b = c ≈ ±1.05 that merge at once into
  one 24-region per star). The 16-count just past the value agrees with the seed's 11 at
  resolution N (12 at 2N: a thin 16 channel in the star, see `docs/maps/zoom_star_a-1.1409.png`,
  pinches below the pixel size; **open**). **8: settled, ours 4, the seed's 2 is wrong at the
  value and on the interval up to −(2+√22)/6.** Proof (`tools/diagonal_profiles.py`): on
  b = ±c the count is known in closed form (f is even about θ = π/6 there; every change of the
  count is a real root of one of two explicit polynomials in t², found exactly with sympy) and
  at a = −7/6 it is 16 on |t| < 1.0995550 (b = c), |t| < 0.3879450 (b = −c), 0 beyond, with
  *no 8 anywhere on either diagonal* (the 8-gap 16 | 8 | 16 that the diagonal b = c carries for
  a < −7/6, e.g. (1.00995, 1.05830) at a = −1.2, which is what joins the 8-ring there, closes
  at a = −7/6 into a double root at t = 1.0540926). The same holds at a = −1.1409 and at
  a = −(2+√22)/6 (on b = c: 16 | 24 | 16 | 0 and 16 | 24 | 0; the 16 | 0 and 24 | 0 steps are
  double folds, i.e. crossings of two fold curves). Both diagonals are mirror lines of the
  map, and an open 8-component that meets neither lies in one of the four open sectors they
  bound; each sector holds 8-points, so there are ≥ 4 8-regions; the grids (1201², 2401²;
  4801² at −1.1409) show exactly one per sector.
- **−(2+√22)/6.** Seed 2 × 24, 9 × 16, 2 × 8; ours at the value 2 × 24, 9 × 16, 4 × 8 —
  agreement except the 8-count, which is **settled as 4** (see −7/6: no 8 on either
  diagonal; at this value the 24-region touches the 0-region on b = c at t = 1.1150693, an axis
  and a pair fold vanishing together). Just past it a small 8-triangle opens on b = c in each
  star (8 on (1.13386, 1.17405) at a = −1.0575), giving 8: 6 (`zoom_star_a-1.0575.png`). That
  the triangles are separate regions is checked at a = −1.0575: each triangle meets the petal
  beside it only where two fold curves cross, at (b, c) = (1.0575, 1.3257093) and its mirror
  images — on the mirror line b = −a (the map is symmetric under (a, b, c) → (−b, −a, c)) —
  found by Newton on the two critical values (residual 3e-16, distinct critical points
  θ = 1.0144, 2.1272); on circles of radius 1e-3, 1e-5, 1e-7 and 1e-9 about it the counts
  are 8 | 16 | 8 | 0 with the same angles (a transversal crossing at 6.4°), so the two
  8-sectors meet only at the point. (Just outside this crossing the 16-arm ends in a cusp at
  (1.0438045, 1.3520656), f = f′ = f″ = 0, inside the 8-region: the 8-strip between arm and
  0-region beyond the crossing belongs to the petal.) The value of a in (−1.0575, −1) at which
  the triangles join the petals (8: 6 → 2, a bifurcation value the seed does not list) is
  **not computed** (open).
- **−1.** Seed 2 × 24, 9 × 16, 2 × 8, 1 × 0. The grid gives 7 × 16 (stable under 2N); **the
  count is 9, settled**: at b = c = ±1 several fold curves are tangent (exact solver: 12
  equilibria, all degenerate) and the two big 16-pieces UL, LR of each star (mirror images
  under b ↔ c) touch there, which no grid separates. Exactly on b = c the count is 16 on
  |t| < 1 (the diamond), 24 on 1 < |t| < 2/√3, 8 on 2/√3 < |t| < √(3/2), 0 beyond
  (`tools/diagonal_profiles.py`; the sub-micron 16 | 8 | 16 flicker of the float scans at t = 1
  is rounding). A path from UL to LR crosses b = c, so through a 16-point of it, i.e. through
  the diamond; UL and the diamond are separated by an 8-sector of about 85° on every circle of
  radius 1e-8 … 1e-1 around (1, 1) and are separate in every grid (the grids' one merge per
  star is UL–LR, across b = c next to (1, 1): labels checked at 1201² and 2401²); hence UL ≠ \
LR. The circles
  also show the 24-wedge between UL and LR down to r = 1e-6 (angular width ≈ 92°·r, a
  tangential contact). Total: the diamond + 4 + 4 = 9, as the seed says. The seed's "two
  isolated points with 8 equilibria at b = c = ±1" are these tangency points (the solver finds
  12 there, degenerate, not 8); just past −1 two bounded 0-holes open next to them
  (0: 3, births list) together with two new 8-regions (8: 4).
- **−35/39.** Seed: 5 × 16, 8: 2 points, 0: 2 points. We find 5 × 16 (agrees), 2 × 8 and
  3 × 0 at the value; just before it 2 × 24, 9 × 16, 4 × 8, 3 × 0. **8: settled** — the seed's
  "2 points" of 8 are the points b = c = ±√13/3 where the stars collapse: on b = c the
  24-interval of the star shrinks to the double root t = √13/3 exactly at a = −35/39 (pair
  fold of multiplicity 2 at k = −1, i.e. t² = 13/9 for every a), and the exact solver finds 8
  equilibria there, all degenerate; around it the count is 8 (one 8-interval
  (0.9361608, 1.2977247) of b = c). **0: the seed's "2 points" is wrong at the value, settled**:
  the two bounded 0-holes contain the open diagonal intervals 0.7994081 < |t| < 0.9361608
  (count 0 at their midpoints, all critical values of one sign), so they are regions of
  positive area; they shrink to the points b = c = ±2/3 only at a = −2/3, as the seed's own
  text says.
- **−2/3.** Seed 5 × 16, 4 × 8, 3 × 0; ours 5 × 16, 2 × 8, 1 × 0 at the value (on b = c the
  hole has become the point t = 2/3, where an axis and a pair fold meet: 16 on |t| < 2/3, 8 on
  2/3 < |t| < 1.3944; exact solver 12 degenerate equilibria there) and 2 × 24 just past it. The
  seed's 4 × 8 and 3 × 0 describe the picture on (−1, −35/39), where on b = c the 8-collar of
  each hole (0.97131, 1.14903 at a = −0.9487) is cut off from the outer 8-band (1.17584,
  1.26386) by the star's 24-interval: 4 × 8, 3 × 0, as we count there. After the star has
  collapsed (a > −35/39) the collar and the outer band are one 8-interval of the diagonal
  (0.82656, 1.35765 at a = −0.78), hence one region: **on (−35/39, −2/3) the count is 2 × 8
  (the seed's 4 is wrong there)**, 3 × 0 (agrees).
- **−1/2, first row.** Seed 5 × 16, 2 × 8, 1 × 0, no 24. We find 2 × 24 at the value (they
  touch at b = c = 0: the solver finds 20 equilibria there with a degenerate quadruple) and
  6 × 16. The seed's first row (no 24, 5 × 16) matches no picture we compute near −1/2; on
  (−2/3, −1/2) we have 2 × 24, 5 × 16. **Disagreement**, probably a shifted row.
- **−1/2, second row** (= just past −1/2). Seed 2 × 24, 6 × 16, 2 × 8, 0: 2 points. Ours
  just past: 1 × 24 (merged), 6 × 16 (agrees, the text's "six"), 2 × 8. The seed's "2 × 24"
  is the value itself (two regions touching at the origin). The "0: 2 points" we do not find.
- **(2−√22)/6.** Agrees at the value (1 × 24, 4 × 16, 2 × 8, 1 × 0).
- **0.** Just before 0 (our (−0.448, 0)): 1 × 24, 4 × 16, **1** × 8, 1 × 0 — the seed's
  first 0-row says 2 × 8; at 0 itself we find 1 × 8 (agrees with the second 0-row and the
  text). The 8-region becomes connected immediately after (2−√22)/6 in our maps, not at 0.
"""


def write_doc(path: Path, rows, specials, figs, disc, numeric, resolution, births) -> None:
    by_a = {r['a']: r for r in rows}
    L = []
    L.append('# Bifurcation table of seed 000 §4, recomputed\n')
    L.append(
        'Generated by `tools/bifurcation_table.py` (do not edit by hand; the notes below are '
        'part of the script). Counts: `sat_equilibria_ros.core.maps.count_regions` — connected '
        'regions of the whole (b, c) plane (the square is sized to contain the existence disk '
        'b² + c² ≤ 13/3 − a², so no region is cut by it), 4-connected after one pixel of '
        'erosion (regions touching at a point count separately), components under 4 pixels '
        f'dropped; grid {resolution}² and, in brackets where it differs, {2 * resolution - 1}². '
        'Isolated points and other measure-zero sets are not regions; they are listed from '
        'the exact solver (`sat_equilibria_ros.core.solve.solve`).\n'
    )
    L.append('## The table\n')
    L.append(
        '“seed” = the printed table (n = n regions, “n points” = n isolated points, — = none); '
        '“at a” = this code at exactly that a; “just past a” = this code on the open interval '
        'from a to the next listed value (at its midpoint, given), where the picture is generic.\n'
    )
    L.append(
        '| a | ≈ | seed 24 / 16 / 8 / 0 | at a: 24 / 16 / 8 / 0 | '
        'just past a (at) : 24 / 16 / 8 / 0 |'
    )
    L.append('|---|---|---|---|---|')

    def cell(d1, d2):
        parts = []
        for k in (24, 16, 8, 0):
            s = str(d1[k]) if d1[k] else '—'
            if d2[k] != d1[k]:
                s += f' [{d2[k] if d2[k] else "—"}]'
            parts.append(s)
        return ' / '.join(parts)

    for label, a, seed in SEED_TABLE:
        r = by_a[a]
        s = ' / '.join(seed[k] for k in (24, 16, 8, 0))
        L.append(
            f'| {label} | {a:+.4f} | {s} | {cell(r["exact"], r["exact2"])} | '
            f'({r["mid"]:+.4f}) {cell(r["after"], r["after2"])} |'
        )
    L.append('')
    L.append('Special points, exact solver (count, of which flagged degenerate):\n')
    L.append('| (a, b, c) | what | equilibria | degenerate |')
    L.append('|---|---|---|---|')
    for a, b, c, what, n, ndeg in specials:
        L.append(f'| ({a:.4f}, {b:.4f}, {c:.4f}) | {what} | {n} | {ndeg} |')
    L.append('')
    if births:
        L.append(
            'Where new regions are born (centres of the components of that class just past a):\n'
        )
        for text, pts in births:
            L.append(f'- {text}: ' + ', '.join(f'(b, c) ≈ ({b:+.3f}, {c:+.3f})' for b, c in pts))
        L.append('')
    L.append(NOTES_TEXT)
    L.append('## Figures\n')
    L.append(
        'Seed Figs. 1–8 redrawn (b vertical, c horizontal, dashed: the existence circle '
        'b² + c² = 13/3 − a²; region counts of each picture in brackets):\n'
    )
    for n, label, _a, res, name in figs:
        L.append(
            f'- Fig. {n}, a = {label}: `docs/maps/{name}` '
            f'({" / ".join(str(res[k]) for k in (24, 16, 8, 0))})'
        )
    L.append('- zooms on the star near b = c ≈ 1.07: `docs/maps/zoom_star_*.png`\n')
    L.append('## The discriminant factors P1 (3.3) and P2 (3.4)\n')
    L.append(
        'The printed P1 and P2 were transcribed into the script and compared with the '
        'discriminant (in x) of the re-derived sextic (docs/sextic_derivation.md), exactly, '
        'with sympy, on lines (b, c) = const with a free:\n'
    )
    L.append(
        '| line (b, c) | Disc factors (degree in a, multiplicity) | '
        'printed: P1 ∝ squared factor, P2 ∝ simple factor, Disc/((a²−b²)⁶P1²P2) const | '
        'corrected: same |'
    )
    L.append('|---|---|---|---|')
    for rec in disc['lines']:
        pr = [
            rec[f'printed {k}']
            for k in ('P1 ∝ squared factor', 'P2 ∝ simple factor', 'Disc/((a²−b²)⁶P1²P2) constant')
        ]
        co = [
            rec[f'corrected {k}']
            for k in ('P1 ∝ squared factor', 'P2 ∝ simple factor', 'Disc/((a²−b²)⁶P1²P2) constant')
        ]
        L.append(
            f'| ({rec["b"]}, {rec["c"]}) | {rec["factors"]} | '
            f'{", ".join(map(str, pr))} | {", ".join(map(str, co))} |'
        )
    L.append('')
    L.append(
        'Symmetry (the fold surface P2 = 0 is intrinsic and must be invariant under every '
        'permutation of (a, b, c); the sextic in a33² singles out axis 3, so P1 need only be '
        'a ↔ b symmetric):\n'
    )
    L.append('| polynomial | a↔b | b↔c | a↔c |')
    L.append('|---|---|---|---|')
    for name, d in disc['sym'].items():
        L.append(f'| {name} | {d["a↔b"]} | {d["b↔c"]} | {d["a↔c"]} |')
    L.append('')
    L.append(
        'Numerically, on fold points found by bisection of classify_batch between grid points '
        'of different counts (a = −3/2, −1, −1/2, 0), |P| / Σ|terms of P| (max and median on '
        'the folds; median on random points for scale):\n'
    )
    L.append('| polynomial | max on folds | median on folds | median on random points |')
    L.append('|---|---|---|---|')
    for name, (mx, med, rnd) in numeric.items():
        L.append(f'| {name} | {mx:.1e} | {med:.1e} | {rnd:.1e} |')
    L.append('')
    L.append(
        '**Result.** Two printed coefficients are wrong, one sign each; everything else in '
        '(3.2)–(3.4) is right:\n'
    )
    L.append(
        '- in P1, p₁,₁ = 7[49(b⁴ + c⁴) **−** 2b²c²(12c² − 6b² − 1)] must read '
        '7[49(b⁴ + c⁴) **+** 2b²c²(12c² − 6b² − 1)];'
    )
    L.append(
        '- in P2, p₂,₈ contains b²(**7456**c⁸ + 522288c⁶ − …), which must read '
        'b²(**−7456**c⁸ + 522288c⁶ − …) (the mirror term b⁸c²(… − 7456) is printed right; '
        'with the fix P2 is invariant under all permutations of a, b, c, as the fold surface '
        'must be, and the printed one is not even b ↔ c symmetric).'
    )
    L.append(
        '- with both fixes Disc_x P = const · (a² − b²)⁶ P1² P2 exactly on every test line '
        '(the factorization (3.2) itself is right); the corrected P2 vanishes on the fold '
        'points of the maps to rounding, the printed one does not (table above). P1 does not '
        'vanish on the folds: as the seed says, P1 = 0 (two different equilibria with the same '
        'a33²) does not change the count.\n'
    )
    path.write_text('\n'.join(L) + '\n', encoding='utf-8')


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--resolution', type=int, default=1201)
    ap.add_argument(
        '--quick', action='store_true', help='resolution 601, no doubled-resolution check'
    )
    ap.add_argument('--out', default=str(ROOT / 'docs' / 'bifurcation_table.md'))
    args = ap.parse_args(argv)
    res = 601 if args.quick else args.resolution
    t0 = time.time()
    print('discriminant check (sympy) ...', flush=True)
    disc = discriminant_check()
    numeric = numeric_fold_check(fold_points())
    for k, v in numeric.items():
        print(f'  {k}: max/median on folds {v[0]:.1e}/{v[1]:.1e}, random {v[2]:.1e}')
    print('region counts ...', flush=True)
    rows = region_table(res, check_double=not args.quick)
    specials = special_points()
    births = [
        (
            '16 on the interval after (−35+√193)/12 (a + 0.13, midway to −3/2)',
            birth_points((-35 + S193) / 12, 0.13, 16),
        ),
        ('24 just past a = −7/6 (a + 0.003)', birth_points(-7 / 6, 0.003, 24)),
        (
            '0 (bounded holes) just past a = −1 (a + 0.05)',
            [p for p in birth_points(-1.0, 0.05, 0) if math.hypot(*p) < 1.6],
        ),
    ]
    print('figures ...', flush=True)
    figs = draw_figures(ROOT / 'docs' / 'maps', 801)
    write_doc(Path(args.out), rows, specials, figs, disc, numeric, res, births)
    print(f'wrote {args.out} in {time.time() - t0:.0f} s')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
