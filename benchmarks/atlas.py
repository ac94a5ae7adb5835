# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Region atlas throughput beside the raw kernel measured in the same run.

The atlas (scale/atlas.py: Dask blocks → classify_batch → Zarr, fractions in the same graph)
beside the raw kernel: classify_batch on the same voxel centres in the same blocks, one after
the other in one thread, no Dask, nothing stored.  In-process (Dask threads) and on a
distributed.LocalCluster of 1 and 2 single-threaded worker processes (set-up not counted); then
the 10^9-point atlas as the command runs it, timed whole, sampled against the scalar solver.

    .venv/bin/python benchmarks/atlas.py [--resolution R] [--chunk N]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sat_equilibria_ros.core import kernels  # noqa: E402
from sat_equilibria_ros.core.regions import classify_batch  # noqa: E402
from sat_equilibria_ros.scale.atlas import AtlasCube, build_atlas  # noqa: E402
from sat_equilibria_ros.scale.cluster import Where  # noqa: E402


def _raw(cube: AtlasCube, chunk: int) -> tuple[float, np.ndarray]:
    """
    Run classify_batch over the cube's voxel centres in the atlas's blocks (edge ``chunk``).

    One block after the other in this thread; return the points/s and the bincount.
    """
    x = cube.centres()
    starts = range(0, cube.resolution, chunk)
    bins = np.zeros(25, dtype=np.int64)
    t = time.perf_counter()
    for i in starts:
        for j in starts:
            for k in starts:
                counts = classify_batch(
                    x[i:i + chunk, None, None],
                    x[None, j:j + chunk, None],
                    x[None, None, k:k + chunk],
                )
                bins += np.bincount(counts.ravel(), minlength=25)
    return cube.points / (time.perf_counter() - t), bins


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--resolution', type=int, default=200)
    ap.add_argument(
        '--chunk', type=int, default=50, help='block edge (default 50: 64 equal blocks at R = 200)'
    )
    ap.add_argument(
        '--billion',
        action=argparse.BooleanOptionalAction,
        default=True,
        help='also run the 10^9-point atlas command and time it (about a minute here)',
    )
    args = ap.parse_args()
    cube = AtlasCube(args.resolution)
    kernels.warm()
    classify_batch(*np.zeros((3, 1000)))  # warm-up
    raw, bins = _raw(cube, args.chunk)
    os.environ['SAT_EQUILIBRIA_NUMBA'] = '0'  # the previous implementation: the numpy kernel
    raw_np, bins_np = _raw(cube, args.chunk)
    os.environ['SAT_EQUILIBRIA_NUMBA'] = '1'
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for label, where in (
            ('in-process, Dask threads', Where()),
            ('LocalCluster, 1 worker', Where(workers=1)),
            ('LocalCluster, 2 workers', Where(workers=2)),
        ):
            t = time.perf_counter()
            s = build_atlas(
                cube, Path(tmp) / f'{where.workers}.zarr', chunk=args.chunk, where=where
            )
            wall = time.perf_counter() - t
            same = all(s.voxels.get(n, 0) == bins[n] for n in range(25))
            rows.append((label, s.points_per_s, wall - s.elapsed_s, same))
    print(
        f'Region atlas, (a, b, c) cube R = {args.resolution} ({cube.points:,} voxels), '
        f'chunk {args.chunk}, {os.cpu_count()} cores'
    )
    print(f'  raw classify_batch, same blocks, 1 core {raw:12,.0f} points/s   ratio 1.00')
    print(
        f'  previous: the numpy kernel, 1 core      {raw_np:12,.0f} points/s   '
        f'ratio {raw_np / raw:.2f}   '
        f'(fractions {"equal" if np.array_equal(bins, bins_np) else "DIFFER"})'
    )
    for label, pps, startup, same in rows:
        print(
            f'  atlas, {label:<32} {pps:12,.0f} points/s   ratio {pps / raw:.2f}   '
            f'(set-up + tear-down {startup:.1f} s not counted; '
            f'fractions {"equal" if same else "DIFFER"})'
        )
    if args.billion:
        _billion()
    return 0


def _billion(samples: int = 20_000) -> None:
    """
    Run ``sat-equilibria atlas --resolution 1000`` (10⁹ voxels) as a user does, and time it.

    Wall time incl. start-up, the command's defaults (chunk, this process's Dask threads); then
    ``samples`` voxels drawn at random from the stored array checked against the scalar solver's
    count at their centres (an independent method: the spectral solve of seed 000 (2.1)+(2.2)).
    """
    import json
    import subprocess

    from sat_equilibria_ros.core.solve import solve
    import zarr

    exe = Path(sys.executable).parent / 'sat-equilibria'
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / 'billion.zarr'
        t = time.perf_counter()
        done = subprocess.run(
            [str(exe), 'atlas', '--resolution', '1000', '--out', str(out)],
            check=True,
            capture_output=True,
            text=True,
        )
        wall = time.perf_counter() - t
        summary = json.loads(done.stdout)
        arr = zarr.open_array(str(out), mode='r')
        rng = np.random.default_rng(10)
        idx = rng.integers(0, 1000, (samples, 3))
        stored = arr.vindex[idx[:, 0], idx[:, 1], idx[:, 2]]
        cube = AtlasCube(1000)
        x = cube.centres()
        agree = sum(
            int(solve(x[i], x[j], x[k]).count) == int(n)
            for (i, j, k), n in zip(idx.tolist(), stored.tolist())
        )
    print(
        "A 10^9-point atlas as the command runs it: 'sat-equilibria atlas --resolution 1000' "
        f'(chunk {summary["chunk"]}, {summary["where"]})'
    )
    print(
        f'  wall incl. start-up {wall:6.1f} s   ({summary["points_per_s"]:,.0f} points/s '
        f'in the graph); {agree:,}/{samples:,} random voxels agree with the scalar solver'
    )
    print(f'  target <= 180 s -> {"met" if wall <= 180 and agree == samples else "NOT met"}')


if __name__ == '__main__':
    sys.exit(main())
