# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
solve(a, b, c) against the independent oracles.

Msolve (exact real root isolation of (2.1)+(2.2) in the six direction cosines) and multistart least
squares.

Every point is compared as a set of DCMs, one-to-one.  The special sets named in the
issue are here: torque along a principal axis, in a principal plane, |a| = |b|, a = 0,
zero torque, fold thresholds (double roots), points where every root is double, and
torques beyond the existence bound.
"""

from __future__ import annotations

from fractions import Fraction as F
import random

import pytest
from sat_equilibria_ros.core.solve import solve

from ..helpers import same_dcm_sets
from ..oracles.msolve_oracle import msolve_real_solutions, solutions_to_dcm
from ..oracles.multistart import multistart_equilibria


def _rational(rng: random.Random, lo: float, hi: float) -> F:
    q = rng.randint(2, 23)
    return F(rng.randint(int(lo * q), int(hi * q)), q)


def _generic(n: int, seed: int) -> list[tuple[F, F, F]]:
    rng = random.Random(seed)
    return [
        tuple(_rational(rng, -1.4, 1.4) for _ in range(3)) for _ in range(n)  # type: ignore[misc]
    ]


GENERIC = _generic(30, 1000)

SPECIAL = [
    (F(0), F(0), F(0)),  # zero torque
    (F(3, 10), F(0), F(0)),
    (F(-1, 2), F(0), F(0)),  # along x; |a| = 1/2 is a fold
    (F(0), F(-3, 2), F(0)),
    (F(0), F(0), F(2)),  # along y, z at the folds 3/2, 2
    (F(0), F(7, 4), F(0)),
    (F(0), F(0), F(-5, 2)),
    (F(3, 10), F(-1, 5), F(0)),
    (F(-7, 10), F(2, 5), F(0)),  # principal planes
    (F(0), F(4, 5), F(-3, 5)),
    (F(6, 5), F(0), F(1, 2)),
    (F(3, 10), F(3, 10), F(1, 5)),
    (F(1, 2), F(-1, 2), F(-3, 5)),  # |a| = |b|
    (F(-1, 2), F(-1, 2), F(1, 3)),
    (F(2, 5), F(1, 3), F(2, 5)),  # and a = c
    (F(1), F(1), F(-1)),
    (F(-1), F(-1), F(-1)),  # every root double
    (F(2, 3), F(2, 3), F(-2, 3)),
    (F(0), F(3, 10), F(1, 5)),
    (F(0), F(-1, 2), F(2, 3)),  # a = 0
    (F(-35, 39), F(1, 2), F(1, 2)),
    (F(-7, 6), F(1, 3), F(-1, 3)),  # bifurcation values of a
    (F(2), F(1), F(0)),
    (F(3, 2), F(3, 2), F(1)),  # beyond the bound
]


def _compare_with_msolve(abc: tuple[F, F, F], atol: float) -> None:
    ref = solutions_to_dcm(msolve_real_solutions(*abc))
    eq = solve(*map(float, abc))
    assert eq.count == len(ref), f'{abc}: solver {eq.count}, msolve {len(ref)}'
    assert same_dcm_sets(eq.dcm, ref, atol=atol)
    assert eq.count == 0 or eq.residual.max() < 1e-10


@pytest.mark.parametrize('abc', GENERIC, ids=lambda p: ','.join(map(str, p)))
def test_generic_points_match_msolve(abc):
    _compare_with_msolve(abc, atol=1e-9)


@pytest.mark.parametrize('abc', SPECIAL, ids=lambda p: ','.join(map(str, p)))
def test_special_sets_match_msolve(abc):
    # double roots are only determined to ~√eps by any floating-point method
    _compare_with_msolve(abc, atol=1e-6)


def test_generic_counts_cover_every_region():
    counts = {solve(*map(float, p)).count for p in GENERIC}
    assert counts == {0, 8, 16, 24}


@pytest.mark.parametrize(
    'abc',
    [
        (0.31, -0.27, 0.0),
        (0.0, 0.0, 1.2),
        (0.4, 0.4, 0.9),
        (-1.1, 0.35, 0.62),
        (0.2, -0.2, 0.2),
        (1e-9, 0.5, -0.3),
    ],
)
def test_multistart_finds_nothing_the_solver_misses(abc):
    """Independent numerics at floating-point (non-rational) points, special sets included."""
    ref = multistart_equilibria(*abc, n_starts=300, seed=1)
    eq = solve(*abc)
    assert same_dcm_sets(eq.dcm, ref, atol=1e-7)


def test_counts_on_random_special_set_sweeps_match_msolve():
    """Random rationals on c = 0, b = c = 0, a = ±b and a = 0 (40 points)."""
    rng = random.Random(77)
    for k in range(40):
        a, b, c = (_rational(rng, -1.6, 1.6) for _ in range(3))
        kind = k % 5
        if kind == 0:
            c = F(0)
        elif kind == 1:
            b = c = F(0)
        elif kind == 2:
            b = a
        elif kind == 3:
            b = -a
        else:
            a = F(0)
        ref = msolve_real_solutions(a, b, c)
        assert solve(float(a), float(b), float(c)).count == len(ref), (a, b, c)
