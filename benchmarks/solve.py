# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Solver benchmark.

per-point latency and --abc-csv throughput, each beside baselines measured in the same run
(machines here are noisy: compare ratios, not absolute times).

    .venv/bin/python benchmarks/solve.py [--points N] [--csv-rows N]

Baselines: naive multistart least squares on SO(3) (the test oracle, 400 starts), the
seed's own method (re-derived sextic + back-substitution), and the floor of one numpy
companion-matrix eigenvalue solve of a degree-6 polynomial (np.roots).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sat_equilibria_ros.core.solve import solve  # noqa: E402
from sat_equilibria_ros.core.solve.sextic import (  # noqa: E402
    sextic_coefficients,
    SexticDegenerate,
    solve_sextic,
)


def _best_wall(
    cmd: list[str], repeats: int = 3, env: dict | None = None, out: Path | None = None
) -> float:
    """Best wall time of ``repeats`` runs of ``cmd`` (stdout to ``out``, rewritten each run)."""
    best = float('inf')
    for _ in range(repeats):
        with open(out if out is not None else '/dev/null', 'w') as stdout:
            t = time.perf_counter()
            subprocess.run(cmd, check=True, stdout=stdout, env=env)
            best = min(best, time.perf_counter() - t)
    return best


#: the previous ``solve --abc-csv --jsonl`` (before issue 22): the scalar solver per row, each
#: record through json.dumps
PREVIOUS_JSONL = r"""
import csv, json, sys
from sat_equilibria_ros.cli.records import equilibrium_record
from sat_equilibria_ros.core.solve import solve
with open(sys.argv[1]) as f:
    rows = list(csv.DictReader(f))
w = sys.stdout.write
for r in rows:
    w(json.dumps(equilibrium_record(solve(float(r['a']), float(r['b']), float(r['c'])))) + '\n')
"""


