# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The node under attack (issue 9).

Withdrawn targets, poisoned state, far-future stamps and clock resets, lost inputs, log-path
failures and a full disk, an idle rate timer, simulated time without /clock, and a fuzz run that
checks the latched target after every message.

Each test fails without the fix it names.  Independent checks use the core solver directly
(``solve_dimensional`` + ``assess_batch``), not the node's engine.
"""

from __future__ import annotations

import errno
import math
import os
from pathlib import Path
import random
import shutil
import subprocess
import time

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from msg_adapters import is_no_target, target_from_msg, vector_to_msg
import numpy as np
import pytest
from rosgraph_msgs.msg import Clock
from sat_equilibria_ros.advisor.engine import Level
from sat_equilibria_ros.core.attitude import dcm_from_quaternion_xyzw, rotation_angle
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.solve import solve_dimensional, Status
from sat_equilibria_ros.core.stability import assess_batch
from sat_equilibria_ros.errors import SolverError
from sat_equilibria_ros.logs.bag import read_messages
from sat_equilibria_ros.review.replay import replay_offline
from sat_equilibria_ros.ros.node import LATCHED_QOS, PUBLISHER_QOS

from .test_node import DAMPING, J, q_of, T, values, W0
from ..ros_harness import Harness, stamp


@pytest.fixture
def h():
    harness = Harness({'damping': DAMPING, 'max_rate_hz': 1000.0})
    yield harness
    harness.close()


def diagnostics_with(h: Harness, predicate) -> bool:
    return any(predicate(st) for arr in h.received['/diagnostics'] for st in arr.status)


def start(h: Harness, t_inertia: float = 1.0, t_torque: float = 2.0) -> np.ndarray:
    h.send_inertia(J, t_inertia)
    h.send_torque(T, t_torque)
    assert h.spin_until(lambda: h.received['target_attitude'] and h.received['classification'])
    assert not is_no_target(h.received['target_attitude'][-1])
    return q_of(h.received['target_attitude'][-1])


def expected_stable(inertia, torque, damping=DAMPING, w0=W0) -> np.ndarray:
    """Independent: the asymptotically stable equilibria (DCMs) of these inputs, core solver."""
    sol = solve_dimensional(Spacecraft(inertia), torque, w0)
    if sol.status is not Status.ISOLATED or sol.count == 0:
        return np.empty((0, 3, 3))
    batch = assess_batch(
        sol.equilibria.dcm, damping, inertia=sol.spacecraft.inertia, mean_motion=w0
    )
    return sol.equilibria.dcm[batch.stable_mask]


# --------------------------------------------------------------------------- 9.1 withdrawn target


@pytest.mark.parametrize('case', ['undamped', 'equal_moments'])
def test_no_stable_equilibrium_or_equal_moments_withdraw_the_latched_target(h, case):
    from rclpy.parameter import Parameter

    start(h)
    n = len(h.received['target_attitude'])
    if case == 'undamped':
        assert h.node.set_parameters([Parameter('damping', value=0.0)])[0].successful
    else:
        h.send_inertia(np.diag([10.0, 10.0, 3.0]), 3.0)
    assert h.spin_until(lambda: len(h.received['target_attitude']) > n)
    assert is_no_target(h.received['target_attitude'][-1])
    late: list = []
    h.probe.create_subscription(QuaternionStamped, 'target_attitude', late.append, LATCHED_QOS)
    assert h.spin_until(lambda: late)
    assert target_from_msg(late[-1]) is None  # a late joiner can never take the old target
    assert h.spin_until(lambda: h.received['classification'][-1].level != DiagnosticStatus.OK)


# --------------------------------------------------------------------------- 9.2 poisoned state


def test_huge_inertia_is_rejected_at_the_door_and_the_good_state_kept(h):
    good = start(h)
    h.send_inertia(np.diag([9e307, 1.0e308, 5e307]), 3.0)
    assert h.spin_until(lambda: h.node.rejected.get('/inertia') == 1)
    assert h.spin_until(
        lambda: diagnostics_with(
            h,
            lambda st: (
                st.level == DiagnosticStatus.ERROR
                and 'out' in st.message
                and 'range' in st.message
            ),
        )
    )
    np.testing.assert_array_equal(h.node.state.inertia.value.inertia, 0.5 * J + 0.5 * J.T)
    # the next good torque is solved with the good inertia
    h.send_torque(T * 1.001, 4.0)
    assert h.spin_until(lambda: h.received['target_attitude'][-1].header.stamp.sec == 4)
    target = target_from_msg(h.received['target_attitude'][-1])
    stable = expected_stable(J, T * 1.001)
    assert target is not None and min(rotation_angle(stable, _dcm(target))) < 1e-9
    assert not np.allclose(target, good, atol=0)  # (a new solve, not the old message)


def test_a_torque_overflowing_the_dimensionless_form_is_rejected_at_the_door(h):
    start(h)
    h.send_torque([1e306, 0.0, 0.0], 3.0)  # finite, but a = T/(ω0²(C−B)) overflows
    assert h.spin_until(lambda: h.node.rejected.get('/disturbance_torque') == 1)
    assert 'overflows' in h.node.last_rejection
    np.testing.assert_array_equal(h.node.state.torque.value, T)
    # a huge torque whose a is still finite is a physical answer: far beyond existence, none
    h.send_torque([1e300, 0.0, 0.0], 4.0)
    assert h.spin_until(
        lambda: values(h.received['classification'][-1]).get('equilibria_count') == '0'
    )
    assert h.received['classification'][-1].level == DiagnosticStatus.ERROR
    assert 'existence bound' in h.received['classification'][-1].message
    assert is_no_target(h.received['target_attitude'][-1])


def test_a_solver_failure_is_an_error_withdraws_the_target_and_restores_the_good_inputs(
    h, monkeypatch
):
    start(h)
    engine = h.node.engine
    real = engine.advise

    def failing(spacecraft, torque, attitude, rotor=None):
        if torque[0] > 0:  # this torque makes "the solver" fail
            raise SolverError('injected failure')
        return real(spacecraft, torque, attitude, rotor)

    monkeypatch.setattr(engine, 'advise', failing)
    n = len(h.received['target_attitude'])
    h.send_torque(-T, 3.0)
    assert h.spin_until(
        lambda: (
            len(h.received['target_attitude']) > n
            and h.received['classification'][-1].level == DiagnosticStatus.ERROR
        )
    )
    assert is_no_target(h.received['target_attitude'][-1])
    status = h.received['classification'][-1]
    assert 'solver failed' in status.message and values(status)['status'] == 'solver_failed'
    assert h.spin_until(
        lambda: diagnostics_with(
            h, lambda st: st.level == DiagnosticStatus.ERROR and 'solver failed' in st.message
        )
    )
    np.testing.assert_array_equal(h.node.state.torque.value, T)  # the failing input did not stay
    assert h.node.solve_failures == 1
    h.send_torque(T * 0.999, 4.0)  # the next good input is advised again
    assert h.spin_until(lambda: h.received['target_attitude'][-1].header.stamp.sec == 4)
    assert not is_no_target(h.received['target_attitude'][-1])
    assert h.spin_until(lambda: h.received['classification'][-1].level == DiagnosticStatus.OK)


# --------------------------------------------------------------------------- 9.3 stamps and clocks


def _sim_harness(**params) -> tuple[Harness, object]:
    h = Harness({'damping': DAMPING, 'max_rate_hz': 1000.0, 'use_sim_time': True, **params})
    clock = h.probe.create_publisher(Clock, '/clock', 10)
    assert h.spin_until(lambda: clock.get_subscription_count() > 0)
    return h, clock


def _set_clock(h: Harness, clock, sec: float) -> None:
    clock.publish(Clock(clock=stamp(sec)))
    want = int(round(sec * 1e9))
    assert h.spin_until(lambda: h.node.get_clock().now().nanoseconds == want)


def test_a_far_future_stamp_is_rejected_and_a_clock_reset_does_not_lock_a_topic(tmp_path):
    h, clock = _sim_harness(**{'mcap.enabled': True, 'mcap.path': str(tmp_path / 'bag')})
    try:
        _set_clock(h, clock, 100.0)
        start(h, 99.0, 100.0)
        h.send_torque(T * 1.01, 2**31 - 1)  # one far-future stamp
        assert h.spin_until(lambda: h.node.rejected.get('/disturbance_torque') == 1)
        assert 'ahead of the clock' in h.node.last_rejection
        h.send_torque(T * 1.02, 101.0)  # correctly stamped torques are still accepted
        _set_clock(
            h, clock, 101.0
        )  # (re-solves are rate limited in ROS time: simulated time moves on)
        assert h.spin_until(lambda: h.received['target_attitude'][-1].header.stamp.sec == 101)
        # the simulation restarts (a bag loops): /clock jumps back to 5 s
        _set_clock(h, clock, 5.0)
        h.send_torque(T * 1.03, 5.0)
        assert h.spin_until(lambda: h.received['target_attitude'][-1].header.stamp.sec in (5, 99))
        np.testing.assert_array_equal(h.node.state.torque.value, T * 1.03)
        assert h.node.state.time_jumps >= 1 and h.node.rejected.get('/disturbance_torque') == 1
    finally:
        h.close()
    # the jump's reading is in the log, and the replay re-bases on it as the node did
    files = sorted((tmp_path / 'bag').glob('*.mcap'))
    jumps = [m for f in files for m in read_messages(f) if m.topic == '/clock_jumps']
    assert jumps and jumps[0].type_name == 'rosgraph_msgs/msg/Clock'
    assert (jumps[0].msg.clock.sec, jumps[0].msg.clock.nanosec) == (5, 0)
    assert jumps[0].log_time_ns == jumps[0].publish_time_ns == 5 * 10**9
    report = replay_offline(files)
    assert report.differences == [] and report.rejected == 1, report.text()


def test_use_sim_time_without_clock_keeps_diagnostics_coming_and_says_why():
    h = Harness({'use_sim_time': True})
    try:
        assert h.spin_until(
            lambda: diagnostics_with(h, lambda st: 'no /clock' in st.message), timeout=20.0
        )
        assert len(h.received['/diagnostics']) >= 2  # the 1 Hz health does not freeze
    finally:
        h.close()


def test_stale_torque_withdraws_the_target_and_a_fresh_one_restores_it():
    h = Harness({'damping': DAMPING, 'max_rate_hz': 1000.0, 'stale_timeout_s': 0.5})
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: h.received['target_attitude'])
        assert not is_no_target(h.received['target_attitude'][-1])
        # inertia and torque stop: after the timeout the target is withdrawn, the classification
        # STALE
        assert h.spin_until(lambda: is_no_target(h.received['target_attitude'][-1]))
        assert h.spin_until(
            lambda: h.received['classification'][-1].level == DiagnosticStatus.STALE
        )
        assert 'stale' in h.received['classification'][-1].message
        n = len(h.received['target_attitude'])
        h.send_attitude(
            [0.0, 0.0, 0.0, 1.0], 3.0
        )  # an attitude alone does not revive stale advice
        assert h.spin_until(
            lambda: h.node.received['/attitude'] == 1 and h.node.idle
        )  # taken, decided on
        h.spin_for(0.3)  # (what it would have published would be on its way)
        assert len(h.received['target_attitude']) == n
        h.send_inertia(J, 4.0)
        h.send_torque(T, 4.0)
        assert h.spin_until(lambda: not is_no_target(h.received['target_attitude'][-1]))
        assert h.received['target_attitude'][-1].header.stamp.sec == 4
    finally:
        h.close()


# --------------------------------------------------------------------------- 9.4 losses


def test_lost_inputs_are_counted_and_a_burst_at_the_maximum_rate_loses_nothing_logged(tmp_path):
    from sat_equilibria_ros.ros.qos import INPUT_DEPTH, MAX_INPUT_RATE_HZ

    h = Harness(
        {
            'damping': DAMPING,
            'max_rate_hz': 10.0,
            'mcap.enabled': True,
            'mcap.path': str(tmp_path / 'b'),
        }
    )
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 1.5)
        assert h.spin_until(lambda: h.node.received.get('/disturbance_torque') == 1)
        # one second at the maximum rate while the node is busy (not spinning): all kept
        n = MAX_INPUT_RATE_HZ
        t0 = time.perf_counter()
        for k in range(n):
            h.send_torque(T * (1 + 1e-4 * k), 2.0 + k / MAX_INPUT_RATE_HZ)
            while time.perf_counter() < t0 + (k + 1) / MAX_INPUT_RATE_HZ:
                pass
        assert h.spin_until(
            lambda: h.node.received.get('/disturbance_torque') == n + 1, timeout=20.0
        )
        assert sum(h.node.lost.values()) == 0
        # overflow the queue on purpose: every input beyond it is counted as lost, exactly
        extra = INPUT_DEPTH + 500
        for k in range(extra):
            h.send_torque(T * (1 + 1e-4 * k), 10.0 + k * 1e-4)
        assert h.spin_until(
            lambda: h.node.received.get('/disturbance_torque') == n + 1 + INPUT_DEPTH, timeout=20.0
        )
        assert h.spin_until(lambda: h.node.lost['/disturbance_torque'] == extra - INPUT_DEPTH)
        h.spin_for(0.2)  # and no more
        assert h.node.lost['/disturbance_torque'] == extra - INPUT_DEPTH
        assert h.spin_until(
            lambda: diagnostics_with(
                h, lambda st: 'lost' in st.message and st.level == DiagnosticStatus.WARN
            )
        )
    finally:
        h.close()
    logged = sum(
        1
        for f in sorted((tmp_path / 'b').glob('*.mcap'))
        for m in read_messages(f)
        if m.topic == '/disturbance_torque'
    )
    assert logged == n + 1 + INPUT_DEPTH  # every input that reached the node is in the log


# -------------------------------------------------------------------------- 9.5 recording failures


@pytest.mark.parametrize(
    'path', ['/proc/sat_equilibria_test/advisor', 'FILE_AS_PARENT', 'UNDER_ROS_HOME']
)
def test_an_unwritable_log_path_still_advises_and_says_recording_is_off(
    tmp_path, path, monkeypatch
):
    if (
        path == 'UNDER_ROS_HOME'
    ):  # an empty mcap.path records under $ROS_HOME: here an unwritable one
        monkeypatch.setenv('ROS_HOME', '/proc/sat_equilibria_test')
        monkeypatch.setenv(
            'ROS_LOG_DIR', str(tmp_path / 'ros_log')
        )  # (rcl's own log stays writable)
        path = ''
    if path == 'FILE_AS_PARENT':
        (tmp_path / 'afile').write_text('x')
        path = str(tmp_path / 'afile' / 'advisor')
    h = Harness({'damping': DAMPING, 'mcap.enabled': True, 'mcap.path': path})
    try:
        start(h)
        assert h.node.recorder is None
        assert h.spin_until(
            lambda: diagnostics_with(
                h,
                lambda st: (
                    st.name.endswith('recording')
                    and st.level == DiagnosticStatus.ERROR
                    and 'recording off' in st.message
                ),
            )
        )
    finally:
        h.close()


class _FullDisk:
    """A file whose writes fail with ENOSPC while ``full[0]`` is set (fault injection)."""

    def __init__(self, real, full: list[bool]):
        self._real, self._full = real, full

    def write(self, data):
        if self._full[0]:
            raise OSError(errno.ENOSPC, 'No space left on device')
        return self._real.write(data)

    def flush(self):
        if self._full[0]:
            raise OSError(errno.ENOSPC, 'No space left on device')
        return self._real.flush()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._real.close()

    def __getattr__(self, name):
        return getattr(self._real, name)


def _check_suspend_and_resume(h: Harness, make_full, make_space, files_glob) -> None:
    start(h)
    make_full()
    for k in range(30):
        h.send_torque(T * (1 + 1e-3 * k), 3.0 + k)
        h.spin_for(0.02)
    assert h.spin_until(lambda: h.node.recorder.error is not None)
    assert h.spin_until(
        lambda: diagnostics_with(
            h,
            lambda st: (
                st.name.endswith('recording')
                and st.level == DiagnosticStatus.ERROR
                and 'suspended' in st.message
                and 'retrying' in st.message
            ),
        )
    )
    assert not is_no_target(h.received['target_attitude'][-1])  # advising goes on
    n_files = len(h.node.recorder.files)
    make_space()
    assert h.spin_until(lambda: h.node.recorder.error is None)
    assert len(h.node.recorder.files) == n_files + 1
    h.send_torque(T, 100.0)
    assert h.spin_until(lambda: h.received['target_attitude'][-1].header.stamp.sec == 100)
    h.node.close()
    last = h.node.recorder.files[-1]
    assert any(
        m.topic == '/disturbance_torque' and m.msg.header.stamp.sec == 100
        for m in read_messages(last)
    )
    for (
        f
    ) in files_glob():  # every file is readable (the one cut by the failure up to its last flush)
        list(read_messages(f))


def test_a_full_disk_suspends_recording_and_it_resumes_when_space_returns(tmp_path, monkeypatch):
    """Fault injection: the recorder's files fail with ENOSPC, then recover."""
    import sat_equilibria_ros.logs.mcap_file as mcap_file_module
    import sat_equilibria_ros.logs.recorder as recorder_module

    full = [False]
    real_open = open
    for module in (mcap_file_module, recorder_module):  # the MCAP files and metadata.yaml
        monkeypatch.setattr(
            module, 'open', lambda *a, **k: _FullDisk(real_open(*a, **k), full), raising=False
        )
    h = Harness(
        {
            'damping': DAMPING,
            'max_rate_hz': 1000.0,
            'mcap.enabled': True,
            'mcap.path': str(tmp_path / 'd'),
            'mcap.flush_period_s': 0.01,
        }
    )
    try:
        _check_suspend_and_resume(
            h,
            lambda: full.__setitem__(0, True),
            lambda: full.__setitem__(0, False),
            lambda: sorted((tmp_path / 'd').glob('*.mcap')),
        )
    finally:
        h.close()


