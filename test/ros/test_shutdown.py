# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 11.6.

start/stop cycles of the node process under traffic (simulated time, MCAP on, SIGINT and SIGTERM at
random moments): every run must exit promptly and every file must end with a valid summary and
footer (rosbag2 metadata.yaml included).
"""

from __future__ import annotations

import os
from pathlib import Path
import random
import signal
import subprocess
import sys
import threading
import time

from geometry_msgs.msg import InertiaStamped, Vector3Stamped
from mcap.reader import make_reader
from msg_adapters import inertia_to_msg, ns_to_stamp, vector_to_msg
import rclpy
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sat_equilibria_ros.logs.bag import scan
from sat_equilibria_ros.ros.qos import PUBLISHER_QOS
import yaml

from .test_node import DAMPING, J, T
from ..domains import fresh_domain

CYCLES = 10


def _traffic(domain: int, stop: threading.Event) -> None:
    """/clock at 100 Hz of simulated time, a torque each tick, an inertia every 20."""
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx, domain_id=domain)
    node = Node('traffic', context=ctx)
    try:
        clock = node.create_publisher(Clock, '/clock', 10)
        inertia = node.create_publisher(InertiaStamped, 'inertia', PUBLISHER_QOS)
        torque = node.create_publisher(Vector3Stamped, 'disturbance_torque', PUBLISHER_QOS)
        t, k = 1.0, 0
        while not stop.is_set():
            t, k = t + 0.01, k + 1
            stamp = ns_to_stamp(int(t * 1e9))
            clock.publish(Clock(clock=stamp))
            if k % 20 == 1:
                m = InertiaStamped(inertia=inertia_to_msg(J))
                m.header.stamp, m.header.frame_id = stamp, 'base_link'
                inertia.publish(m)
            m = Vector3Stamped(vector=vector_to_msg(T * (1 + 1e-3 * (k % 100))))
            m.header.stamp, m.header.frame_id = stamp, 'base_link'
            torque.publish(m)
            time.sleep(0.004)
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)


def test_start_and_stop_cycles_under_traffic_always_finish_the_log(tmp_path):
    rng = random.Random(11)
    problems = []
    for cycle in range(CYCLES):
        domain = fresh_domain()
        bag = tmp_path / f'run{cycle}'
        env = {
            **os.environ,
            'ROS_DOMAIN_ID': str(domain),
            'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
        }
        proc = subprocess.Popen(
            [
                sys.executable,
                '-m',
                'sat_equilibria_ros.ros.node',
                '--ros-args',
                '-p',
                'mcap.enabled:=true',
                '-p',
                f'mcap.path:={bag}',
                '-p',
                f'damping:={DAMPING}',
                '-p',
                'use_sim_time:=true',
                '-p',
                'mcap.flush_period_s:=0.1',
                '-p',
                'max_rate_hz:=100.0',
            ],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
        stop = threading.Event()
        feeder = threading.Thread(target=_traffic, args=(domain, stop))
        feeder.start()
        lines: list[str] = []
        started = threading.Event()

        def read_stderr(_proc=proc, _lines=lines, _started=started) -> None:
            for line in _proc.stderr:
                _lines.append(line)
                if 'started ' in line:
                    _started.set()

        reader = threading.Thread(target=read_stderr, daemon=True)
        reader.start()
        try:
            # the node's start line (its signal handling is in place), then a random moment of
            # traffic
            assert started.wait(timeout=120), (
                f'cycle {cycle}: no start line: {"".join(lines)[-500:]}'
            )
            time.sleep(rng.uniform(0.0, 1.5))
            sig = rng.choice([signal.SIGINT, signal.SIGTERM])
            t0 = time.monotonic()
            proc.send_signal(sig)
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                problems.append(f'cycle {cycle}: alive 10 s after {sig.name}')
                proc.kill()
                proc.wait()
            exit_s = time.monotonic() - t0
        finally:
            stop.set()
            feeder.join()
        files = sorted(Path(bag).glob('*.mcap'))
        reader.join(timeout=10)
        if proc.returncode != 0 or not files:
            problems.append(
                f'cycle {cycle}: rc {proc.returncode}, files {files}: {"".join(lines)[-500:]}'
            )
            continue
        for f in files:
            result = scan(f)
            with open(f, 'rb') as fh:
                summary = make_reader(fh).get_summary()
            if not result.complete or summary is None or summary.statistics is None:
                problems.append(
                    f'cycle {cycle} ({sig.name}): {f.name}: {result.reason or "no summary"}'
                )
        meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
        if meta['message_count'] != sum(scan(f).message_count for f in files) or exit_s > 5:
            problems.append(
                f'cycle {cycle}: metadata.yaml counts {meta["message_count"]}, '
                f'exit took {exit_s:.1f} s'
            )
    assert not problems, '\n'.join(problems)


# A node process whose recorder write of a torque takes half a second (a slow disk), marking
# entry and any exception raised inside it: the moment the old default SIGINT handling broke.
_SLOW_WRITER = r"""
import sys, time
from pathlib import Path
from sat_equilibria_ros.logs import recorder

