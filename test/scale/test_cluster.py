# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
scale/cluster.run_chunks, in this process and on a real LocalCluster of two worker processes.

Checked: results in chunk order, keyword arguments passed, progress after every chunk.
"""

from __future__ import annotations

import os

import pytest
from sat_equilibria_ros.scale.cluster import run_chunks, Where


def square_and_where(x: int, scale: int = 1) -> tuple[int, int]:
    return x * x * scale, os.getpid()


@pytest.mark.parametrize('where', [Where(), Where(workers=2)])
def test_results_in_order_with_kwargs_and_progress(where):
    seen: list[tuple[int, int]] = []
    out = run_chunks(
        square_and_where,
        list(range(12)),
        where,
        scale=3,
        progress=lambda d, t: seen.append((d, t)),
    )
    assert [v for v, _ in out] == [3 * x * x for x in range(12)]
    assert [d for d, _ in seen] == list(range(1, 13)) and {t for _, t in seen} == {12}
    pids = {p for _, p in out}
    assert (pids == {os.getpid()}) if not where.workers else (os.getpid() not in pids)
    assert (
        'this process' in Where().describe()
        and '2 worker processes' in Where(workers=2).describe()
    )