def _can_mount_tmpfs(target: Path) -> bool:
    target.mkdir(parents=True, exist_ok=True)
    if shutil.which('mount') is None or os.geteuid() != 0:
        return False
    return (
        subprocess.run(
            ['mount', '-t', 'tmpfs', '-o', 'size=2m', 'tmpfs', str(target)], capture_output=True
        ).returncode
        == 0
    )


def test_a_real_full_file_system_suspends_and_resumes_recording(tmp_path):
    """A 2 MiB tmpfs filled up by another file, then emptied: the real ENOSPC path."""
    mnt = tmp_path / 'small'
    if not _can_mount_tmpfs(mnt):
        pytest.skip('cannot mount a tmpfs here (needs root); covered by the fault-injection test')
    try:
        h = Harness(
            {
                'damping': DAMPING,
                'max_rate_hz': 1000.0,
                'mcap.enabled': True,
                'mcap.path': str(mnt / 'd'),
                'mcap.flush_period_s': 0.01,
            }
        )
        filler = mnt / 'filler'

        def fill():
            f = open(filler, 'wb')  # (no "with": closing a file on a full disk raises too)
            try:
                while True:
                    f.write(b'\0' * 65536)
                    f.flush()
            except OSError:
                pass
            try:
                f.close()
            except OSError:
                pass

        try:
            _check_suspend_and_resume(
                h, fill, lambda: filler.unlink(), lambda: sorted((mnt / 'd').glob('*.mcap'))
            )
        finally:
            h.close()
    finally:
        subprocess.run(['umount', '-l', str(mnt)], capture_output=True)


