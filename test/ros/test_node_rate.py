# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 18.

At 2 × 1 kHz of input (torque and attitude, each 1 kHz) the node keeps up — the inputs behind nine
decisions in ten are less than 0.1 s old at max_rate_hz 10 — or, when other work takes its CPU,
says that it does not (inputs shed, counted, health WARN) and still decides on inputs less than a
second old; its health says what happened (the age it reports, superseded inputs counted, no false
"falls behind"), and every input sent is accounted for.
"""

from __future__ import annotations

import gc
import os
import subprocess
import sys
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray

from .test_node import DAMPING, J, T
from ..ros_harness import Harness

FEEDER = r"""
import sys, time
import numpy as np
import rclpy
from rclpy.node import Node
from geometry_msgs.msg import InertiaStamped, QuaternionStamped, Vector3Stamped
from msg_adapters import inertia_to_msg, ns_to_stamp, quaternion_to_msg, vector_to_msg
from sat_equilibria_ros.ros.qos import PUBLISHER_QOS
J = np.array(eval(sys.argv[1])); T = np.array(eval(sys.argv[2])); seconds = float(sys.argv[3])
rclpy.init()
node = Node("feeder")
pt = node.create_publisher(Vector3Stamped, "disturbance_torque", PUBLISHER_QOS)
pa = node.create_publisher(QuaternionStamped, "attitude", PUBLISHER_QOS)
pi = node.create_publisher(InertiaStamped, "inertia", PUBLISHER_QOS)
deadline = time.monotonic() + 30
while (pt.get_subscription_count() == 0 or pa.get_subscription_count() == 0
       or pi.get_subscription_count() == 0):
    assert time.monotonic() < deadline, "no advisor"
    time.sleep(0.01)
print("ready", flush=True)
clock = node.get_clock()
start = time.monotonic(); k = 0
while time.monotonic() - start < seconds:
    now = clock.now().nanoseconds
    if k % 500 == 0:
        m = InertiaStamped(inertia=inertia_to_msg(J))
        m.header.stamp, m.header.frame_id = ns_to_stamp(now), "base_link"
        pi.publish(m)
    m = Vector3Stamped(vector=vector_to_msg(T * (1 + 1e-4 * (k % 1000))))
    m.header.stamp, m.header.frame_id = ns_to_stamp(now), "base_link"
    pt.publish(m)
    q = QuaternionStamped(
        quaternion=quaternion_to_msg([0.0, 0.0, np.sin(1e-4 * k), np.cos(1e-4 * k)]))
    q.header.stamp, q.header.frame_id = ns_to_stamp(now), "orbital"
    pa.publish(q)
    k += 1
    sleep = start + k / 1000.0 - time.monotonic()   # 1 kHz per topic
    if sleep > 0:
        time.sleep(sleep)
