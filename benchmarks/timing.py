# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""The benchmarks' one timing helper (this VM's speed drifts: take the best of a few runs)."""

from __future__ import annotations

import time


def best_of(fn, repeats: int = 3) -> float:
    """Shortest wall time of ``repeats`` runs of ``fn()``, seconds."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)
