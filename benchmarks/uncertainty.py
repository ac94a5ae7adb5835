# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Batch kernels and the Monte Carlo (issue 12), each beside a baseline measured in the same run.

* all equilibria (DCMs) for N points: ``solve_batch`` vs the scalar ``solve()`` in a loop
  (target ≥ 300,000 points/s on one core);
* sampling + classification (``regions_only``: the count per sample), on one core and as
  ``sat-equilibria uncertainty --regions-only`` runs it (Dask threads in this process)
  (issue 22: target ≥ 3,000,000/s as run), beside the floor of the random draws alone;
* sampling + solve + stability of the target's continuation (issue 22: target ≥ 300,000
  samples/s as run), beside the scalar path per sample (``solve_dimensional`` + ``assess_batch``)
  and the previous verdicts (the eigenvalue bounds instead of the certified Hurwitz test);
* each beside the previous implementation in the same run: the numpy path of every kernel
  (``SAT_EQUILIBRIA_NUMBA=0``), with the same summary checked;
* the Monte Carlo on Dask: samples/s in this process and on a LocalCluster of 1 and 2
  worker processes (set-up not counted), as ratios to the in-process run.

One core: BLAS threads are pinned to 1 (the kernels are numpy; the workers are processes).

    .venv/bin/python benchmarks/uncertainty.py [--points N] [--samples N]