print("sent", k, flush=True)
node.destroy_node(); rclpy.shutdown()
"""


def _run_delay_s() -> float:
    """
    Return the time this thread has waited for a CPU while runnable (s; 0 if not known).

    The kernel's schedstat of the thread (its second field, ns): what other work on the machine
    took from the node, which spins on this thread.
    """
    try:
        with open(f'/proc/self/task/{threading.get_native_id()}/schedstat') as f:
            return int(f.read().split()[1]) / 1e9
    except (OSError, IndexError, ValueError):
        return 0.0


class _Collections:
    """
    The garbage collector's full (generation 2) passes in this process while counted (s each).

    The node runs in this test's process, beside what the suite has built so far (hundreds of
    thousands of objects after a few hundred tests: one full pass over them stalled every thread
    for 0.2-0.5 s, measured).  test/conftest.py froze that heap before this test, as the node's
    executable freezes its start-up's objects (``ros.node.run``); a full pass still stops every
    thread, and counts as time the node was kept from working.  The young generations' passes
    are the node's own allocations' cost: not counted.
    """

    def __init__(self) -> None:
        self.pauses: list[float] = []
        self._t = 0.0

    def __call__(self, phase: str, info: dict) -> None:
        if info.get('generation') != 2:
            return
        if phase == 'start':
            self._t = time.perf_counter()
        else:
            self.pauses.append(time.perf_counter() - self._t)

    def __enter__(self) -> _Collections:
        gc.callbacks.append(self)
        return self

    def __exit__(self, *exc: object) -> None:
        gc.callbacks.remove(self)


def test_at_2_x_1_khz_decisions_use_inputs_younger_than_0_1_s_or_the_node_says_it_is_behind():
    h = Harness({'damping': DAMPING, 'max_rate_hz': 10.0, 'stale_timeout_s': 2.0})
    try:
        # warm: the first decision and its follow-ups load what they use (margins, the fold search)
        now = h.node.get_clock().now().nanoseconds / 1e9
        h.send_inertia(J, now)
        h.send_torque(T, now)
        assert h.spin_until(lambda: h.received['target_attitude'] and h.node.idle, timeout=60)
        h.received['target_attitude'].clear()
        env = {
            **os.environ,
            'ROS_DOMAIN_ID': str(h.domain_id),
            'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
        }
        proc = subprocess.Popen(
            [sys.executable, '-c', FEEDER, repr(J.tolist()), repr(T.tolist()), '4.0'],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        diagnostics: list[DiagnosticArray] = []
        h.probe.create_subscription(DiagnosticArray, '/diagnostics', diagnostics.append, 50)
        ages = []
        seen = 0
        waited = -_run_delay_s()
        deadline = time.monotonic() + 90
        with _Collections() as collections:
            while proc.poll() is None and time.monotonic() < deadline:
                h.executor.spin_once(timeout_sec=0.005)
                targets = h.received['target_attitude']
                now = h.node.get_clock().now().nanoseconds
                for m in targets[seen:]:
                    ages.append(
                        (now - (m.header.stamp.sec * 10**9 + m.header.stamp.nanosec)) / 1e9
                    )
                seen = len(targets)
        waited += _run_delay_s()
        # kept from working: the thread's wait for a CPU, and the collector's pauses
        collected = sum(collections.pauses)
        waited += collected
        out = proc.communicate(timeout=30)[0]
        assert proc.returncode == 0, out
        assert h.spin_until(lambda: h.node.idle, timeout=30)
        sent = int(out.split('sent')[-1])
        health = [s for a in diagnostics for s in a.status if s.name.endswith(': health')]
        topic = h.node.resolve_topic_name('disturbance_torque')
        loop = h.node.loop
        taken, shed, lost = loop.received[topic], loop.shed[topic], h.node.lost[topic]
        shed_total = sum(loop.shed.values())
        # (the health sent after the last shed input says so, with the count)

        def told_shed() -> bool:
            return any(
                s.name.endswith(': health')
                and s.level == b'\x01'
                and 'shed' in s.message
                and any(kv.key == 'shed_total' and kv.value == str(shed_total) for kv in s.values)
                for a in diagnostics[-3:]
                for s in a.status
            )

        assert not shed or h.spin_until(told_shed, timeout=30)
        health = [s for a in diagnostics for s in a.status if s.name.endswith(': health')]
    finally:
        h.close()
    assert sent > 2000  # (≥ 2 × 1000 messages a second for a few seconds)
    decided = ages[2:]  # (the feeder's own start aside)
    assert len(decided) >= 20, ages
    ordered = sorted(decided)
    p50, p90 = ordered[len(ordered) // 2], ordered[int(0.9 * (len(ordered) - 1))]
    # measured at the probe, in the same process as the node and on a 2-core machine beside the
    # feeder: p50 0.01-0.03 s, p90 under 0.05 s, max 0.1-0.15 s on an idle machine; with three
    # busy processes beside it the node gets too little CPU for 2000 inputs a second: it sheds
    # (ros/inputs.TURN_MAX) and decides on inputs 0.1-0.45 s old (before shedding: up to 1.5 s)
    # every torque sent reached the node (taken, or shed when behind) or was counted lost (the
    # feeder's sequence numbers)
    assert taken + lost == sent + 1, (taken, shed, lost, sent)  # (+ the warm-up torque)
    summary = (
        f'p50 {p50:.3f} s, p90 {p90:.3f} s, max {max(decided):.3f} s, shed {shed}, '
        f"the node's thread kept from working for {waited:.3f} s (of which full garbage "
        f'collections {collected:.3f} s in {len(collections.pauses)} passes)'
    )
    # under a second old, beyond what other work on the machine took from the node (that time,
    # the thread's run-queue wait, is a few ms on an idle machine; seconds at a load of 10) and
    # the collector's pauses (the suite's heap frozen: milliseconds)
    assert max(decided) < 1.0 + waited, f'inputs behind decisions: {summary}'
    assert p90 < 0.1 or shed > 0, f'inputs behind decisions: {summary}, and no input shed'
    if waited < 0.5:  # (the node could work when it wanted to: it keeps up, shedding rarely)
        assert shed < 0.1 * sent, f'the node sheds without being kept from a CPU: {summary}'
    values = [{kv.key: kv.value for kv in s.values} for s in health]
    told = sorted(
        float(v['decision_input_age_s']) for v in values if v.get('decision_input_age_s')
    )
    # the node's own account agrees (or it shed, and said so)
    assert told and (told[int(0.9 * (len(told) - 1))] < 0.2 or shed > 0), (told, summary)
    assert any(
        int(v.get('superseded_total', '0')) > 0
        or int(v.get('received:/disturbance_torque', '0')) > 0
        for v in values
    )
    # truthful both ways: "falls behind" exactly when the age it reports is over its limit
    # (max(0.2 s, 3 rate periods) = 0.3 s at 10 Hz)
    for status, v in zip(health, values):
        age = float(v['decision_input_age_s']) if v.get('decision_input_age_s') else 0.0
        assert ('falls behind' in status.message) == (age > 0.3), (age, status.message)
        if int(v.get('shed_total', '0')) == 0:
            assert 'shed' not in status.message
