# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
solve/batch.py: point i of the batch is the scalar solver's answer for point i.

The same count, the same DCMs (1e-10, same order), the same degenerate flags — on random points and
on the special sets where the scalar solver takes its rare branches; and the count equals
``regions.classify_batch``'s.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from sat_equilibria_ros.core.regions import classify_batch, project_to_fold
from sat_equilibria_ros.core.solve import solve
from sat_equilibria_ros.core.solve.batch import solve_batch
from sat_equilibria_ros.core.solve.spectral import TORQUE_NORM2_MAX, TrigPolynomial


def assert_same_as_scalar(P: np.ndarray) -> None:
    batch = solve_batch(P[:, 0], P[:, 1], P[:, 2])
    assert np.array_equal(batch.count, classify_batch(P[:, 0], P[:, 1], P[:, 2]))
    dcm = batch.dcm()
    for i, p in enumerate(P):
        ref = solve(*p)
        n = ref.count
        assert batch.count[i] == n, (p.tolist(), n, batch.count[i])
        assert np.all(np.isnan(dcm[i, n:]))
        if n:
            assert np.abs(dcm[i, :n] - ref.dcm).max() <= 1e-10, p.tolist()
            assert np.array_equal(batch.degenerate[i, :n], ref.degenerate), p.tolist()
            assert np.allclose(
                np.repeat(batch.residual[i, : n // 4], 4), ref.residual, rtol=0, atol=1e-13
            )
            one = batch.point(i)
            assert one.count == n and np.array_equal(one.dcm, dcm[i, :n]) and one.quadruples


def test_random_points_inside_and_beyond_the_existence_bound():
    rng = np.random.default_rng(2026)
    assert_same_as_scalar(rng.uniform(-2.2, 2.2, (4000, 3)))


def test_small_and_large_torques():
    rng = np.random.default_rng(5)
    P = np.concatenate(
        [
            rng.normal(scale=1e-3, size=(300, 3)),
            rng.normal(scale=1e-8, size=(100, 3)),
            rng.normal(scale=1e3, size=(50, 3)),
            np.array([[1e120, 0, 0], [0, -1e150, 1.0]]),
        ]
    )
    assert_same_as_scalar(P)


def special_points() -> np.ndarray:
    """
    Return the special points (a, b, c) listed below.

    Zero torque, the axes (with the bifurcation values 1/2, 3/2, 2 of seed 000 on them),
    the principal planes, |a| = |b| = |c|, the bound sphere a² + b² + c² = 13/3, the
    Cardano breakdown near it (tiny ρ), and points on fold surfaces.
    """
    pts = [[0.0, 0.0, 0.0]]
    for k in range(3):
        for v in (
            0.1,
            0.5,
            0.5 - 1e-9,
            0.5 + 1e-9,
            1.0,
            1.5,
            1.5 + 1e-9,
            2.0,
            2.0 - 1e-12,
            2.05,
            2.5,
        ):
            for sgn in (1.0, -1.0):
                p = [0.0, 0.0, 0.0]
                p[k] = sgn * v
                pts.append(p)
    rng = np.random.default_rng(11)
    for k in range(3):
        for _ in range(40):
            p = rng.uniform(-1.5, 1.5, 3)
            p[k] = 0.0
            pts.append(p.tolist())
    for v in np.linspace(0.05, 1.2, 15):
        pts += [[v, v, v], [v, -v, v], [-v, v, 0.0], [v, v, -v]]
    r = math.sqrt(TORQUE_NORM2_MAX)
    for d in rng.normal(size=(40, 3)):
        u = d / np.linalg.norm(d)
        for f in (1.0, 1.0 - 1e-15, 1.0 - 1e-9, 1.0 - 1e-7, 1.0 + 1e-9):
            pts.append((u * r * f).tolist())
    # on folds: project random points onto the fold surface of one of their critical points
    for p0 in rng.uniform(-1.0, 1.0, (60, 3)):
        crit = TrigPolynomial.from_abc(*p0).critical_points()
        if crit:
            found = project_to_fold(p0, crit[0])
            if found is not None:
                pts.append(list(found[0]))
    return np.array(pts, dtype=float)


def test_special_sets_and_folds():
    P = special_points()
    assert len(P) > 450
    assert_same_as_scalar(P)
    # the fold points are reported merged by both (this is what the set is for)
    assert solve_batch(*P.T).degenerate.any()


def test_broadcasting_chunks_progress_and_input_errors():
    seen = []
    b = solve_batch(
        np.linspace(-1, 1, 7)[:, None],
        0.2,
        np.zeros((1, 3)),
        chunk=5,
        progress=lambda done, total: seen.append((done, total)),
    )
    assert len(b) == 21 and seen == [(5, 21), (10, 21), (15, 21), (20, 21), (21, 21)]
    ref = [solve(x, 0.2, 0.0).count for x in np.linspace(-1, 1, 7) for _ in range(3)]
    assert b.count.tolist() == ref
    with pytest.raises(ValueError):
        solve_batch([0.1, math.nan], 0.0, 0.0)
    empty = solve_batch(np.empty(0), np.empty(0), np.empty(0))
    assert len(empty) == 0 and empty.dcm().shape == (0, 24, 3, 3)
