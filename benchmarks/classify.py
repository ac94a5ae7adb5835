# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Batch classification throughput (regions.classify_batch) beside baselines measured in the same run.

The compiled kernel (core/kernels, numba) as classify_batch runs it; the previous implementation,
the numpy path (``SAT_EQUILIBRIA_NUMBA=0``); the certified scalar solver in a Python loop; and two
floors: the numpy transcendental calls of the previous kernel alone (3 atan2 + 3 sin + 3 cos + cbrt
+ sqrt per point) and one batched companion-eigenvalue call per point (np.linalg.eigvals on an (N,
6, 6) stack). Per core: CPU seconds of this process (single-threaded throughout), beside the
wall-time figure.

    .venv/bin/python benchmarks/classify.py [--points N]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import sys
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sat_equilibria_ros.core import kernels  # noqa: E402
from sat_equilibria_ros.core.regions import classify_batch  # noqa: E402
from sat_equilibria_ros.core.solve import solve  # noqa: E402


def timed(fn, repeats: int = 3) -> tuple[float, float, object]:
    """Best wall and best CPU seconds of ``repeats`` runs, and the last result."""
    wall, cpu, out = [], [], None
    for _ in range(repeats):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        cpu.append(time.process_time() - c)
        wall.append(time.perf_counter() - t)
    return min(wall), min(cpu), out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--points', type=int, default=2_000_000)
    args = ap.parse_args()
    n = args.points
    rng = np.random.default_rng(7)
    a, b, c = (np.ascontiguousarray(v) for v in rng.uniform(-2.2, 2.2, (n, 3)).T)
    t = time.perf_counter()
    compiled = kernels.warm()
    warm_s = time.perf_counter() - t
    w_new, c_new, counts = timed(lambda: classify_batch(a, b, c))
    os.environ['SAT_EQUILIBRIA_NUMBA'] = '0'
    classify_batch(a[:1000], b[:1000], c[:1000])  # warm-up
    w_old, c_old, old = timed(lambda: classify_batch(a, b, c))
    os.environ['SAT_EQUILIBRIA_NUMBA'] = '1'
    same = int(np.sum(np.asarray(old) == np.asarray(counts)))
    n_loop = 20000
    t = time.perf_counter()
    loop_counts = [solve(*p).count for p in zip(a[:n_loop], b[:n_loop], c[:n_loop])]
    loop = n_loop / (time.perf_counter() - t)
    agree = int(np.sum(np.asarray(loop_counts) == np.asarray(counts)[:n_loop]))

    def transcendentals():
        for i in range(0, n, 16384):
            x, y = a[i:i + 16384], b[i:i + 16384]
            for _ in range(3):
                np.arctan2(x, y)
                np.sin(x)
                np.cos(y)
            np.cbrt(x)
            np.sqrt(np.abs(y))

    w_tr, c_tr, _ = timed(transcendentals, 2)
    m = n // 4
    comp = np.zeros((m, 6, 6), dtype=complex)
    comp[:, 0, :] = rng.normal(size=(m, 6))
    comp[:, np.arange(1, 6), np.arange(0, 5)] = 1.0
    w_eig, c_eig, _ = timed(lambda: np.linalg.eigvals(comp), 1)
    new_core = n / c_new
    print(
        f'Batch classification, {n:,} random points in [-2.2, 2.2]^3 '
        '(one thread; points per CPU-second = per core, and per wall second)'
    )
    print(f'  {"":40} {"per core":>12} {"wall":>12}   ratio (per core)')

    def row(label: str, per_cpu: float, per_wall: float, extra: str = '') -> None:
        print(
            f'  {label:<40} {per_cpu:12,.0f} {per_wall:12,.0f}   '
            f'{per_cpu / new_core:7.3f}  {extra}'
        )

    row(
        'classify_batch (compiled kernel)' if compiled else 'classify_batch (numba absent: numpy)',
        new_core,
        n / w_new,
    )
    row('previous: the numpy path', n / c_old, n / w_old, f'(same counts {same:,}/{n:,})')
    row('baseline: solve() in a loop', loop, loop, f'(agreement {agree}/{n_loop})')
    row("floor: numpy's 11 transcendentals/point", n / c_tr, n / w_tr)
    row('floor: batched 6x6 complex eigvals', m / c_eig, m / w_eig)
    print(f'  kernel load at start (kernels.warm(): numba import + cache load) {warm_s:.2f} s')
    print(
        f'  target >= 10,000,000 points/s per core -> {"met" if new_core >= 10e6 else "NOT met"}'
        f' ({new_core / 1e6:.1f} M; {new_core * c_old / n:.1f}x the numpy path)'
    )
    return 0 if same == n else 1


if __name__ == '__main__':
    sys.exit(main())
