# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The demo graph end to end, and what its MCAP log supports.

read-back by rosbags, offline replay round trip, the review report, kill -9 recovery and clean
shutdown of the node process, and driving a running node from a log (replay --publish).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from msg_adapters import is_no_target
import pytest
from rosbags.highlevel import AnyReader
from sat_equilibria_ros.logs.bag import read_messages, scan
from sat_equilibria_ros.review.replay import replay_offline
from sat_equilibria_ros.ros.demo import default_config, run_demo
import yaml

from ..domains import fresh_domain
from ..ros.test_node import DAMPING, J, T
from ..ros_harness import Harness


@pytest.fixture(scope='module')
def demo(tmp_path_factory):
    out = tmp_path_factory.mktemp('demo')
    # 4 orbits make ~0.9 MB: rotating at 0.3 MB gives the multi-file bag a full demo run gives
    # at 1 MB
    summary = run_demo(default_config(), out, orbits=4.0, log=lambda *_: None, max_file_mb=0.3)
    return summary


def test_demo_crosses_a_boundary_and_the_spacecraft_settles_at_the_target(demo):
    assert any('equilibria 24 → 16' in e for e in demo.events)
    assert any('OK → WARN' in e and 'near a region boundary' in e for e in demo.events)
    assert any('WARN → OK' in e for e in demo.events)
    assert demo.final_count == 16
    assert demo.settled and demo.final_angle_deg < 1.0
    assert demo.report is not None and demo.report.stat().st_size > 10_000
    assert demo.report.with_suffix('.txt').read_text().count('region changes: 1') == 1


def test_the_demo_forecast_at_1_5_orbits_puts_the_crossing_within_5_percent(demo):
    """
    Issue 21.

    The lead time the node gives at 1.5 orbits, against when the 24 → 16 crossing happened in the
    same run (2.23 orbits).
    """
    assert demo.forecast_made_at is not None and 1.5 <= demo.forecast_made_at < 1.6
    assert demo.crossing_at is not None and abs(demo.crossing_at - 2.23) < 0.02
    assert abs(demo.forecast_crossing - demo.crossing_at) <= 0.05 * demo.crossing_at
    assert demo.forecast_low <= demo.forecast_crossing <= demo.forecast_high


def test_demo_log_is_one_rotated_bag_that_rosbags_reads_whole(demo):
    from rosbags.rosbag2 import Reader

    assert demo.bag_dir is not None and len(demo.mcap_files) >= 3
    assert [p.name for p in demo.mcap_files] == [
        f'advisor_{i}.mcap' for i in range(len(demo.mcap_files))
    ]
    assert all(p.parent == demo.bag_dir and scan(p).complete for p in demo.mcap_files)
    ours: dict[str, int] = {}
    per_file = []
    for path in demo.mcap_files:
        per_file.append(0)
        for m in read_messages(path):
            ours[m.topic] = ours.get(m.topic, 0) + 1
            per_file[-1] += 1
    info = yaml.safe_load((demo.bag_dir / 'metadata.yaml').read_text())[
        'rosbag2_bagfile_information'
    ]
    assert info['version'] == 9 and info['storage_identifier'] == 'mcap'
    assert info['relative_file_paths'] == [p.name for p in demo.mcap_files]
    assert [f['message_count'] for f in info['files']] == per_file
    # rosbag2's own reader logic, independently implemented: the directory is one bag
    with Reader(demo.bag_dir) as bag:
        # metadata.yaml counts; topics subscribed but silent (rotor momentum here) are listed
        # with 0
        assert {c.topic: c.msgcount for c in bag.connections if c.msgcount} == ours
        assert bag.message_count == sum(ours.values())
    with AnyReader([demo.bag_dir]) as reader:
        topics = {c.topic: c.msgtype for c in reader.connections}
        assert topics['/disturbance_torque'] == 'geometry_msgs/msg/Vector3Stamped'
        assert topics['/target_attitude'] == 'geometry_msgs/msg/QuaternionStamped'
        assert topics['/classification'] == 'diagnostic_msgs/msg/DiagnosticStatus'
        assert topics['/equilibria_markers'] == 'visualization_msgs/msg/MarkerArray'
        read: dict[str, int] = {}
        stamps = []
        for conn, t, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)  # every message decodes
            read[conn.topic] = read.get(conn.topic, 0) + 1
            stamps.append(t)
            if conn.topic == '/target_attitude':
                q = msg.quaternion
                assert abs(math.hypot(q.x, q.y, q.z, q.w) - 1.0) < 1e-12
    assert stamps == sorted(stamps)
    assert read == ours
    assert read['/target_attitude'] > 100