def _csv_and_startup(rng, n_rows: int) -> None:
    """
    Time ``solve --abc-csv`` (JSON lines and the table) and the start-up of ``solve --abc``.

    Beside baselines in the same run: the previous implementation (``PREVIOUS_JSONL``: the
    scalar solve() per row, json.dumps per record), JSON lines in one process (no
    ``cli.csv_worker`` helper) and with every number spelled by ``float.__repr__`` (no orjson),
    the same bytes checked; the batched 6x6
    eigenvalue floor of the same size; start-up of ``solve --abc 0.1 0 0`` beside the
    interpreter alone and the interpreter with numpy (each best of 3).  For 20,000 rows the
    command never loads the compiled kernel (``cli.csv_rows.SCALAR_BUDGET_S``).
    """
    py = sys.executable
    with tempfile.TemporaryDirectory() as tmp:
        csv = Path(tmp) / 'sweep.csv'
        grid = rng.uniform(-1.5, 1.5, (n_rows, 3))
        csv.write_text('a,b,c\n' + ''.join(f'{a!r},{b!r},{c!r}\n' for a, b, c in grid.tolist()))
        cmd = [py, '-m', 'sat_equilibria_ros', 'solve', '--abc-csv', str(csv)]
        one = dict(os.environ, SAT_EQUILIBRIA_CSV_WORKER='0')
        reprs = dict(os.environ, SAT_EQUILIBRIA_ORJSON='0')
        runs = {
            'jsonl': (cmd + ['--jsonl'], 3, None),
            'one': (cmd + ['--jsonl'], 3, one),
            'repr': (cmd + ['--jsonl'], 3, reprs),
            'table': (cmd, 3, None),
            'previous': ([py, '-c', PREVIOUS_JSONL, str(csv)], 1, None),
        }
        outs, walls = {}, {}
        for label, (argv, repeats, env) in runs.items():
            path = Path(tmp) / f'{label}.out'
            walls[label] = _best_wall(argv, repeats, env, path)
            outs[label] = path.read_bytes()
        lines = outs['jsonl'].count(b'\n')
    same = outs['jsonl'] == outs['previous'] == outs['one'] == outs['repr']
    comp = np.zeros((n_rows, 6, 6), dtype=complex)
    comp[:, 0, :] = rng.normal(size=(n_rows, 6))
    comp[:, np.arange(1, 6), np.arange(0, 5)] = 1.0
    t = time.perf_counter()
    np.linalg.eigvals(comp)
    floor = time.perf_counter() - t
    new, table, old = walls['jsonl'], walls['table'], walls['previous']
    limit = 2.0 * n_rows / 20000
    print(
        f"Batch: {lines:,} rows through 'solve --abc-csv', wall incl. start-up "
        f'(JSON lines {len(outs["jsonl"]) / 1e6:.0f} MB, '
        f'{"byte-identical" if same else "DIFFERENT"} to the previous)'
    )
    print(f'  --jsonl                                   {new:8.2f} s   ratio 1.00')
    print(
        f"  --jsonl in one process (no helper)        {walls['one']:8.2f} s   "
        f"ratio {walls['one'] / new:.2f}"
    )
    print(
        f"  --jsonl, numbers by float.__repr__        {walls['repr']:8.2f} s   "
        f"ratio {walls['repr'] / new:.2f}   (no orjson: SAT_EQUILIBRIA_ORJSON=0)"
    )
    print(f'  the table (the default)                   {table:8.2f} s   ratio {table / new:.2f}')
    print(f'  previous: solve() + json.dumps per row    {old:8.2f} s   ratio {old / new:.2f}')
    print(f'  floor: batched 6x6 eigvals, same size     {floor:8.2f} s   ratio {floor / new:.2f}')
    for what, wall in (('--jsonl', new), ('the table', table)):
        verdict = 'met' if wall <= limit and same else 'NOT met'
        print(f'  target: {n_rows:,} rows <= {limit:g} s, {what} -> {verdict}')
    bare = _best_wall([py, '-c', 'pass'])
    npy = _best_wall([py, '-c', 'import numpy'])
    rot = _best_wall([py, '-c', 'import numpy, scipy.spatial.transform'])
    one = _best_wall([str(Path(py).parent / 'sat-equilibria'), 'solve', '--abc', '0.1', '0', '0'])
    print("Start-up: 'sat-equilibria solve --abc 0.1 0 0', wall (best of 3)")
    print(f'  sat-equilibria solve --abc 0.1 0 0        {one:8.3f} s   ratio 1.00')
    print(
        f"  floor: python -c 'import numpy, scipy.spatial.transform' (the rotations it prints) "
        f'{rot:8.3f} s   ratio {rot / one:.2f}'
    )
    print(f"  floor: python -c 'import numpy'           {npy:8.3f} s   ratio {npy / one:.2f}")
    print(f'  floor: python -c pass                     {bare:8.3f} s   ratio {bare / one:.2f}')
    verdict = 'met' if one <= 0.35 else 'NOT met'
    if one > 0.35 and rot > 0.35:
        verdict += ' (below the floor of importing scipy.spatial.transform: needs a decision)'
    print(f'  target <= 0.35 s -> {verdict}')


def per_call_us(fn, args_list) -> list[float]:
    out = []
    for args in args_list:
        t = time.perf_counter_ns()
        fn(*args)
        out.append((time.perf_counter_ns() - t) / 1e3)
    return out