# --------------------------------------------------------------------------- 9.8 idle timer


def test_an_idle_node_at_max_rate_1000_hz_does_not_burn_a_core():
    h = Harness({'damping': DAMPING, 'max_rate_hz': 1000.0})
    try:
        start(h)
        for k in range(
            50
        ):  # faster than max_rate_hz: solves are deferred, the rate timer armed and fired
            h.send_torque(T * (1 + 1e-3 * k), 3.0 + 1e-4 * k)
        assert h.spin_until(
            lambda: h.node.idle and h.received['target_attitude'][-1].header.stamp.nanosec > 0
        )
        assert h.node._rate_timer.is_canceled()  # idle again: the one-shot timer is off
        h.spin_for(0.5)
        cpu0, wall0 = time.process_time(), time.perf_counter()
        h.spin_for(2.0)
        share = (time.process_time() - cpu0) / (time.perf_counter() - wall0)
        # measured: a 1 kHz timer left running costs ~98 % of a core; idle, the harness's own
        # polling (spin_once every 10 ms) costs 11–28 % as this VM's speed drifts
        assert share < 0.5, f'idle node used {share:.0%} of a core'
    finally:
        h.close()


# --------------------------------------------------------------------------- fuzz


def _dcm(q) -> np.ndarray:
    from sat_equilibria_ros.core.attitude import dcm_from_quaternion_xyzw

    return dcm_from_quaternion_xyzw(np.asarray(q, float))