mark = Path(sys.argv[1])
orig = recorder.McapRecorder.write

def write(self, topic, msg, *args, **kwargs):
    if topic.endswith("disturbance_torque"):
        mark.with_suffix(".inside").touch()
        try:
            time.sleep(0.5)
        except BaseException as err:
            mark.with_suffix(".interrupted").write_text(repr(err))
            raise
    return orig(self, topic, msg, *args, **kwargs)

recorder.McapRecorder.write = write
from sat_equilibria_ros.ros.node import main
sys.exit(main(sys.argv[2:]))
"""


def test_sigint_during_a_write_never_interrupts_it(tmp_path):
    """
    SIGINT only sets a flag: the write in progress completes and its message is recorded.

    The log is finished. Before, rclpy's default handling raised KeyboardInterrupt wherever the
    main thread was, here inside the write (and, in the reported hang, between a lock's acquire
    and the ``with`` block: the lock stayed held and closing the log waited forever).
    """
    domain = fresh_domain()
    mark = tmp_path / 'mark'
    script = tmp_path / 'slow_writer.py'
    script.write_text(_SLOW_WRITER)
    env = {
        **os.environ,
        'ROS_DOMAIN_ID': str(domain),
        'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
    }
    bag = tmp_path / 'slow'
    proc = subprocess.Popen(
        [
            sys.executable,
            str(script),
            str(mark),
            '--ros-args',
            '-p',
            'mcap.enabled:=true',
            '-p',
            f'mcap.path:={bag}',
            '-p',
            f'damping:={DAMPING}',
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    ctx = rclpy.context.Context()
    rclpy.init(context=ctx, domain_id=domain)
    node = Node('feeder', context=ctx)
    try:
        torque = node.create_publisher(Vector3Stamped, 'disturbance_torque', PUBLISHER_QOS)
        m = Vector3Stamped(vector=vector_to_msg(T))
        m.header.stamp, m.header.frame_id = ns_to_stamp(1_000_000_000), 'base_link'
        deadline = time.monotonic() + 30
        while not mark.with_suffix('.inside').exists():
            assert time.monotonic() < deadline and proc.poll() is None, (
                'the node never took the torque'
            )
            torque.publish(m)
            time.sleep(0.05)
        proc.send_signal(signal.SIGINT)  # while the write sleeps
        out, _ = proc.communicate(timeout=15)
    finally:
        proc.kill()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
    assert not mark.with_suffix('.interrupted').exists(), mark.with_suffix(
        '.interrupted'
    ).read_text()
    assert proc.returncode == 0, out[-2000:]
    (path,) = sorted(bag.glob('*.mcap'))
    assert scan(path).complete
    with open(path, 'rb') as f:
        topics = {c.topic for _, c, _ in make_reader(f).iter_messages()}
    assert '/disturbance_torque' in topics  # the message being written when SIGINT came
