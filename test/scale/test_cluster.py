# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
scale/cluster.run_chunks, in this process and on a real LocalCluster of two worker processes.

Checked: results in chunk order, keyword arguments passed, progress after every chunk.
"""

from __future__ import annotations

import os

import pytest
from sat_equilibria_ros.scale.cluster import cpus, run_chunks, Where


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


def _affinity() -> int:
    return len(os.sched_getaffinity(0))


def test_cpus_is_the_affinity_without_a_quota_and_the_smallest_quota_up_the_tree(tmp_path):
    root = tmp_path / 'sys'
    v2 = tmp_path / 'v2'
    v2.write_text('0::/slice/app/leaf\n')
    (root / 'slice' / 'app' / 'leaf').mkdir(parents=True)
    (root / 'slice' / 'app' / 'leaf' / 'cpu.max').write_text('max 100000\n')
    assert cpus(v2, root) == _affinity()  # no quota anywhere: the affinity
    (root / 'slice' / 'cpu.max').write_text('50000 100000\n')  # an ancestor's: half a CPU
    assert cpus(v2, root) == min(0.5, _affinity())
    v1 = tmp_path / 'v1'
    v1.write_text('12:memory:/x\n4:cpu,cpuacct:/docker/abc\n')
    leaf = root / 'cpu,cpuacct' / 'docker' / 'abc'
    leaf.mkdir(parents=True)
    (leaf / 'cpu.cfs_quota_us').write_text('-1\n')
    (leaf / 'cpu.cfs_period_us').write_text('100000\n')
    assert cpus(v1, root) == _affinity()
    (leaf.parent / 'cpu.cfs_quota_us').write_text('150000\n')
    (leaf.parent / 'cpu.cfs_period_us').write_text('100000\n')
    assert cpus(v1, root) == min(1.5, _affinity())
    assert cpus(tmp_path / 'missing', root) == _affinity()  # no cgroup file: the affinity
