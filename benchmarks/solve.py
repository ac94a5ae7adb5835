"""Solver benchmark: per-point latency and --abc-csv throughput, each beside baselines
measured in the same run (machines here are noisy: compare ratios, not absolute times).

    .venv/bin/python benchmarks/solve.py [--points N] [--csv-rows N]

Baselines: naive multistart least squares on SO(3) (the test oracle, 400 starts), the
seed's own method (re-derived sextic + back-substitution), and the floor of one numpy
companion-matrix eigenvalue solve of a degree-6 polynomial (np.roots).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from sat_equilibria_ros.core.solve import solve  # noqa: E402
from sat_equilibria_ros.core.solve.sextic import SexticDegenerate, sextic_coefficients, solve_sextic  # noqa: E402
from test.oracles.multistart import multistart_equilibria  # noqa: E402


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
    cases = [("circular orbit, k/(w0 I) ~ 1", TidalEnvironment.circular(1.1e-3), 1.1e-3 * 8.0),
             ("libration L1 (Earth-Moon), k/(w0 I) ~ 1", TidalEnvironment.libration("L1", 0.012150584,
                                                                                  MEAN_MOTION_EARTH_MOON),
              MEAN_MOTION_EARTH_MOON * 8.0)]
    print("Gyrostat / libration direct problem (seed 001), per point")
    for name, env, scale in cases:
        ks = [rng.normal(size=3) * scale for _ in range(8)]
        ts = per_call_us(lambda k: solve_gyrostat(sc, k, env), [(k,) for k in ks])
        m = statistics.median(ts)
        print(f"  {name:<44} {m:10.1f} us   ratio to the core solve {m / core_median_us:8.1f}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=5000)
    ap.add_argument("--csv-rows", type=int, default=20000)
    ap.add_argument("--baseline-points", type=int, default=12)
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
    floor = per_call_us(lambda a, b, c: np.roots(sextic_coefficients(a, b, c)), with_equilibria[:2000])
    base_pts = with_equilibria[: args.baseline_points]
    multistart = per_call_us(lambda a, b, c: multistart_equilibria(a, b, c, n_starts=400), base_pts)
    from fractions import Fraction

    from test.oracles.msolve_oracle import msolve_real_solutions

    def exact_solve(a, b, c):
        return msolve_real_solutions(*(Fraction(v).limit_denominator(1000) for v in (a, b, c)))

    exact = per_call_us(exact_solve,
                        base_pts)

    med = statistics.median(spectral)
    print("Per-point solve, generic points with equilibria in (-1, 1)^3")
    print(f"  points {len(spectral)}, mean count {np.mean(counts):.1f}")
    print(f"  {'method':<44} {'median us':>10} {'p90 us':>10} {'ratio':>8}")
    rows = [("spectral solve() (this package)", spectral),
            ("seed method: re-derived sextic (2.4)", sextic),
            ("floor: np.roots of one sextic", floor),
            ("baseline: multistart least squares, 400", multistart),
            ("baseline: msolve (exact), rational point", exact)]
    for name, ts in rows:
        m = statistics.median(ts)
        print(f"  {name:<44} {m:10.1f} {np.percentile(ts, 90):10.1f} {m / med:8.2f}")
    print(f"  target: median <= 100 us -> {'met' if med <= 100 else 'NOT met'} ({med:.1f} us)")
    _gyrostat_latency(med)

    with tempfile.TemporaryDirectory() as tmp:
        csv = Path(tmp) / "sweep.csv"
        grid = rng.uniform(-1.5, 1.5, (args.csv_rows, 3))
        csv.write_text("a,b,c\n" + "".join(f"{a!r},{b!r},{c!r}\n" for a, b, c in grid.tolist()))
        py = sys.executable
        t = time.perf_counter()
        subprocess.run([py, "-c", "import sat_equilibria_ros.cli"], check=True)
        startup = time.perf_counter() - t
        t = time.perf_counter()
        with open(Path(tmp) / "out.jsonl", "w") as out:
            subprocess.run([py, "-m", "sat_equilibria_ros", "solve", "--abc-csv", str(csv), "--jsonl"],
                           check=True, stdout=out)
        wall = time.perf_counter() - t
        lines = sum(1 for _ in open(Path(tmp) / "out.jsonl"))
    print(f"Batch: {lines} rows through 'solve --abc-csv --jsonl' in {wall:.2f} s wall incl. start-up "
          f"({lines / wall:,.0f} rows/s); start-up alone {startup:.2f} s; ratio to start-up {wall / startup:.1f}")
    print(f"  target: 20,000 rows <= 10 s -> {'met' if wall <= 10 * args.csv_rows / 20000 else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
