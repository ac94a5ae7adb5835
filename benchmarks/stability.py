# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Median time of ``stability.assess`` for all equilibria of one generic point vs. the solve.

Both are measured in the same run (same machine load), and reported as a ratio.
Run: ``.venv/bin/python benchmarks/stability.py``.
"""

from __future__ import annotations

import statistics
import time

import numpy as np
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.solve import solve, solve_dimensional
from sat_equilibria_ros.core.stability import assess, assess_batch, DampingModel

W0 = 1.1e-3
A, B, C = 10.0, 12.0, 3.0
ABC = (0.12, -0.07, 0.05)  # generic: 24 equilibria
REPEATS, INNER = 7, 20


def median_us(fn) -> float:
    fn()
    samples = []
    for _ in range(REPEATS):
        t = time.perf_counter()
        for _ in range(INNER):
            fn()
        samples.append((time.perf_counter() - t) / INNER)
    return statistics.median(samples) * 1e6


def main() -> None:
    sc = Spacecraft.from_principal(A, B, C)
    torque = np.array([ABC[0] * (C - B), ABC[1] * (A - C), ABC[2] * (B - A)]) * W0 * W0
    sol = solve_dimensional(sc, torque, W0)
    damping = DampingModel(0.01 * B * W0)
    t_solve = median_us(lambda: solve_dimensional(sc, torque, W0))
    t_solve_nd = median_us(lambda: solve(*ABC))
    t_assess = median_us(lambda: assess(sol, damping))
    t_assess_scalar = median_us(lambda: assess(sol, 0.01 * B * W0))
    t_undamped = median_us(lambda: assess(sol))
    t_batch = median_us(lambda: assess_batch(sol, damping))
    print(f'point (a, b, c) = {ABC}: {sol.count} equilibria')
    print(f'solve_dimensional            {t_solve:8.1f} us')
    print(f'solve (dimensionless)        {t_solve_nd:8.1f} us')
    print(
        f'assess_batch (verdicts, eigenvalues, max Re λ of all)  {t_batch:8.1f} us   '
        f'ratio to solve_dimensional {t_batch / t_solve:5.2f}'
    )
    print(f'assess (+ per-equilibrium objects and a0..a6)          {t_assess:8.1f} us')
    print(f'assess (scalar damping)      {t_assess_scalar:8.1f} us')
    print(f'assess (undamped)            {t_undamped:8.1f} us')
    added = _added_over_points(damping)
    print(f'added to the solve, median over 200 generic points (same run): {added:8.1f} us')
    print(f'target: stability adds <= 200 us -> {"met" if added <= 200.0 else "NOT met"}')


def _added_over_points(damping) -> float:
    """Median over generic points of t(solve + assess_batch) − t(solve), interleaved."""
    rng = np.random.default_rng(3)
    sc = Spacecraft.from_principal(A, B, C)
    diffs = []
    for _ in range(200):
        abc = rng.uniform(-0.4, 0.4, 3)
        torque = np.array(
            [abc[0] * W0**2 * (C - B), abc[1] * W0**2 * (A - C), abc[2] * W0**2 * (B - A)]
        )
        t_s = median_us(lambda: solve_dimensional(sc, torque, W0))
        t_sa = median_us(lambda: assess_batch(solve_dimensional(sc, torque, W0), damping))
        diffs.append(t_sa - t_s)
    return statistics.median(diffs)


if __name__ == '__main__':
    main()
