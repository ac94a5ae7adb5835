# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Region classification (regions.py).

The vectorized count equals the certified scalar solver everywhere, special sets and folds
included; distance to a fold.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from sat_equilibria_ros.core.regions import classify_batch, fold_distance, region_label
from sat_equilibria_ros.core.solve import solve


def test_batch_count_equals_the_scalar_solver_on_random_points():
    rng = np.random.default_rng(42)
    P = rng.uniform(-2.2, 2.2, (20000, 3))
    n = classify_batch(P[:, 0], P[:, 1], P[:, 2])
    ref = np.array([solve(*p).count for p in P])
    np.testing.assert_array_equal(n, ref)
    assert set(np.unique(n)) == {0, 8, 16, 24}


SPECIAL = [
    (0, 0, 0),
    (0.5, 0, 0),
    (-2, 0, 0),
    (1.5, 0, 0),
    (0, 1.5, 0),
    (0, 0, -0.5),
    (1, 1, -1),
    (-1, -1, -1),
    (2 / 3, 2 / 3, -2 / 3),
    (0.3, 0.3, 0.1),
    (0.3, -0.3, 0.1),
    (0, 0.2, -0.3),
    (0.4, 0, 0.7),
    (math.sqrt(7) / 3, math.sqrt(7) / 3, -5 / 3),
    (2.1, 0, 0),
]


@pytest.mark.parametrize('abc', SPECIAL)
def test_batch_count_equals_the_scalar_solver_on_special_sets(abc):
    assert int(classify_batch(*abc)) == solve(*abc).count


def test_beyond_the_bound_nothing_exists_even_where_70_27_plus_2abc_vanishes():
    """Regression: ρ² < 0 with F0 = 0 once looked like a point of the bound."""
    a = b = 1.5
    c = -35.0 / 27.0 / (a * b)
    assert a * a + b * b + c * c > 13.0 / 3.0
    assert solve(a, b, c).count == 0 and int(classify_batch(a, b, c)) == 0


def test_batch_shapes_and_progress():
    seen = []
    out = classify_batch(
        np.zeros((3, 4)),
        0.1,
        np.linspace(-1, 1, 4),
        chunk=5,
        progress=lambda d, t: seen.append((d, t)),
    )
    assert out.shape == (3, 4)
    assert seen[-1] == (12, 12)


@pytest.mark.parametrize('a, fold', [(0.3, 0.5), (0.45, 0.5), (1.0, 1.5), (1.8, 2.0)])
def test_fold_distance_on_the_principal_axis(a, fold):
    """
    Along x the folds are |a| = 1/2, 3/2, 2.

    The first-order estimate is close to exact (it may see a nearer fold off the axis, never a
    farther one by much).
    """
    d = fold_distance(a, 0.0, 0.0)
    assert d <= (fold - a) * 1.05


def test_region_labels():
    assert region_label(24, False) == 'R24' and region_label(20, True) == 'fold'


def test_boundary_distance_sees_where_new_equilibria_are_born():
    """Review finding: 8 → 16 within 0.005 of this point, a birth the projection cannot see."""
    from sat_equilibria_ros.core.regions import boundary_distance

    p = (0.80014, 1.13612, -1.27168)
    assert boundary_distance(*p) <= 0.01
    assert math.isnan(boundary_distance(2.1, 0.0, 0.0))  # beyond the bound: no region boundary
    assert (
        boundary_distance(0.0, 0.0, 0.0) == math.inf
    )  # nothing within 0.25 (the nearest fold is 0.5 away)


def test_fold_distance_has_a_lower_bound_too():
    """Sampled: no count change strictly inside the reported fold distance (along 2000 rays)."""
    rng = np.random.default_rng(8)
    dirs = rng.normal(size=(2000, 3))
    dirs /= np.linalg.norm(dirs, axis=1)[:, None]
    for a in (0.3, 1.0, 1.8):
        d = fold_distance(a, 0.0, 0.0)
        pts = np.array([a, 0.0, 0.0]) + 0.97 * d * dirs
        assert np.all(classify_batch(*pts.T) == classify_batch(a, 0.0, 0.0))


@pytest.mark.parametrize('sign', [(1, 1, 1), (-1, -1, 1), (-1, 1, -1), (1, -1, -1)])
@pytest.mark.parametrize('perm', [(0, 1, 2), (2, 0, 1), (1, 2, 0)])
@pytest.mark.parametrize('eps', [0.0, 1e-15, -1e-15, -1e-14, -1e-12, 1e-14])
def test_on_and_near_the_bound_scalar_and_batch_agree(sign, perm, eps):
    """
    Review finding.

    Points of the bound 13/3 (the curve abc = −35/27) and just inside or outside it, all
    permutations and sign pairs: one rule for both counts.
    """
    base = (
        np.array([math.sqrt(7) / 3, math.sqrt(7) / 3, -5 / 3])[list(perm)]
        * np.array(sign)
        * (1 + eps)
    )
    n = solve(*base).count
    assert n == int(classify_batch(*base))
    if eps == 0.0:
        assert n == 4


def test_engine_reuses_the_boundary_distance_only_where_it_cannot_matter():
    """1-Lipschitz reuse: never reports OK where a fresh search would say WARN."""
    from sat_equilibria_ros.advisor.engine import AdvisorEngine, EngineConfig
    from sat_equilibria_ros.core.regions import boundary_distance

    cfg = EngineConfig(mean_motion=1e-3)
    e = AdvisorEngine(cfg)
    rng = np.random.default_rng(4)
    p = np.array([0.40, 0.0, 0.0])  # walking towards the fold |a| = 1/2 and across it
    warned = reused = 0
    for _ in range(80):
        p = p + np.array([0.0025, 0.0, 0.0]) + rng.normal(size=3) * 0.002
        before = e._boundary
        got = e._boundary_distance(p, cfg)
        reused += e._boundary is before
        fresh = boundary_distance(*p)
        if fresh < 0.02:
            warned += 1
            assert got < 0.02  # a reused value never hides a WARN
        if math.isfinite(fresh) and math.isfinite(got):
            assert abs(got - fresh) <= 0.34 * max(fresh, got) + 1e-9
    assert warned > 5 and reused > 5  # both branches were exercised