def test_offline_replay_of_the_demo_log_reproduces_every_output(demo, tmp_path):
    report = replay_offline([demo.bag_dir], tmp_path / 'replayed')  # the bag directory, all files
    assert report.inputs > 500 and report.rejected == 0
    assert report.compared == report.recorded_outputs > 100 and report.unmatched == 0
    assert (
        report.changed_counts == [] and report.changed_targets == [] and report.differences == []
    )
    assert (
        report.classifications > report.compared
    )  # every classification too (the updates included)
    (out,) = report.out_files
    assert scan(out).complete
    assert sum(1 for m in read_messages(out) if m.topic == '/target_attitude') >= report.compared


def test_replay_with_other_parameters_reports_the_changes(demo):
    report = replay_offline(demo.mcap_files, overrides={'damping': 0.0})
    # without damping nothing is asymptotically stable: every recorded target disappears
    assert len(report.changed_targets) == report.compared
    assert all(math.isinf(a) for _, a in report.changed_targets)


def test_report_command(demo, tmp_path):
    out = tmp_path / 'r.png'
    p = subprocess.run(
        [
            sys.executable,
            '-m',
            'sat_equilibria_ros',
            'report',
            str(demo.bag_dir),
            '--out',
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    assert out.is_file() and 'R24 → R16' in p.stdout


def _spawn_node(
    tmp_path: Path, domain: int, flush: float, *extra: str
) -> tuple[subprocess.Popen, Path]:
    # (inputs never go stale, stale_timeout_s 0: _feed sends its one inertia first, and on a
    # loaded machine the feed can take longer than the default 5 s — a withdrawal is not the
    # answer these tests count)
    prefix = tmp_path / 'node'
    env = {
        **os.environ,
        'ROS_DOMAIN_ID': str(domain),
        'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
    }
    cmd = [
        sys.executable,
        '-m',
        'sat_equilibria_ros.ros.node',
        '--ros-args',
        '-p',
        'mcap.enabled:=true',
        '-p',
        f'mcap.path:={prefix}',
        '-p',
        f'mcap.flush_period_s:={flush}',
        '-p',
        f'damping:={DAMPING}',
        '-p',
        'stale_timeout_s:=0.0',
        *(a for e in extra for a in ('-p', e)),
    ]
    return subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT), prefix


def _feed(domain: int, n: int, enough=None) -> int:
    """
    Publish an inertia and n torques to the node process; return how many targets it published.

    Each torque is sent once the previous one is answered; the count is exactly n (or, with
    ``enough``, as many as torques were sent until ``enough(answers)`` held).

    The node's inputs are best effort: what is sent before its side of discovery has completed
    may be lost, so each input is repeated until the node answers — the *same* message (same
    stamp, same value), which the node does not answer twice (``AdvisorState._store``: the same
    message again is nothing new), so that a late answer to a first try cannot be a second
    target.  Every target is counted: the subscription keeps every message (reliable, transient
    local like the node's publisher, a deep queue — a depth-1 reader would merge two targets that
    arrive between two of its turns into one).  After the n-th answer, a quiet second: no target
    beyond the n answers.
    """
    from geometry_msgs.msg import QuaternionStamped
    from msg_adapters import inertia_to_msg, vector_to_msg
    import rclpy
    from rclpy.node import Node
    from rclpy.qos import HistoryPolicy, QoSProfile
    from sat_equilibria_ros.ros.node import LATCHED_QOS, PUBLISHER_QOS

    from ..ros_harness import stamp

    ctx = rclpy.context.Context()
    rclpy.init(context=ctx, domain_id=domain)
    node = Node('feeder', context=ctx)
    try:
        from geometry_msgs.msg import InertiaStamped, Vector3Stamped

        got: list = []
        every = QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=1000,
            reliability=LATCHED_QOS.reliability,
            durability=LATCHED_QOS.durability,
        )
        sub = node.create_subscription(QuaternionStamped, 'target_attitude', got.append, every)
        p_i = node.create_publisher(InertiaStamped, 'inertia', PUBLISHER_QOS)
        p_t = node.create_publisher(Vector3Stamped, 'disturbance_torque', PUBLISHER_QOS)
        exe = rclpy.executors.SingleThreadedExecutor(context=ctx)
        exe.add_node(node)
        deadline = time.monotonic() + 120  # generous: CI machines are loaded
        while not (
            p_t.get_subscription_count()
            and p_i.get_subscription_count()
            and sub.get_publisher_count()
        ):
            assert time.monotonic() < deadline, "the node's topics never matched the feeder's"
            exe.spin_once(timeout_sec=0.05)
        inertia = InertiaStamped(inertia=inertia_to_msg(J))
        inertia.header.stamp, inertia.header.frame_id = stamp(1.0), 'base_link'
        for k in range(n):
            torque = Vector3Stamped(vector=vector_to_msg(T * (1 + 0.01 * k)))
            torque.header.stamp, torque.header.frame_id = stamp(2.0 + k), 'base_link'
            while len(got) <= k:
                assert time.monotonic() < deadline, f'node answered {len(got)} of {n}'
                if k == 0:
                    p_i.publish(inertia)
                p_t.publish(torque)
                until = time.monotonic() + 1.0
                while len(got) <= k and time.monotonic() < until:
                    exe.spin_once(timeout_sec=0.05)
            if enough is not None and enough(k + 1):
                n = k + 1
                break
        quiet = time.monotonic() + 1.0
        while time.monotonic() < quiet:
            exe.spin_once(timeout_sec=0.05)
        assert len(got) == n, f'{len(got)} targets for {n} torques'
        assert [m.header.stamp.sec for m in got] == [2 + k for k in range(n)]
        assert not any(is_no_target(m) for m in got)
        exe.shutdown()
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
    return len(got)


