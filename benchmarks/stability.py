"""Median time of ``stability.assess`` for all equilibria of one generic point vs. the solve.

Both are measured in the same run (same machine load), and reported as a ratio.
Run: ``.venv/bin/python benchmarks/stability.py``.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from sat_equilibria_ros.model import Spacecraft
from sat_equilibria_ros.solve import solve, solve_dimensional
from sat_equilibria_ros.stability import DampingModel, assess, assess_batch

W0 = 1.1e-3
A, B, C = 10.0, 12.0, 3.0
ABC = (0.12, -0.07, 0.05)  # generic: 24 equilibria
REPEATS, INNER = 31, 50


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
    print(f"point (a, b, c) = {ABC}: {sol.count} equilibria")
    print(f"solve_dimensional            {t_solve:8.1f} us")
    print(f"solve (dimensionless)        {t_solve_nd:8.1f} us")
    print(f"assess (DampingModel)        {t_assess:8.1f} us   ratio to solve_dimensional {t_assess / t_solve:5.2f}"
          f"   to solve {t_assess / t_solve_nd:5.2f}")
    print(f"assess (scalar damping)      {t_assess_scalar:8.1f} us")
    print(f"assess (undamped)            {t_undamped:8.1f} us")
    print(f"assess_batch (arrays only)   {t_batch:8.1f} us")
    print(f"target 200 us: {'met' if t_assess <= 200.0 else 'NOT met'}")


if __name__ == "__main__":
    main()
