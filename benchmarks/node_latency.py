# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Node latency: torque message in → target_attitude out, in-process, p50/p99.

Beside it, measured in the same run: the engine's own compute time (solve, stability,
target, verdict: the floor the node adds to) and the round trip of a trivial echo node over
the same RMW (the transport floor).

    .venv/bin/python benchmarks/node_latency.py [--messages N]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
import sys

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from test.ros.test_node import DAMPING, J, T  # noqa: E402
from test.ros_harness import Harness  # noqa: E402

# (a statement after test.*: flake8-import-order sorts test.* with the standard library, ruff
# as first-party; test.ros_harness sets the same default when it is imported)
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')

import time  # noqa: E402

from geometry_msgs.msg import QuaternionStamped, Vector3Stamped  # noqa: E402
import numpy as np  # noqa: E402
from sat_equilibria_ros.ros.qos import INPUT_QOS, LATCHED_QOS, PUBLISHER_QOS  # noqa: E402

#: The node's parameters here: the inertia is sent once, so it must not go stale (the default
#: stale_timeout_s = 5 s) while a slow phase of the VM stretches the run; staleness has its tests.
NODE_PARAMS = {'damping': DAMPING, 'max_rate_hz': 1000.0, 'stale_timeout_s': 0.0}


def await_target(h: Harness, n_before: int, what: str) -> None:
    """
    Spin until a new target arrives.

    A lost one stops the benchmark (never a silent 5 s sample).
    """
    if not h.spin_until(lambda: len(h.received['target_attitude']) > n_before, timeout=5):
        raise SystemExit(f'node_latency: no target_attitude within 5 s after {what}')


def percentiles(xs) -> str:
    a = np.asarray(xs) * 1e3
    return (
        f'p50 {np.percentile(a, 50):7.3f} ms   p99 {np.percentile(a, 99):7.3f} ms   (n = {len(a)})'
    )


UNCERTAINTY = {
    'uncertainty.torque_sigma_x_nm': 1e-6,
    'uncertainty.torque_sigma_y_nm': 1e-6,
    'uncertainty.torque_sigma_z_nm': 1e-6,
    'uncertainty.moment_rel_sigma': 0.002,
    'uncertainty.samples': 1000,
}


def torque_to_target(h: Harness, messages: int, pause_s: float = 0.0) -> list[float]:
    """Send ``messages`` torques (1e-3 steps, new stamps); the time from each to its target."""
    lat = []
    for k in range(messages):
        n_before = len(h.received['target_attitude'])
        t0 = time.perf_counter()
        h.send_torque(T * (1.0 + 1e-3 * (k % 50)), 2.0 + k)
        await_target(h, n_before, f'torque {k}')
        lat.append(time.perf_counter() - t0)
        if pause_s:
            h.spin_for(pause_s)
    return lat


def target_latency_with_uncertainty(messages: int) -> list[float]:
    """
    Return the torque-in → target-out latencies with the Monte Carlo on.

    1000 samples and the fold margin in sigma, refreshed as the torque moves, as the node does;
    it runs a step per executor turn after the target, so an input waits for at most one step.
    """
    h = Harness({**NODE_PARAMS, **UNCERTAINTY})
    lat: list[float] = []
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 1.0)
        assert h.spin_until(lambda: h.received['target_attitude'], timeout=10)
        lat = torque_to_target(
            h, messages, pause_s=0.002
        )  # the Monte Carlo goes on between inputs
    finally:
        h.close()
    return lat


def target_latency_gyrostat(messages: int) -> list[float]:
    """
    Return the torque-in → target-out latencies in gyrostat mode.

    Rotor momentum ~ ω0 Ī, |κ| ≈ 1.6: the certified homotopy, continued from the previous solve
    as the node does.
    """
    from msg_adapters import vector_to_msg

    h = Harness({**NODE_PARAMS})
    lat: list[float] = []
    try:
        rotor = h.probe.create_publisher(Vector3Stamped, 'rotor_momentum', PUBLISHER_QOS)
        assert h.spin_until(lambda: rotor.get_subscription_count() > 0, timeout=10)
        h.send_inertia(J, 1.0)
        msg = Vector3Stamped(vector=vector_to_msg([0.004, 0.012, -0.006]))  # N·m·s, body axes
        msg.header.frame_id = 'base_link'
        msg.header.stamp.sec = 1
        rotor.publish(msg)
        h.send_torque(T, 1.0)
        assert h.spin_until(
            lambda: (
                h.received['target_attitude']
                and h.received['target_attitude'][-1].header.stamp.sec == 1
            ),
            timeout=10,
        )
        lat = torque_to_target(h, messages)
        assert h.node.last_advice.solution.report.certified
    finally:
        h.close()
    return lat