def _expected_stable_dcms(inputs: dict) -> np.ndarray:
    """
    Return the asymptotically stable equilibria of the inputs the test knows are in force.

    They are computed independently of the node.
    """
    if inputs['rotor'] is not None and np.any(inputs['rotor']):
        from sat_equilibria_ros.core.gyrostat import assess_gyrostat, solve_gyrostat

        sol = solve_gyrostat(Spacecraft(inputs['inertia']), inputs['rotor'], W0, inputs['torque'])
        return (
            sol.equilibria.dcm[assess_gyrostat(sol, DAMPING).stable_mask]
            if sol.count
            else np.empty((0, 3, 3))
        )
    return expected_stable(inputs['inertia'], inputs['torque'])


def _check_latched(msg, inputs: dict, newest_ns: int) -> None:
    """Absent/withdrawn, or an asymptotically stable equilibrium of the inputs in force."""
    q = target_from_msg(msg)
    if q is None:
        return
    assert inputs['torque'] is not None and inputs['inertia'] is not None, (
        'a target without inputs in force'
    )
    dcms = _expected_stable_dcms(inputs)
    assert len(dcms), (
        'a target was latched although no equilibrium of the inputs in force is stable'
    )
    assert float(np.min(rotation_angle(dcms, _dcm(q)))) < 1e-7
    assert msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec == newest_ns


