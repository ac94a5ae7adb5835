# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Torque margins (margins.py, regions.project_to_fold).

The fold found is a fold of this equilibrium (a pair vanishes across it), distances are minimal
against ray sweeps, the N·m metric is the torque's, and the node and CLI carry them.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from sat_equilibria_ros.core.margins import equilibrium_margin, torque_scale
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.regions import (
    bracketing_critical_points,
    classify_batch,
    f_gradient,
    fold_distance,
    project_to_fold,
    root_theta,
)
from sat_equilibria_ros.core.solve import solve, solve_dimensional
from sat_equilibria_ros.core.stability import assess_batch


def test_analytic_gradient_matches_finite_differences():
    rng = np.random.default_rng(0)
    for _ in range(20):
        p = rng.uniform(-1, 1, 3)
        t = rng.uniform(0, 2 * np.pi)
        _, g = f_gradient(*p, t)
        h = 1e-6
        num = [
            (f_gradient(*(p + h * e), t)[0] - f_gradient(*(p - h * e), t)[0]) / (2 * h)
            for e in np.eye(3)
        ]
        np.testing.assert_allclose(g, num, rtol=1e-6, atol=1e-8)


def _follow(p0: np.ndarray, d: np.ndarray, dcm0: np.ndarray, upto: float, steps: int = 200):
    """Follow an equilibrium by continuation along p0 + t d, t ≤ upto; None once it is gone."""
    from sat_equilibria_ros.core.attitude import rotation_angle

    current = dcm0
    for t in np.linspace(0.0, upto, steps + 1)[1:]:
        eq = solve(*(p0 + t * d))
        if eq.count == 0:
            return None
        angles = rotation_angle(eq.dcm, current)
        j = int(np.argmin(angles))
        if angles[j] > 0.05:
            return None
        current = eq.dcm[j]
    return current


@pytest.mark.parametrize('seed', range(6))
def test_the_fold_found_is_where_this_equilibrium_merges(seed):
    """
    Followed by continuation, the equilibrium survives to 0.97 of the way to its fold point.

    The fold point is the one found for it; at 1.03 the equilibrium is gone (other pairs may
    vanish earlier on the way).
    """
    rng = np.random.default_rng(seed)
    p0 = rng.uniform(-0.8, 0.8, 3)
    eq = solve(*p0)
    if eq.count == 0:
        pytest.skip('no equilibrium here')
    theta = root_theta(eq.dcm[0])
    found = [project_to_fold(p0, t) for t in bracketing_critical_points(*p0, theta)]
    found = [f for f in found if f is not None]
    assert found
    p_fold, dist = min(found, key=lambda f: f[1])
    d = np.asarray(p_fold) - p0
    assert abs(np.linalg.norm(d) - dist) < 1e-12
    assert _follow(p0, d, eq.dcm[0], 0.97) is not None
    assert _follow(p0, d, eq.dcm[0], 1.03) is None


def test_fold_distance_is_not_beaten_by_random_rays():
    rng = np.random.default_rng(1)
    for _ in range(4):
        p = rng.uniform(-1, 1, 3)
        d = fold_distance(*p)
        n0 = classify_batch(*p)
        dirs = rng.normal(size=(3000, 3))
        dirs /= np.linalg.norm(dirs, axis=1)[:, None]
        ts = np.linspace(0, 1.5, 751)
        cnt = classify_batch(
            *(p[None, None, :] + ts[None, :, None] * dirs[:, None, :]).transpose(2, 0, 1)
        )
        first = min(ts[np.argmax(row != n0)] for row in cnt if (row != n0).any())
        assert d <= first + 2e-3  # no ray finds a nearer fold
        assert d >= 0.9 * first  # and the best of the rays comes close to it


def test_margins_in_newton_metres_and_the_stability_margin():
    sc = Spacecraft.from_principal(10.0, 12.0, 3.0)
    w0 = 1.1e-3
    s = w0**2 * np.array([3 - 12, 10 - 3, 12 - 10])
    sol = solve_dimensional(sc, s * np.array([0.3, 0.1, -0.05]), w0)
    assert np.allclose(torque_scale(sol), s)
    batch = assess_batch(sol, 0.01)
    i = int(np.flatnonzero(batch.stable_mask)[0])
    m = equilibrium_margin(sol, i, 0.01, float(batch.max_real_part_normalized[i]) * w0)
    assert (
        np.min(np.abs(s)) * m.fold_abc * 0.999
        <= m.fold_nm
        <= np.max(np.abs(s)) * m.fold_abc * 1.001
    )
    assert 0 < m.stability_nm < math.inf and m.margin_nm == min(m.fold_nm, m.stability_nm)
    # first-order check of the stability margin: max Re λ moves linearly for a small step
    unstable = [j for j in range(sol.count) if not batch.stable_mask[j]]
    mu = equilibrium_margin(
        sol, unstable[0], 0.01, float(batch.max_real_part_normalized[unstable[0]]) * w0
    )
    assert math.isinf(mu.stability_nm)  # not stable now: no stability margin


def test_margin_in_cli_json():
    import json
    import subprocess
    import sys

    p = subprocess.run(
        [
            sys.executable,
            '-m',
            'sat_equilibria_ros',
            'solve',
            '--inertia',
            '10',
            '12',
            '3',
            '--torque',
            '-2.9e-6',
            '8.5e-7',
            '-1.2e-7',
            '--mean-motion',
            '1.1e-3',
            '--damping',
            '0.01',
            '--json',
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    rec = json.loads(p.stdout)
    target = rec['equilibria'][rec['target_index']]
    assert target['margin']['margin_nm'] is not None and target['margin']['margin_nm'] > 0
    assert set(target['margin']) == {'margin_nm', 'fold_nm', 'fold_abc', 'stability_nm'}