"""

from __future__ import annotations

import argparse
import contextlib
import os
from pathlib import Path
import sys
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from sat_equilibria_ros.core import kernels  # noqa: E402
from sat_equilibria_ros.core.model import Spacecraft  # noqa: E402
from sat_equilibria_ros.core.solve import solve, solve_dimensional  # noqa: E402
from sat_equilibria_ros.core.solve.batch import solve_batch  # noqa: E402
from sat_equilibria_ros.core.stability import assess_batch  # noqa: E402
from sat_equilibria_ros.core.uncertainty.model import UncertaintyModel  # noqa: E402
from sat_equilibria_ros.core.uncertainty.run import chunk_rng, make_job, monte_carlo  # noqa: E402
from sat_equilibria_ros.scale.cluster import Where  # noqa: E402
from sat_equilibria_ros.scale.montecarlo import run_monte_carlo  # noqa: E402
from timing import best_of  # noqa: E402

W0 = 1.1e-3


@contextlib.contextmanager
def numpy_only():
    """Run the previous implementation: every kernel on its numpy path (SAT_EQUILIBRIA_NUMBA=0)."""
    os.environ['SAT_EQUILIBRIA_NUMBA'] = '0'
    try:
        yield
    finally:
        os.environ['SAT_EQUILIBRIA_NUMBA'] = '1'


def _draws(job) -> None:
    """
    Run the floor of sampling alone.

    The model's standard-normal draws of every chunk, nothing else.
    """
    for index, size in job.chunks():
        rng = chunk_rng(job.seed, index)
        for k in (3, 3, 3, 1, 1):
            rng.standard_normal((size, k))


@contextlib.contextmanager
def eigenvalue_verdicts():
    """
    Run the previous stability verdicts.

    The continuation's verdict by the eigenvalue bounds (``assess_many`` with its real parts), as
    before the certified Hurwitz test.
    """
    from sat_equilibria_ros.core.uncertainty import evaluate as ev

    original = ev.assess_many
    ev.assess_many = lambda *a, **kw: original(*a, **{**kw, 'real_part': True})
    try:
        yield
    finally:
        ev.assess_many = original


def _summary(result) -> dict:
    return {k: v for k, v in result[1].items() if k != 'run'}


def _eig_summary(job) -> dict:
    with eigenvalue_verdicts():
        return _summary(monte_carlo(job))


def _summary_np(job) -> dict:
    with numpy_only():
        return _summary(monte_carlo(job))


def model() -> UncertaintyModel:
    J = Spacecraft.from_tensor(10.2, 11.5, 1.8, 0.05, -0.03, 0.02).inertia
    return UncertaintyModel(
        J,
        [-3.6e-6, 2e-7, 1e-8],
        W0,
        torque_cov_nm2=np.diag([1e-6, 1e-6, 1e-6]) ** 2,
        moment_rel_sigma=0.002,
        misalignment_sigma_rad=0.003,
        damping=5e-3,
        damping_sigma=5e-4,
    )


def verdict(value: float, target: float) -> str:
    return f'target >= {target:,.0f}/s -> {"met" if value >= target else "NOT met"}'


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--points', type=int, default=500_000)
    ap.add_argument('--samples', type=int, default=1_000_000)
    args = ap.parse_args()
    rng = np.random.default_rng(3)
    P = rng.uniform(-2.2, 2.2, (args.points, 3))
    t = time.perf_counter()
    kernels.warm()
    warm_s = time.perf_counter() - t
    solve_batch(*P[:2000].T)  # warm-up
    batch = args.points / best_of(lambda: solve_batch(*P.T))
    with numpy_only():
        batch_np = args.points / best_of(lambda: solve_batch(*P.T), 2)
    n_loop = 5000
    loop = n_loop / best_of(lambda: [solve(*p) for p in P[:n_loop]], 1)
    print(
        f'All equilibria for {args.points:,} random points in [-2.2, 2.2]^3 '
        f'(one core; compiled kernels loaded in {warm_s:.2f} s at start: numba import + cache)'
    )
    print(f'  solve_batch (compiled: solve() bit for bit) {batch:12,.0f} points/s   ratio 1.00')
    print(
        f'  previous: solve_batch, numpy              {batch_np:12,.0f} points/s   '
        f'ratio {batch_np / batch:.4f}'
    )
    print(
        f'  baseline: solve() in a loop               {loop:12,.0f} points/s   '
        f'ratio {loop / batch:.4f}'
    )
    print(f'  {verdict(batch, 300_000)}')

    m = model()
    regions = make_job(m, args.samples, seed=1, regions_only=True)
    full_n = args.samples // 10
    full = make_job(m, full_n, seed=1)
    monte_carlo(make_job(m, 5000, seed=0))  # warm-up
    monte_carlo(make_job(m, 5000, seed=0, regions_only=True))
    r_rate = args.samples / best_of(lambda: monte_carlo(regions)[0])
    f_rate = full_n / best_of(lambda: monte_carlo(full)[0])
    draws = args.samples / best_of(lambda: _draws(regions), 2)
    with eigenvalue_verdicts():
        f_rate_eig = full_n / best_of(lambda: monte_carlo(full)[0])  # best of 3, as f_rate
    same_eig = _summary(monte_carlo(full)) == _eig_summary(full)
    with numpy_only():
        r_rate_np = args.samples / best_of(lambda: monte_carlo(regions)[0], 2)
        f_rate_np = full_n / best_of(lambda: monte_carlo(full)[0], 1)
        threads_np = args.samples / best_of(lambda: run_monte_carlo(regions), 1)
    same = _summary(monte_carlo(full)) == _summary_np(full)
    s = m.sample(300, chunk_rng(2, 0))
    ok = [i for i in range(300) if s.status[i] == 0]

    def scalar():
        for i in ok:
            sol = solve_dimensional(Spacecraft(s.inertia[i]), s.torque[i], s.mean_motion[i])
            assess_batch(sol, s.damping[i])

    scalar_rate = len(ok) / best_of(scalar, 1)
    print(
        "Monte Carlo of the microsatellite's inputs "
        '(torque σ 1 µN·m per axis, moments 0.2 %, axes 0.17°, damping 10 %)'
    )
    threads = args.samples / best_of(lambda: run_monte_carlo(regions), 2)
    print(f'  sampling + classification, one core      {r_rate:12,.0f} samples/s   ratio 1.00')
    print(
        f'  previous: the numpy path, one core       {r_rate_np:12,.0f} samples/s   '
        f'ratio {r_rate_np / r_rate:.2f}'
    )
    print(
        f'  floor: the random draws alone            {draws:12,.0f} samples/s   '
        f'ratio {draws / r_rate:.2f}'
    )
    print(
        f'  as run (Dask threads)                    {threads:12,.0f} samples/s   ratio 1.00   '
        f'{verdict(threads, 3_000_000)}'
    )
    print(
        f'  previous: the numpy path, Dask threads   {threads_np:12,.0f} samples/s   '
        f'ratio {threads_np / threads:.2f}'
    )
    print(
        f'  sampling + solve + stability, one core   {f_rate:12,.0f} samples/s   ratio 1.00   '
        '(the target is as run: the Dask lines below)'
    )
    print(
        f'  previous: the numpy path                 {f_rate_np:12,.0f} samples/s   '
        f'ratio {f_rate_np / f_rate:.2f}   '
        f'(the same summary: {"yes" if same else "NO"})'
    )
    print(
        f'  previous: the eigenvalue-bound verdicts  {f_rate_eig:12,.0f} samples/s   '
        f'ratio {f_rate_eig / f_rate:.2f}   '
        f'(the same summary: {"yes" if same_eig else "NO"})'
    )
    print(
        f'  baseline: scalar solve + assess          {scalar_rate:12,.0f} samples/s   '
        f'ratio {scalar_rate / f_rate:.4f}'
    )

    dask_n = max(args.samples, 200_000)
    job = make_job(m, dask_n, seed=1)
    local = run_monte_carlo(job)
    rates = {'this process (Dask threads)': local['run']['samples_per_s']}
    from distributed import LocalCluster
    from sat_equilibria_ros.scale.cluster import _glibc_malloc_defaults

    for k in (1, 2):  # a running cluster, reached by its address: its start-up is not timed
        with (
            _glibc_malloc_defaults(),
            LocalCluster(
                n_workers=k, threads_per_worker=1, processes=True, dashboard_address=':0'
            ) as cluster,
        ):
            run_monte_carlo(
                make_job(m, 2000, seed=0), Where(scheduler=cluster.scheduler_address)
            )  # warm-up
            out = run_monte_carlo(job, Where(scheduler=cluster.scheduler_address))
        assert {x: v for x, v in out.items() if x != 'run'} == {
            x: v for x, v in local.items() if x != 'run'
        }
        rates[f'LocalCluster, {k} worker{"s" if k > 1 else ""}'] = out['run']['samples_per_s']
    base = rates['this process (Dask threads)']
    print(
        f"Monte Carlo on Dask, {dask_n:,} samples with the target's continuation "
        '(wall time incl. scheduling, cluster start-up excluded; the same summary each way)'
    )
    for name, rate in rates.items():
        print(f'  {name:<36} {rate:12,.0f} samples/s   ratio {rate / base:.2f}')
    print(f'  as run (this process, Dask threads): {verdict(base, 300_000)}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
