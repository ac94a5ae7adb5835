# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
stability_many.assess_many: one row per spacecraft equals assess_batch row by row.

Each row has its own inertia, orbital rate, damping and equilibrium; its largest Re λ matches
the eigenvalues of a finite-difference Jacobian of the full nonlinear equations (dynamics.rhs).
"""

from __future__ import annotations

import numpy as np
import pytest
from sat_equilibria_ros.core import kernels
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.solve import solve_dimensional
from sat_equilibria_ros.core.stability import assess_batch
from sat_equilibria_ros.core.stability_many import assess_many, VERDICTS

from .test_stability import fd_jacobian, random_problem, torque_of


def problems(seed: int, n_spacecraft: int):
    """(J, w0, D, R, T) rows: random spacecraft, torques, orbits, damping, every equilibrium."""
    rng = np.random.default_rng(seed)
    rows = []
    for k in range(n_spacecraft):
        J, P = random_problem(rng)
        sc = Spacecraft(J)
        w0 = float(rng.uniform(2e-4, 2e-3))
        T = P @ torque_of(*rng.uniform(-0.7, 0.7, 3), sc.principal_moments, w0)
        D = float(rng.choice([0.0, rng.uniform(0.05, 2.0) * w0 * np.abs(J).max()]))
        if k % 8 == 0:  # torque-free and undamped: the marginal Beletsky–Likins attitudes
            T, D = 0.0 * T, 0.0
        sol = solve_dimensional(sc, T, w0)
        rows += [(J, w0, D, R, T) for R in sol.equilibria.dcm]
    return rows


def test_rows_equal_assess_batch():
    rows = problems(1, 40)
    J, w0, D, R, _ = (np.array(v) for v in zip(*rows))
    many = assess_many(J, w0, R, D)
    verdicts = many.verdicts()
    for i, (Ji, wi, Di, Ri, _) in enumerate(rows):
        ref = assess_batch(Ri[None], Di, inertia=Ji, mean_motion=wi)
        assert verdicts[i] is ref.verdicts[0]
        assert abs(many.max_real_part_normalized[i] - ref.max_real_part_normalized[0]) <= 1e-9
    # the set exercises every decided verdict; on these ordinary problems (entries O(1)) the
    # error bound is far inside the band: nothing is undecided
    assert set(verdicts) == set(VERDICTS[:3])
    assert many.asymptotically_stable.sum() == sum(v is VERDICTS[0] for v in verdicts)


def test_max_real_part_matches_the_nonlinear_equations():
    rows = problems(2, 6)[::5]
    J, w0, D, R, _ = (np.array(v) for v in zip(*rows))
    many = assess_many(J, w0, R, D)
    for i, (Ji, wi, Di, Ri, Ti) in enumerate(rows):
        scale = np.diag([1.0, 1.0, 1.0, wi, wi, wi])
        A = np.linalg.inv(scale) @ fd_jacobian(Ji, Ti, wi, Ri, Di * np.eye(3)) @ scale / wi
        assert abs(np.linalg.eigvals(A).real.max() - many.max_real_part_normalized[i]) < 1e-6


def test_matrix_damping_scalar_orbit_and_empty():
    rows = problems(3, 5)
    J, _, _, R, _ = (np.array(v) for v in zip(*rows))
    D = np.eye(3) * 0.7 * 1e-3 * np.abs(J).max(axis=(1, 2))[:, None, None]
    a = assess_many(J, 1e-3, R, D)
    b = assess_many(J, np.full(len(R), 1e-3), R, np.abs(J).max(axis=(1, 2)) * 0.7e-3)
    assert np.allclose(a.max_real_part_normalized, b.max_real_part_normalized, rtol=0, atol=1e-12)
    assert len(assess_many(np.empty((0, 3, 3)), 1e-3, np.empty((0, 3, 3))).code) == 0


@pytest.mark.parametrize('numba', ['1', '0'])
def test_verdicts_only_equal_assess_batch_and_broadcast(numba, monkeypatch):
    """real_part=False (the certified Hurwitz test, then the eigenvalue bounds): same verdicts."""
    monkeypatch.setenv('SAT_EQUILIBRIA_NUMBA', numba)
    rows = problems(1, 40)
    J, w0, D, R, _ = (np.array(v) for v in zip(*rows))
    if numba == '1':
        kernels.load('hurwitz')  # loaded: the compiled kernel takes any batch of 512 or more
    many = assess_many(J, w0, R, D, real_part=False)
    assert len(R) >= kernels.MIN_POINTS  # the compiled path is the one exercised with numba
    verdicts = many.verdicts()
    for i, (Ji, wi, Di, Ri, _) in enumerate(rows):
        ref = assess_batch(Ri[None], Di, inertia=Ji, mean_motion=wi)
        assert verdicts[i] is ref.verdicts[0]
    assert set(verdicts) == set(VERDICTS[:3])
    # broadcast inertia, scalar orbit, matrix damping, one row, no rows
    Dm = D[:, None, None] * np.eye(3)
    same = assess_many(J, w0, R, Dm, real_part=False)
    assert np.array_equal(same.code, many.code)
    one = assess_many(J[0], float(w0[0]), R[:1], D[:1], real_part=False)
    assert one.code.tolist() == many.code[:1].tolist()
    empty = assess_many(np.empty((0, 3, 3)), 1e-3, np.empty((0, 3, 3)), real_part=False)
    assert len(empty.code) == 0