def _wait_until_on_disk(directory: Path, topic: str, count: int, timeout: float = 60.0) -> None:
    """
    Wait until the node's files in ``directory`` hold ``count`` messages of ``topic``.

    The files are the ones the node is writing; the messages are flushed: a reader of the files
    finds them.
    """
    deadline = time.monotonic() + timeout
    seen = None
    while True:
        try:
            seen = sum(
                1
                for f in directory.glob('*.mcap')
                for _ in read_messages(f, topics=[topic], deserialize=False)
            )
        except Exception as err:  # (a file just created, not yet MCAP)
            seen = repr(err)
        if seen == count:
            return
        assert time.monotonic() < deadline, f'after {timeout} s on disk: {seen} of {count} {topic}'
        time.sleep(0.05)


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_node_process_finishes_its_log_on_sigint_and_sigterm(tmp_path, sig):
    domain = fresh_domain()
    proc, prefix = _spawn_node(tmp_path, domain, flush=1.0)
    try:
        answered = _feed(domain, 5)
        proc.send_signal(sig)
        proc.wait(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 0
    (path,) = sorted((tmp_path / 'node').glob('*.mcap'))
    assert scan(path).complete, scan(path).reason
    targets = [m.msg for m in read_messages(path) if m.topic == '/target_attitude']
    # every answer, then NO TARGET at exit: a controller holding the target must not keep
    # steering to it
    assert len(targets) == answered + 1 and answered >= 5
    assert not any(is_no_target(t) for t in targets[:-1]) and is_no_target(targets[-1])
    last = [m.msg for m in read_messages(path) if m.topic == '/classification'][-1]
    assert {kv.key: kv.value for kv in last.values}['status'] == 'shutdown'


def test_after_kill_9_everything_up_to_the_last_flush_is_recoverable(tmp_path):
    domain = fresh_domain()
    proc, prefix = _spawn_node(tmp_path, domain, flush=0.2)
    try:
        answered = _feed(domain, 6)
        _wait_until_on_disk(prefix, '/target_attitude', answered)  # the health timer flushes
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        proc.kill()
    (path,) = sorted((tmp_path / 'node').glob('*.mcap'))
    assert not scan(path).complete
    targets = [m for m in read_messages(path) if m.topic == '/target_attitude']
    assert len(targets) == answered >= 6
    out = tmp_path / 'recovered.mcap'
    p = subprocess.run(
        [sys.executable, '-m', 'sat_equilibria_ros', 'recover', str(path), str(out)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode == 0, p.stderr
    assert scan(out).complete

    with AnyReader([out]) as reader:
        assert sum(1 for c, _, _ in reader.messages() if c.topic == '/target_attitude') == answered


def test_after_kill_9_recover_makes_the_bag_directory_whole_again(tmp_path):
    """
    A rotating recording killed mid-file.

    ``recover DIR`` finishes the last file in place and rewrites metadata.yaml; rosbags then reads
    the directory as one bag, every message.
    """
    from rosbags.rosbag2 import Reader

    domain = fresh_domain()
    # a file every few solves (0.08 MB: a file's fixed part — schemas, channels, the parameters
    # record — is ~42 kB now; at 0.01 MB every message had a file of its own: ~300 files, two
    # fsyncs each, 12 solves took minutes on a loaded machine); how many solves fill a file
    # depends on how much of it the flushes compressed: solves until the third file (6 at least)
    proc, bag_dir = _spawn_node(tmp_path, domain, 0.2, 'mcap.max_file_mb:=0.08')
    try:
        answered = _feed(
            domain, 60, enough=lambda k: k >= 6 and len(list(bag_dir.glob('*.mcap'))) >= 3
        )
        _wait_until_on_disk(bag_dir, '/target_attitude', answered)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        proc.kill()
    files = sorted(bag_dir.glob('*.mcap'), key=lambda p: int(p.stem.rsplit('_', 1)[1]))
    assert (
        len(files) >= 3
        and not scan(files[-1]).complete
        and all(scan(f).complete for f in files[:-1])
    )
    p = subprocess.run(
        [sys.executable, '-m', 'sat_equilibria_ros', 'recover', str(bag_dir)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode == 0, p.stderr
    assert (
        all(scan(f).complete for f in files) and (bag_dir / f'{files[-1].name}.damaged').is_file()
    )
    info = yaml.safe_load((bag_dir / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert info['relative_file_paths'] == [f.name for f in files]
    ours = sum(1 for f in files for _ in read_messages(f))
    targets = sum(1 for f in files for m in read_messages(f) if m.topic == '/target_attitude')
    with Reader(bag_dir) as bag:
        assert bag.message_count == ours, (bag.message_count, ours)
        assert (
            sum(c.msgcount for c in bag.connections if c.topic == '/target_attitude')
            == targets
            == answered
        ), ([(c.topic, c.msgcount) for c in bag.connections], targets, answered)
    with AnyReader([bag_dir]) as reader:
        assert sum(1 for c, _, _ in reader.messages() if c.topic == '/target_attitude') == answered


def test_replay_publish_drives_a_running_node(demo):
    """The demo log's inputs republished 5000× faster into a fresh in-process node."""
    h = Harness({'damping': DAMPING, 'max_rate_hz': 1000.0})
    try:
        env = {**os.environ, 'ROS_DOMAIN_ID': str(h.domain_id)}
        proc = subprocess.Popen(
            [
                sys.executable,
                '-m',
                'sat_equilibria_ros',
                'replay',
                '--publish',
                str(demo.bag_dir),
                '--rate',
                '5000',
            ],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        assert h.spin_until(lambda: len(h.received['target_attitude']) > 20, timeout=60)
        out, _ = proc.communicate(timeout=60)
        assert proc.returncode == 0, out
        assert 'republished' in out
        assert h.node.state.ready and sum(h.node.rejected.values()) == 0
    finally:
        h.close()


def test_replay_follows_parameter_changes_made_while_recording(tmp_path):
    """Damping switched off mid-log: the replay must re-solve the later inputs without it."""
    from rclpy.parameter import Parameter

    h = Harness(
        {
            'damping': DAMPING,
            'max_rate_hz': 1000.0,
            'mcap.enabled': True,
            'mcap.path': str(tmp_path / 'p'),
        }
    )
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: len(h.received['target_attitude']) == 1)
        assert h.node.set_parameters([Parameter('damping', value=0.0)])[0].successful
        # the change is solved at once (inputs of stamp 2), then the new torque (stamp 3)
        assert h.spin_until(lambda: len(h.received['equilibria']) == 2)
        h.send_torque(T * 1.01, 3.0)
        assert h.spin_until(lambda: len(h.received['equilibria']) == 3)
        h.spin_for(0.3)
        # undamped: nothing asymptotically stable, the target is withdrawn at both
        targets = h.received['target_attitude']
        assert [is_no_target(m) for m in targets] == [False, True, True]
        assert [m.header.stamp.sec for m in targets] == [2, 2, 3]
    finally:
        h.close()
    files = sorted((tmp_path / 'p').glob('*.mcap'))
    report = replay_offline(files)
    # every decision compared, the two NO TARGETs included (the change's and the new torque's)
    assert report.compared == report.recorded_outputs == 3 and report.unmatched == 0
    assert (
        report.changed_targets == [] and report.changed_counts == [] and report.differences == []
    )
    # the recorded change reads with rosbags too (rclpy's ParameterValue bytes, cut to size:
    # logs/cdr.py)
    with AnyReader([tmp_path / 'p']) as reader:
        events = [
            reader.deserialize(raw, c.msgtype)
            for c, _, raw in reader.messages()
            if c.topic == '/parameter_events'
        ]
    changed = [(p.name, p.value.double_value) for e in events for p in e.changed_parameters]
    assert ('damping', 0.0) in changed


def test_replay_of_a_parameter_change_without_a_new_input(tmp_path):
    """The node re-solves its current inputs after a change; the replay must do the same."""
    from rclpy.parameter import Parameter

    h = Harness(
        {
            'damping': 0.0,
            'max_rate_hz': 1000.0,
            'mcap.enabled': True,
            'mcap.path': str(tmp_path / 'q'),
        }
    )
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: len(h.received['equilibria']) == 1)
        h.spin_until(lambda: h.received['target_attitude'])
        # undamped: nothing asymptotically stable, explicitly no target
        assert [is_no_target(m) for m in h.received['target_attitude']] == [True]
        assert h.node.set_parameters([Parameter('damping', value=DAMPING)])[0].successful
        assert h.spin_until(lambda: len(h.received['target_attitude']) == 2)
        assert not is_no_target(h.received['target_attitude'][-1])
    finally:
        h.close()
    report = replay_offline(sorted((tmp_path / 'q').glob('*.mcap')))
    assert report.changed_targets == [] and report.changed_counts == [] and report.solves == 2
    assert report.compared == report.recorded_outputs == 2 and report.differences == []
