"""Batch classification throughput (regions.classify_batch) beside baselines measured in the
same run: the certified scalar solver in a Python loop, and the numpy floor of one batched
companion-eigenvalue call per point (np.linalg.eigvals on an (N, 6, 6) stack).

    .venv/bin/python benchmarks/classify.py [--points N]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sat_equilibria_ros.core.regions import classify_batch
from sat_equilibria_ros.core.solve import solve


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=2_000_000)
    args = ap.parse_args()
    rng = np.random.default_rng(7)
    P = rng.uniform(-2.2, 2.2, (args.points, 3))
    classify_batch(P[:1000, 0], P[:1000, 1], P[:1000, 2])  # warm-up
    t = time.perf_counter()
    counts = classify_batch(P[:, 0], P[:, 1], P[:, 2])
    batch = args.points / (time.perf_counter() - t)
    n_loop = 20000
    t = time.perf_counter()
    loop_counts = [solve(*p).count for p in P[:n_loop]]
    loop = n_loop / (time.perf_counter() - t)
    agree = int(np.sum(np.asarray(loop_counts) == counts[:n_loop]))
    comp = np.zeros((args.points // 4, 6, 6), dtype=complex)
    comp[:, 0, :] = rng.normal(size=(args.points // 4, 6))
    comp[:, np.arange(1, 6), np.arange(0, 5)] = 1.0
    t = time.perf_counter()
    np.linalg.eigvals(comp)
    floor = (args.points // 4) / (time.perf_counter() - t)
    print(f"Batch classification, {args.points:,} random points in [-2.2, 2.2]^3")
    print(f"  classify_batch                     {batch:12,.0f} points/s   ratio 1.00")
    print(f"  baseline: solve() in a loop        {loop:12,.0f} points/s   ratio {loop / batch:.4f}  "
          f"(agreement {agree}/{n_loop})")
    print(f"  floor: batched 6x6 complex eigvals {floor:12,.0f} points/s   ratio {floor / batch:.2f}")
    print(f"  target >= 300,000 points/s -> {'met' if batch >= 300_000 else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
