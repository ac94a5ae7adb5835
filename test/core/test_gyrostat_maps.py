# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 13: the sweep API and the gyrostat region maps.

Both are checked against the scalar solver point by point.
"""

from __future__ import annotations

import numpy as np
import pytest
from sat_equilibria_ros.core.environment import TidalEnvironment
from sat_equilibria_ros.core.gyrostat import solve_gyrostat
from sat_equilibria_ros.core.gyrostat.maps import draw_gyrostat_map, gyrostat_map
from sat_equilibria_ros.core.gyrostat.sweep import solve_gyrostat_many
from sat_equilibria_ros.core.libration import MEAN_MOTION_EARTH_MOON, MU_EARTH_MOON
from sat_equilibria_ros.core.model import Spacecraft

SC = Spacecraft.from_principal(10.0, 12.0, 3.0)
ENV = TidalEnvironment.circular(1.1e-3)
UNIT = 1.1e-3 * 25.0 / 3.0  # ω0 Ī: κ = 1


def test_sweep_along_a_line_equals_the_scalar_solver():
    """
    A line through every fold (8 → 12 → 16 → 20 → 24 and back).

    Per point the count, the certificates and the equilibria of the warm sweep equal independent
    cold solves.
    """
    t = np.linspace(-4.5, 4.5, 31) + 0.0123
    K = np.stack([t, 0.8 * t, 0.0 * t], axis=1) * UNIT
    sweep = solve_gyrostat_many(SC, K, ENV, torques=[1e-9, 0.0, 0.0], keep_solutions=True)
    assert len(sweep) == 31 and sweep.complete.all()
    assert set(sweep.count.tolist()) == {8, 12, 16, 20, 24}
    for i, k in enumerate(K):
        ref = solve_gyrostat(SC, k, ENV, [1e-9, 0.0, 0.0])
        assert sweep.count[i] == ref.count and sweep.certified[i] == ref.report.certified
        got = sweep.solutions[i].equilibria.dcm
        d = np.abs(got[:, None] - ref.equilibria.dcm[None]).max(axis=(2, 3))
        assert d.min(axis=1).max() < 1e-9
    cold = solve_gyrostat_many(SC, K, ENV, torques=[1e-9, 0.0, 0.0], warm=False)
    assert np.array_equal(cold.count, sweep.count) and sweep.steps.sum() < cold.steps.sum()


def test_sweep_rejects_a_bad_shape():
    with pytest.raises(ValueError, match=r'\(N, 3\)'):
        solve_gyrostat_many(SC, np.zeros((4, 2)), ENV)


@pytest.mark.parametrize('where', ['circular', 'L1', 'L4'])
def test_map_counts_along_a_line_equal_the_scalar_solver(where, tmp_path):
    env = (
        ENV
        if where == 'circular'
        else TidalEnvironment.libration(where, MU_EARTH_MOON, MEAN_MOTION_EARTH_MOON)
    )
    unit = env.q * env.mean_motion * 25.0 / 3.0
    gmap = gyrostat_map(
        SC,
        env,
        u_range=(-5 * unit, 5 * unit),
        v_range=(-3 * unit, 3 * unit),
        resolution=(13, 5),
        axes=(0, 2),
        fold_iterations=8,
    )
    assert gmap.count.shape == (5, 13) and gmap.complete.all()
    row = 3
    for c, u in enumerate(gmap.u):
        k = np.array([u, 0.0, gmap.v[row]])
        assert gmap.count[row, c] == solve_gyrostat(SC, k, env).count
    # every fold sits on a grid edge (one coordinate on the grid, the other strictly between two
    # neighbouring grid values), located to 2^-8 of the step or better (a second fold on one edge
    # is bisected on what is left of it), with the merging pair close
    assert len(gmap.folds) and (gmap.fold_counts[:, 0] != gmap.fold_counts[:, 1]).all()
    assert gmap.fold_gap.max() < 0.2 and (gmap.fold_bracket <= 2.0**-8 + 1e-12).all()
    for (fu, fv), (c0, c1) in zip(gmap.folds, gmap.fold_counts, strict=True):
        on_u, on_v = (
            np.isclose(gmap.u, fu, rtol=0, atol=1e-15).any(),
            np.isclose(gmap.v, fv, rtol=0, atol=1e-15).any(),
        )
        assert on_u != on_v
        free, grid = (fv, gmap.v) if on_u else (fu, gmap.u)
        assert grid[0] < free < grid[-1] and not np.isclose(grid, free, rtol=0, atol=1e-15).any()
        assert c0 % 4 == 0 and c1 % 4 == 0 and abs(int(c0) - int(c1)) == 4
    fr = gmap.fractions()
    assert abs(sum(fr.values()) - 1.0) < 1e-12
    draw_gyrostat_map(gmap, str(tmp_path / 'm.png'))
    assert (tmp_path / 'm.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_a_fold_is_where_the_count_changes():
    """Bisected fold points: just on either side the scalar solver gives the two counts."""
    gmap = gyrostat_map(
        SC,
        ENV,
        u_range=(0.0, 6 * UNIT),
        v_range=(0.0, 0.5 * UNIT),
        resolution=(7, 2),
        axes=(1, 0),
        fold_iterations=30,
    )
    step = gmap.u[1] - gmap.u[0]
    row_folds = [
        (f, c) for f, c in zip(gmap.folds, gmap.fold_counts, strict=True) if f[1] == gmap.v[0]
    ]
    assert row_folds
    for (fu, fv), (c0, c1) in row_folds:
        lo = solve_gyrostat(SC, [fv, fu - 1e-6 * step, 0.0], ENV).count
        hi = solve_gyrostat(SC, [fv, fu + 1e-6 * step, 0.0], ENV).count
        assert {lo, hi} == {int(c0), int(c1)}


def test_map_rejects_bad_axes():
    with pytest.raises(ValueError, match='two different body axes'):
        gyrostat_map(SC, ENV, u_range=(0, 1), v_range=(0, 1), resolution=3, axes=(1, 1))
