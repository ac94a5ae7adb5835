"""Region classification (regions.py): the vectorized count equals the certified scalar
solver everywhere, special sets and folds included; distance to a fold."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sat_equilibria_ros.regions import classify_batch, fold_distance, region_label
from sat_equilibria_ros.solve import solve


def test_batch_count_equals_the_scalar_solver_on_random_points():
    rng = np.random.default_rng(42)
    P = rng.uniform(-2.2, 2.2, (20000, 3))
    n = classify_batch(P[:, 0], P[:, 1], P[:, 2])
    ref = np.array([solve(*p).count for p in P])
    np.testing.assert_array_equal(n, ref)
    assert set(np.unique(n)) == {0, 8, 16, 24}


SPECIAL = [(0, 0, 0), (0.5, 0, 0), (-2, 0, 0), (1.5, 0, 0), (0, 1.5, 0), (0, 0, -0.5), (1, 1, -1), (-1, -1, -1),
           (2 / 3, 2 / 3, -2 / 3), (0.3, 0.3, 0.1), (0.3, -0.3, 0.1), (0, 0.2, -0.3), (0.4, 0, 0.7),
           (math.sqrt(7) / 3, math.sqrt(7) / 3, -5 / 3), (2.1, 0, 0)]


@pytest.mark.parametrize("abc", SPECIAL)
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
    out = classify_batch(np.zeros((3, 4)), 0.1, np.linspace(-1, 1, 4), chunk=5, progress=lambda d, t: seen.append((d, t)))
    assert out.shape == (3, 4)
    assert seen[-1] == (12, 12)


@pytest.mark.parametrize("a, fold", [(0.3, 0.5), (0.45, 0.5), (1.0, 1.5), (1.8, 2.0)])
def test_fold_distance_on_the_principal_axis(a, fold):
    """Along x the folds are |a| = 1/2, 3/2, 2; the first-order estimate is close to exact
    (it may see a nearer fold off the axis, never a farther one by much)."""
    d = fold_distance(a, 0.0, 0.0)
    assert d <= (fold - a) * 1.05


def test_region_labels():
    assert region_label(24, False) == "R24" and region_label(20, True) == "fold"
