# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Node start-up to its first target (issue 22).

A fresh process imports the node, builds it (in-process executor, test/ros_harness.py), sends the
inertia and one torque and waits for the first target_attitude. Wall time from the process spawn,
split into the imports, the node's construction and discovery, and the first target; with the
inputs' uncertainty on (its Monte Carlo of 1000 samples loads the compiled kernels on its first
step unless they are warmed) and without.  Beside it, the floor of the same process that only
imports rclpy.  Each the best of 3 processes.

    .venv/bin/python benchmarks/node_startup.py
"""

from __future__ import annotations

import json
import os
from pathlib import Path
import subprocess
import sys
import time

ROOT = Path(__file__).resolve().parents[1]

CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
sys.path.insert(0, {root!r}); sys.path.insert(0, {bench!r})
from node_latency import NODE_PARAMS, UNCERTAINTY
from test.ros.test_node import J, T
from test.ros_harness import Harness
t1 = time.perf_counter()
h = Harness({{**NODE_PARAMS, **({unc} and UNCERTAINTY or {{}})}})
t2 = time.perf_counter()
h.send_inertia(J, 1.0)
h.send_torque(T, 1.0)
ok = h.spin_until(lambda: h.received["target_attitude"], timeout=30)
t3 = time.perf_counter()
h.close()
print(json.dumps({{"imports": t1 - t0, "node": t2 - t1, "first_target": t3 - t2, "ok": bool(ok),
                  "numba": "numba" in sys.modules}}))
"""


def run(code: str) -> tuple[float, dict]:
    t = time.perf_counter()
    out = subprocess.run(
        [sys.executable, '-c', code],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, 'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST'},
    )
    wall = time.perf_counter() - t
    return wall, json.loads(out.stdout.strip().splitlines()[-1]) if out.stdout.strip() else {}


def best(code: str, n: int = 3) -> tuple[float, dict]:
    return min((run(code) for _ in range(n)), key=lambda r: r[0])


def main() -> int:
    floor, _ = best('import rclpy')
    print('Node start-up: process spawn -> first target_attitude (wall, best of 3 processes)')
    base = None
    for unc in (False, True):
        wall, parts = best(CHILD.format(root=str(ROOT), bench=str(ROOT / 'benchmarks'), unc=unc))
        base = base or wall
        label = "with the inputs' uncertainty" if unc else 'constant torque'
        print(
            f'  {label:<30} {wall:7.2f} s   ratio {wall / base:.2f}   '
            f'(imports {parts["imports"]:.2f} s, node + discovery {parts["node"]:.2f} s, '
            f'first target {parts["first_target"]:.2f} s; '
            f'numba loaded: {"yes" if parts["numba"] else "no"}; '
            f'target {"received" if parts["ok"] else "NOT received"})'
        )
    print(f"  floor: python -c 'import rclpy'  {floor:7.2f} s   ratio {floor / base:.2f}")
    return 0


if __name__ == '__main__':
    sys.exit(main())
