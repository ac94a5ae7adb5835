# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
scale/montecarlo and ``sat-equilibria uncertainty``.

A real distributed.LocalCluster (two worker processes, no mocks) gives the same summary and the
same Parquet samples as the in-process run for the same seed; the Parquet files hold every sample,
usable or not; the CLI answers in JSON and refuses bad input in one line.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pyarrow.parquet as pq
import pytest
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.uncertainty.model import STATUS, UncertaintyModel
from sat_equilibria_ros.core.uncertainty.run import chunk_rng, make_job, monte_carlo
from sat_equilibria_ros.errors import InputError
from sat_equilibria_ros.scale.cluster import Where
from sat_equilibria_ros.scale.montecarlo import run_monte_carlo

W0 = 1.1e-3


def model() -> UncertaintyModel:
    J = Spacecraft.from_tensor(10.2, 11.5, 1.8, 0.05, -0.03, 0.02).inertia
    return UncertaintyModel(
        J,
        [-3.6e-6, 2e-7, 1e-8],
        W0,
        torque_cov_nm2=np.diag([3e-6, 1e-6, 1e-6]) ** 2,
        moment_rel_sigma=0.01,
        misalignment_sigma_rad=0.01,
        damping=5e-3,
        damping_sigma=1e-3,
    )


def without_run(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k not in ('run', 'files')}


@pytest.fixture(scope='module')
def runs(tmp_path_factory):
    # the numpy batch path in this process and in the workers alike: a process that has the
    # compiled solver loaded (another test loaded it) solves its chunks bit for bit like
    # solve(), the numpy batch path only to rounding — the per-sample angles would then differ
    # in their last bits between here and a fresh worker (the summary does not)
    mp = pytest.MonkeyPatch()
    mp.setenv('SAT_EQUILIBRIA_NUMBA', '0')
    job = make_job(model(), 40_000, seed=11, chunk=6000)
    local_dir, cluster_dir = tmp_path_factory.mktemp('local'), tmp_path_factory.mktemp('cluster')
    local = run_monte_carlo(job, out_dir=local_dir)
    cluster = run_monte_carlo(job, Where(workers=2), out_dir=cluster_dir)
    mp.undo()
    return job, local, cluster, local_dir, cluster_dir


def test_a_local_cluster_gives_the_same_summary_as_this_process(runs):
    job, local, cluster, *_ = runs
    assert without_run(local) == without_run(cluster)
    assert (
        '2 worker processes' in cluster['run']['where'] and 'this process' in local['run']['where']
    )
    # and the in-process core loop, without Dask at all
    assert without_run(local) == monte_carlo(job)[1]


def test_parquet_samples_are_the_same_and_complete(runs):
    job, local, cluster, local_dir, cluster_dir = runs
    a = pq.read_table(local_dir / 'samples').sort_by('sample')
    b = pq.read_table(cluster_dir / 'samples').sort_by('sample')
    assert a.num_rows == b.num_rows == job.samples and a.column_names == b.column_names
    for name in a.column_names:  # (NaN where there is no value: equal as NaN)
        x, y = (
            a.column(name).to_numpy(zero_copy_only=False),
            b.column(name).to_numpy(zero_copy_only=False),
        )
        assert np.array_equal(x, y, equal_nan=x.dtype.kind == 'f'), name
    assert a.column('sample').to_numpy().tolist() == list(range(job.samples))
    # row i is sample i of its chunk: the torque is the model's draw for (seed, chunk)
    s = model().sample(6000, chunk_rng(11, 2))
    rows = a.slice(12000, 6000)
    assert np.array_equal(rows.column('torque_x_nm').to_numpy(), s.torque[:, 0])
    status = rows.column('status').to_pylist()
    assert status == [STATUS[k] for k in s.status]
    counts = a.column('count').to_numpy()
    assert (counts >= 0).sum() == local['usable'] and set(np.unique(counts[counts >= 0])) <= {
        0,
        8,
        16,
        24,
    }
    assert int(a.column('target_stable').to_numpy().sum()) == local['p_target_stable']['k']
    meta = json.loads(
        pq.read_schema(local_dir / 'samples' / 'part-000000.parquet').metadata[
            b'sat_equilibria_ros'
        ]
    )
    assert meta['seed'] == 11 and 'N·m' in meta['units']
    assert (local_dir / 'uncertainty.png').stat().st_size > 20_000
    assert json.loads((local_dir / 'summary.json').read_text())['p_region'] == local['p_region']


def test_a_second_run_in_the_same_directory_replaces_the_samples_only_when_asked(runs, tmp_path):
    job = make_job(model(), 7000, seed=1, chunk=3000)
    run_monte_carlo(job, out_dir=tmp_path)
    with pytest.raises(InputError, match='--overwrite'):
        run_monte_carlo(make_job(model(), 2000, seed=2, chunk=3000), out_dir=tmp_path)
    assert pq.read_table(tmp_path / 'samples').num_rows == 7000  # untouched
    run_monte_carlo(make_job(model(), 2000, seed=2, chunk=3000), out_dir=tmp_path, overwrite=True)
    assert pq.read_table(tmp_path / 'samples').num_rows == 2000


def cli(*args: str, timeout: int = 300) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, '-m', 'sat_equilibria_ros', 'uncertainty', *args],
        capture_output=True,
        text=True,
        timeout=timeout,
    )


BASE = [
    '--inertia-tensor',
    '10.2',
    '11.5',
    '1.8',
    '0.05',
    '-0.03',
    '0.02',
    '--torque',
    '-3.6e-6',
    '2e-7',
    '1e-8',
    '--altitude',
    '500e3',
    '--damping',
    '5e-3',
]


def test_the_command_prints_the_summary_and_writes_the_files(tmp_path):
    p = cli(
        *BASE,
        '--torque-sigma',
        '1e-6',
        '1e-6',
        '1e-6',
        '--moment-sigma',
        '0.005',
        '--misalignment-deg',
        '0.5',
        '--samples',
        '20000',
        '--seed',
        '5',
        '--out',
        str(tmp_path / 'u'),
    )
    assert p.returncode == 0, p.stderr
    s = json.loads(p.stdout)
    assert (
        s['samples'] == 20000 and s['nominal']['count'] == 24 and 0 < s['p_target_stable']['p'] < 1
    )
    assert s['fold_margin_sigma'] > 0 and s['run']['samples_per_s'] > 0
    assert (tmp_path / 'u' / 'uncertainty.png').is_file()
    again = cli(
        *BASE,
        '--torque-sigma',
        '1e-6',
        '1e-6',
        '1e-6',
        '--moment-sigma',
        '0.005',
        '--misalignment-deg',
        '0.5',
        '--samples',
        '20000',
        '--seed',
        '5',
    )
    assert without_run(json.loads(again.stdout)) == without_run(s)


@pytest.mark.parametrize(
    'extra, words',
    [
        (['--torque-sigma', '-1e-6', '0', '0'], '≥ 0'),
        (['--samples', '0'], '--samples'),
        (['--moment-sigma', '0.1', '0.2'], 'one value or three'),
        (['--torque-cov', '1', '2', '0', '0', '1', '0', '0', '0', '1'], 'symmetric'),
        (['--attitude', '0', '0', '0', '2'], 'unit quaternion'),
        (['--workers', '-1'], '--workers'),
    ],
)
def test_bad_input_is_one_line_and_exit_2(extra, words):
    p = cli(*BASE, *extra, '--samples', '100') if '--samples' not in extra else cli(*BASE, *extra)
    assert p.returncode == 2 and words in p.stderr and len(p.stderr.strip().splitlines()) == 1, (
        p.stderr
    )