def test_fuzz_the_latched_target_is_withdrawn_or_a_stable_equilibrium_of_the_inputs_in_force():
    """
    Random valid and invalid messages.

    The test keeps its own account of what must be in force (valid messages replace, invalid ones —
    non-finite, another frame, an older stamp, a far-future stamp, an inertia out of range — never
    do) and checks, after each message, the node's state against it and the latched target (for an
    early and, now and then, a late subscriber) against the core solver on those inputs.
    """
    from scipy.spatial.transform import Rotation

    h = Harness({'damping': DAMPING, 'max_rate_hz': 1000.0, 'stale_timeout_s': 0.0})
    try:
        _fuzz(h, random.Random(20261214), Rotation)
    finally:
        h.close()


def _stamp_ns(msg) -> int:
    return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec


def _fuzz(h: Harness, rng: random.Random, Rotation) -> None:
    rotor_pub = h.probe.create_publisher(Vector3Stamped, 'rotor_momentum', PUBLISHER_QOS)
    assert h.spin_until(lambda: rotor_pub.get_subscription_count() > 0)
    inputs = {'torque': None, 'inertia': None, 'attitude': None, 'rotor': None}
    last = dict.fromkeys(inputs)  # the last accepted stamp of each input (s)
    t = 1.0
    late_checks = 0
    for step in range(160):
        t += 0.01
        kind = rng.choice(['torque'] * 5 + ['inertia'] * 2 + ['attitude'] * 2 + ['rotor', 'bad'])
        before = sum(h.node.received.values())
        equal = (
            inputs['inertia'] is not None and inputs['inertia'][0, 0] == inputs['inertia'][1, 1]
        )
        if kind == 'torque':
            scale = rng.choice([1.0, 1.0, 3.0, 10.0, 1e3])  # some beyond the existence bound
            value = (
                T
                * scale
                * np.array([rng.uniform(0.5, 1.5), rng.uniform(-2, 2), rng.uniform(-2, 2)])
            )
            h.send_torque(value, t)
            inputs['torque'], last['torque'] = value, t
        elif kind == 'inertia':
            rotor_on = inputs['rotor'] is not None and np.any(inputs['rotor'])
            if rng.random() < 0.15 and not rotor_on:  # (gyrostat continua are not resolved)
                value = np.diag([11.5, 11.5, 1.8])  # equal moments
            else:
                # (within the triangle inequalities by construction: Ixx + Izz ≥ 11.8 > Iyy)
                value = J + np.diag(
                    [rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)]
                )
            h.send_inertia(value, t)
            inputs['inertia'], last['inertia'] = 0.5 * value + 0.5 * value.T, t
        elif kind == 'attitude':
            q = Rotation.random(random_state=rng.randrange(2**31)).as_quat()
            h.send_attitude(q, t)
            inputs['attitude'], last['attitude'] = q, t
        elif kind == 'rotor':
            value = (
                np.zeros(3)
                if rng.random() < 0.6 or equal
                else np.array([0.0, rng.uniform(-0.02, 0.02), 0.0])
            )
            msg = Vector3Stamped(vector=vector_to_msg(value))
            msg.header.stamp, msg.header.frame_id = stamp(t), 'base_link'
            rotor_pub.publish(msg)
            inputs['rotor'], last['rotor'] = value, t
        else:
            bad = rng.choice(['nan', 'frame', 'old', 'future', 'huge'])
            if bad == 'nan':
                h.send_torque([math.nan, 0.0, 0.0], t)
            elif bad == 'frame':
                h.send_torque(T, t, frame='map')
            elif bad == 'old':
                h.send_torque(T, 0.5)
                if last['torque'] is None:  # (nothing older to compare with: a valid first torque)
                    inputs['torque'], last['torque'] = T, 0.5
            elif bad == 'future':  # ahead of the node's clock (wall time here)
                h.send_torque(T, h.node.get_clock().now().nanoseconds / 1e9 + 1e6)
            else:
                h.send_inertia(np.eye(3) * 1e200, t)
        assert h.spin_until(lambda: sum(h.node.received.values()) > before, timeout=10.0)
        assert h.spin_until(lambda: h.node.idle, timeout=10.0)
        newest = max(int(round(s * 1e9)) for s in last.values() if s is not None)
        if inputs['torque'] is not None and inputs['inertia'] is not None:
            # the decision on the newest inputs reaches the probe (an event, not a fixed wait)
            assert h.spin_until(
                lambda: (
                    h.received['target_attitude']
                    and _stamp_ns(h.received['target_attitude'][-1]) >= newest
                ),
                timeout=10.0,
            ), (step, kind)
        st = h.node.state
        for name, slot in (('torque', st.torque), ('attitude', st.attitude), ('rotor', st.rotor)):
            want = inputs[name]
            got = slot.value
            if name == 'attitude' and want is not None:
                want = dcm_from_quaternion_xyzw(want)
            assert (got is None) == (want is None) and (
                want is None or np.allclose(got, want, atol=1e-12)
            ), (name, step, kind, h.node.last_rejection, h.node.state.take_dropped())
        assert (st.inertia.value is None) == (inputs['inertia'] is None)
        if inputs['inertia'] is not None:
            np.testing.assert_allclose(st.inertia.value.inertia, inputs['inertia'], atol=1e-12)
        if h.received['target_attitude']:
            _check_latched(h.received['target_attitude'][-1], inputs, newest)
        if step % 40 == 39:  # a late joiner gets the same verdict
            late: list = []
            sub = h.probe.create_subscription(
                QuaternionStamped, 'target_attitude', late.append, LATCHED_QOS
            )
            assert h.spin_until(lambda: late)
            _check_latched(late[-1], inputs, newest)
            h.probe.destroy_subscription(sub)
            late_checks += 1
    assert late_checks == 4 and h.node.solve_failures == 0
    assert sum(h.node.rejected.values()) > 0 and len(h.received['target_attitude']) > 20
    levels = {int.from_bytes(s.level, 'little') for s in h.received['classification']}
    assert {int(Level.OK), int(Level.ERROR)} <= levels