def _gyrostat_latency(core_median_us: float) -> None:
    """Seed 001 direct problem (certified homotopy) per point, beside the core solve."""
    from sat_equilibria_ros.core.environment import TidalEnvironment
    from sat_equilibria_ros.core.gyrostat import solve_gyrostat
    from sat_equilibria_ros.core.libration import MEAN_MOTION_EARTH_MOON
    from sat_equilibria_ros.core.model import Spacecraft

    sc = Spacecraft.from_principal(10.0, 12.0, 3.0)
    rng = np.random.default_rng(5)
    cases = [
        ('circular orbit, k/(w0 I) ~ 1', TidalEnvironment.circular(1.1e-3), 1.1e-3 * 8.0),
        (
            'libration L1 (Earth-Moon), k/(w0 I) ~ 1',
            TidalEnvironment.libration('L1', 0.012150584, MEAN_MOTION_EARTH_MOON),
            MEAN_MOTION_EARTH_MOON * 8.0,
        ),
    ]
    from sat_equilibria_ros.core import kernels

    print(
        "Gyrostat / libration direct problem (seed 001), per point: the numpy path (the node's),"
        " then compiled (sweeps and maps; the target is benchmarks/gyrostat.py's)"
    )
    points = [[rng.normal(size=3) * scale for _ in range(8)] for _, _, scale in cases]
    for compiled in (False, True):
        if compiled and kernels.load('track') is None:
            print('  (the compiled tracker is not available here)')
            break
        for (name, env, _), ks in zip(cases, points):
            state = kernels._state.pop('track', None) if not compiled else None
            try:
                ts = per_call_us(lambda k, env=env: solve_gyrostat(sc, k, env), [(k,) for k in ks])
            finally:
                if state is not None:
                    kernels._state['track'] = state
            m = statistics.median(ts)
            label = f'{name}, {"compiled" if compiled else "numpy"}'
            ratio = m / core_median_us
            print(f'  {label:<52} {m:10.1f} us   ratio to the core solve {ratio:8.1f}')


def main() -> int:
    # (imported here, before anything is timed: flake8-import-order sorts test.* with the standard
    # library, ruff as first-party, and it must follow the sys.path set-up)
    from test.oracles.multistart import multistart_equilibria

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--points', type=int, default=5000)
    ap.add_argument('--csv-rows', type=int, default=20000)
    ap.add_argument('--baseline-points', type=int, default=12)
    args = ap.parse_args()

    rng = np.random.default_rng(2026)
    pts = rng.uniform(-1.0, 1.0, (args.points, 3))
    with_equilibria = [tuple(p) for p in pts if solve(*p).count > 0]
    for p in with_equilibria[:200]:  # warm-up
        solve(*p)

    spectral = per_call_us(solve, with_equilibria)
    counts = [solve(*p).count for p in with_equilibria]
    sextic_pts = []
    for p in with_equilibria[:2000]:
        try:
            solve_sextic(*p)
            sextic_pts.append(p)
        except SexticDegenerate:
            pass
    sextic = per_call_us(solve_sextic, sextic_pts)
    floor = per_call_us(
        lambda a, b, c: np.roots(sextic_coefficients(a, b, c)), with_equilibria[:2000]
    )
    base_pts = with_equilibria[: args.baseline_points]
    multistart = per_call_us(
        lambda a, b, c: multistart_equilibria(a, b, c, n_starts=400), base_pts
    )
    from fractions import Fraction

    from test.oracles.msolve_oracle import msolve_real_solutions

    def exact_solve(a, b, c):
        return msolve_real_solutions(*(Fraction(v).limit_denominator(1000) for v in (a, b, c)))

    exact = per_call_us(exact_solve, base_pts)

    med = statistics.median(spectral)
    print('Per-point solve, generic points with equilibria in (-1, 1)^3')
    print(f'  points {len(spectral)}, mean count {np.mean(counts):.1f}')
    print(f'  {"method":<44} {"median us":>10} {"p90 us":>10} {"ratio":>8}')
    rows = [
        ('spectral solve() (this package)', spectral),
        ('seed method: re-derived sextic (2.4)', sextic),
        ('floor: np.roots of one sextic', floor),
        ('baseline: multistart least squares, 400', multistart),
        ('baseline: msolve (exact), rational point', exact),
    ]
    for name, ts in rows:
        m = statistics.median(ts)
        print(f'  {name:<44} {m:10.1f} {np.percentile(ts, 90):10.1f} {m / med:8.2f}')
    print(f'  target: median <= 100 us -> {"met" if med <= 100 else "NOT met"} ({med:.1f} us)')
    _gyrostat_latency(med)

    _csv_and_startup(rng, args.csv_rows)
    return 0


if __name__ == '__main__':
    sys.exit(main())
