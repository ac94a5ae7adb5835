# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Region maps (maps.py) and the existence bound (docs/existence_bound.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sat_equilibria_ros.core.maps import count_regions, draw_map, draw_torque_map, region_map
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.regions import classify_batch
from sat_equilibria_ros.core.solve import solve

S193, S22 = math.sqrt(193), math.sqrt(22)
FIGURE_VALUES = [(-35 + S193) / 12, -1.5, -1.0, -2 / 3, -0.5, -0.495, (2 - S22) / 6, 0.0]


@pytest.mark.parametrize('a', FIGURE_VALUES)
def test_figure_maps_are_drawn_and_not_trivial(a, tmp_path):
    png = tmp_path / 'map.png'
    regions = draw_map(a, str(png), extent=2.2, resolution=151)
    assert png.stat().st_size > 5000
    assert regions[0] >= 1 and regions[8] >= 1  # always a region without and one with 8
    _, _, counts = region_map(a, 2.2, 151)
    assert {0, 8} <= set(np.unique(counts).tolist())
    if a > -1.7:
        assert 16 in set(np.unique(counts).tolist())


def test_region_map_orientation_and_solver_agreement():
    b, c, counts = region_map(-1.0, 2.0, 41)
    assert counts.shape == (41, 41) and b[20] == 0.0 and c[20] == 0.0
    rng = np.random.default_rng(0)
    for i, j in rng.integers(0, 41, (30, 2)):
        assert counts[i, j] == solve(-1.0, b[i], c[j]).count  # rows b, columns c


@pytest.mark.parametrize(
    'a, expected',
    [
        (-1.5, {24: 0, 16: 2, 8: 2, 0: 1}),  # the seed's row −3/2: lenses meet at b = c = 0
        (-1.6295, {24: 0, 16: 2, 8: 1, 0: 1}),  # between (−35+√193)/12 and −3/2
        (0.0, {24: 1, 16: 4, 8: 1, 0: 1}),  # Fig. 8 / the seed's second row for a = 0
        (-0.2242, {24: 1, 16: 4, 8: 1, 0: 1}),
    ],
)
def test_count_regions_matches_the_table(a, expected):
    assert count_regions(a, resolution=601) == expected


def test_count_regions_is_symmetric_in_a():
    """A → −a mirrors the picture (b → −b): the region counts are the same."""
    assert count_regions(0.3, resolution=401) == count_regions(-0.3, resolution=401)


def test_minus_two_is_a_single_point_with_four_degenerate_equilibria():
    s = solve(-2.0, 0.0, 0.0)
    assert s.count == 4 and s.degenerate.all()
    assert count_regions(-2.0, resolution=301) == {24: 0, 16: 0, 8: 0, 0: 1}
    assert solve(-2.0, 1e-3, 0.0).count == 0 and solve(-1.99, 0.0, 0.0).count == 8


def test_torque_map_uses_the_dimensionless_torque(tmp_path):
    sc = Spacecraft.from_principal(10.0, 12.0, 3.0)
    n = 1.1e-3
    png = tmp_path / 't.png'
    scale = n * n * 9.0  # |C − B| ω0²: a = Tx / (ω0² (C − B))
    regions = draw_torque_map(
        sc,
        n,
        [0.0, 0.0, 0.0],
        axes=(0, 1),
        extent_nm=2.5 * scale,
        out_png=str(png),
        resolution=121,
    )
    assert png.stat().st_size > 5000 and regions[24] >= 1 and regions[0] >= 1
    from sat_equilibria_ros.core.maps import torque_grid_abc

    u, v, a, b, c = torque_grid_abc(sc, n, [0.0, 0.0, 1e-7], (0, 1), scale, 5)
    ref = sc.dimensionless_torque(np.array([u[4], v[0], 1e-7]), n)
    np.testing.assert_allclose((a[0, 4], b[0, 4], c[0, 4]), ref, rtol=1e-12)


# ------------------------------------------------------------------ existence bound


def test_nothing_exists_beyond_13_over_3():
    rng = np.random.default_rng(7)
    d = rng.normal(size=(200_000, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    r = math.sqrt(13 / 3) * (1 + rng.uniform(1e-9, 0.3, (len(d), 1)))
    P = d * r
    assert not classify_batch(P[:, 0], P[:, 1], P[:, 2]).any()
    inside = d * math.sqrt(13 / 3) * rng.uniform(0, 1, (len(d), 1))
    assert classify_batch(inside[:, 0], inside[:, 1], inside[:, 2]).any()


def test_the_sphere_bound_is_attained():
    a = b = math.sqrt(7) / 3
    c = -5 / 3
    assert abs(a * a + b * b + c * c - 13 / 3) < 1e-15
    s = solve(a, b, c)
    assert s.count == 4 and s.degenerate.all() and s.residual.max() < 1e-10
    assert solve(1.0001 * a, 1.0001 * b, 1.0001 * c).count == 0


def test_pairwise_bound_four_holds_and_is_attained():
    rng = np.random.default_rng(11)
    P = rng.uniform(-2.1, 2.1, (400_000, 3))
    n = classify_batch(P[:, 0], P[:, 1], P[:, 2])
    E = P[n > 0]
    for i, j in ((0, 1), (0, 2), (1, 2)):
        assert (E[:, i] ** 2 + E[:, j] ** 2).max() <= 4.0 + 1e-12
    for abc in ((2.0, 0.0, 0.0), (0.0, -2.0, 0.0), (0.0, 0.0, 2.0)):
        assert solve(*abc).count == 4  # a² + b² = 4 (resp. a²+c², b²+c²) with equilibria