def target_latency_forecast_off(n: int) -> list[float]:
    """Return the same torque-to-target loop with the forecast off (the reference for its cost)."""
    h = Harness({**NODE_PARAMS, 'forecast.enabled': False})
    lat: list[float] = []
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 1.0)
        await_target(h, 0, 'the first torque')
        for k in range(n):
            n_before = len(h.received['target_attitude'])
            t0 = time.perf_counter()
            h.send_torque(T * (1.0 + 1e-3 * (k % 50)), 2.0 + k)
            await_target(h, n_before, f'torque {k}')
            lat.append(time.perf_counter() - t0)
    finally:
        h.close()
    return lat


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--messages', type=int, default=400)
    args = ap.parse_args()
    h = Harness({**NODE_PARAMS})
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 1.0)
        assert h.spin_until(lambda: h.received['target_attitude'], timeout=10)
        # echo node: the transport floor over the same executor and RMW
        echo_pub = h.probe.create_publisher(QuaternionStamped, 'echo_out', LATCHED_QOS)
        h.probe.create_subscription(
            Vector3Stamped,
            'echo_in',
            lambda m: echo_pub.publish(QuaternionStamped(header=m.header)),
            INPUT_QOS,
        )
        echo_in = h.probe.create_publisher(Vector3Stamped, 'echo_in', PUBLISHER_QOS)
        echoed: list = []
        h.probe.create_subscription(QuaternionStamped, 'echo_out', echoed.append, LATCHED_QOS)
        h.spin_until(lambda: echo_in.get_subscription_count() > 0, timeout=5)

        node_lat, echo_lat, engine_us = [], [], []
        for k in range(args.messages):
            n_before = len(h.received['target_attitude'])
            t0 = time.perf_counter()
            h.send_torque(T * (1.0 + 1e-3 * (k % 50)), 2.0 + k)
            await_target(h, n_before, f'torque {k}')
            node_lat.append(time.perf_counter() - t0)
            engine_us.append(h.node.last_advice.solve_time_us)
            n_echo = len(echoed)
            t0 = time.perf_counter()
            echo_in.publish(Vector3Stamped())
            h.spin_until(lambda: len(echoed) > n_echo, timeout=5)
            echo_lat.append(time.perf_counter() - t0)
    finally:
        h.close()
    print('torque in → target_attitude out (advisor node, in-process executor)')
    print(f'  node     {percentiles(node_lat)}')
    print(f'  baseline echo round trip      {percentiles(echo_lat)}')
    print(f'  baseline engine compute       {percentiles(np.array(engine_us) * 1e-6)}')
    p99 = np.percentile(node_lat, 99) * 1e3
    print(
        f'  ratio p50 node/echo {np.median(node_lat) / np.median(echo_lat):.1f}; '
        f'target p99 <= 5 ms -> {"met" if p99 <= 5 else "NOT met"} ({p99:.2f} ms)'
    )
    off = target_latency_forecast_off(args.messages // 2)
    print(
        '  with the lead-time forecast off (forecast.enabled false; '
        'it runs after the target, as a follow-up):'
    )
    print(f'  node     {percentiles(off)}')
    print(
        f'  ratio p50 {np.median(node_lat) / np.median(off):.2f}, p99 '
        f'{np.percentile(node_lat, 99) / np.percentile(off, 99):.2f} with the forecast to '
        "without it (issue 21: the target's latency unchanged)"
    )
    unc = target_latency_with_uncertainty(args.messages // 2)
    print(
        "  with the inputs' uncertainty on "
        '(Monte Carlo of 1000 samples + fold margin in sigma, in steps):'
    )
    print(f'  node     {percentiles(unc)}')
    r50 = np.median(unc) / np.median(node_lat)
    r99 = np.percentile(unc, 99) / np.percentile(node_lat, 99)
    print(
        f'  ratio p50 {r50:.2f}, p99 {r99:.2f} to the node without it '
        '(a target waits for at most one Monte Carlo step)'
    )
    gyro = target_latency_gyrostat(args.messages // 2)
    g99 = np.percentile(gyro, 99) * 1e3
    print(
        '  gyrostat mode (rotor momentum (0.004, 0.012, -0.006) N·m·s, certified homotopy, '
        'warm from the last solve):'
    )
    print(f'  node     {percentiles(gyro)}')
    print(
        f'  ratio p50 {np.median(gyro) / np.median(node_lat):.2f} to the constant-torque node; '
        f'target p99 <= 10 ms -> {"met" if g99 <= 10 else "NOT met"} ({g99:.2f} ms)'
    )
    return 0


if __name__ == '__main__':
    sys.exit(main())
