# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
/diagnostics as monitors read it (issue 20.1).

diagnostic_aggregator marks a status stale when it has not come for a few seconds, so every status
the node has sent keeps coming once a period — after a rejected input and a solver failure too,
whose statuses are ERROR for the hold time after the event and OK (with the counts) after it — and
a managed node says its state from construction on, unconfigured and after a failed configure
included.
"""

from __future__ import annotations

import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from lifecycle_msgs.msg import State
import numpy as np
import pytest
from sat_equilibria_ros.errors import SolverError
from sat_equilibria_ros.ros import publishing
from sat_equilibria_ros.ros.lifecycle import LifecycleAdvisor
from sat_equilibria_ros.ros.node import DIAGNOSTICS_QOS

from ..ros_harness import Harness

J = np.array([[10.2, 0.05, -0.03], [0.05, 11.5, 0.02], [-0.03, 0.02, 1.8]])
T = np.array([-3.6e-6, 2.0e-7, 1.0e-8])
DAMPING = 5e-3
HOLD_S = 2.0
OK, WARN, ERROR = 0, 1, 2  # (DiagnosticStatus.OK ... are bytes)
STALE_S = 2.0  # every status seen at least this often (the aggregator's timeout is 5 s)


class Monitor:
    """Every status on /diagnostics with its arrival time (monotonic), by name."""

    def __init__(self, h: Harness) -> None:
        self.seen: dict[str, list[tuple[float, DiagnosticStatus]]] = {}
        h.probe.create_subscription(DiagnosticArray, '/diagnostics', self._take, DIAGNOSTICS_QOS)

    def _take(self, arr: DiagnosticArray) -> None:
        now = time.monotonic()
        for st in arr.status:
            self.seen.setdefault(st.name, []).append((now, st))

    def levels(self, name: str) -> list[int]:
        return [int.from_bytes(st.level, 'little') for _, st in self.seen.get(name, [])]

    def latest(self, name: str) -> DiagnosticStatus | None:
        got = self.seen.get(name)
        return got[-1][1] if got else None

    def assert_never_stale(self, until: float) -> None:
        """
        Apply diagnostic_aggregator's check: no status goes unseen for STALE_S.

        A status is checked from its first arrival on.
        """
        assert self.seen
        for name, arrivals in self.seen.items():
            times = [t for t, _ in arrivals] + [until]
            gaps = np.diff(times)
            assert gaps.max() <= STALE_S, f'{name} unseen for {gaps.max():.2f} s'


def _level(st: DiagnosticStatus | None) -> int | None:
    return None if st is None else int.from_bytes(st.level, 'little')


def test_every_status_keeps_coming_and_an_event_status_returns_to_ok_after_the_hold(monkeypatch):
    monkeypatch.setattr(publishing, 'STATUS_HOLD_S', HOLD_S)
    h = Harness({'damping': DAMPING, 'max_rate_hz': 1000.0})
    try:
        mon = Monitor(h)
        node = h.node.full_name
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(
            lambda: (
                mon.latest(f'{node}: classification') is not None
                and mon.latest(f'{node}: recording') is not None
            ),
            timeout=15,
        )
        h.send_torque(T, 3.0, frame='wrong_frame')  # rejected: the input status at once, ERROR
        assert h.spin_until(lambda: _level(mon.latest(f'{node}: input')) == ERROR, timeout=15)
        engine = h.node.engine
        real = engine.advise

        def failing(spacecraft, torque, attitude, rotor=None):
            if torque[0] > 0:
                raise SolverError('injected failure')
            return real(spacecraft, torque, attitude, rotor)

        monkeypatch.setattr(engine, 'advise', failing)
        h.send_torque(-T, 4.0)
        assert h.spin_until(lambda: _level(mon.latest(f'{node}: solver')) == ERROR, timeout=15)
        error_since = time.monotonic()

        def both_ok_again() -> bool:
            return all(_level(mon.latest(f'{node}: {w}')) == OK for w in ('input', 'solver'))

        assert h.spin_until(both_ok_again, timeout=HOLD_S + 15)
        assert (
            time.monotonic() - error_since >= HOLD_S - 1.0
        )  # not before the hold time (its period's margin)
        # and they keep coming, OK, for as long as the node runs: a few more periods
        n = len(mon.seen[f'{node}: input'])
        assert h.spin_until(lambda: len(mon.seen[f'{node}: input']) >= n + 3, timeout=10)
        mon.assert_never_stale(time.monotonic())
        names = set(mon.seen)
        assert {
            f'{node}: {w}' for w in ('health', 'recording', 'classification', 'input', 'solver')
        } <= names
        for w in ('input', 'solver'):
            levels = mon.levels(f'{node}: {w}')
            assert levels[0] == ERROR and levels[-1] == OK
            assert set(levels) == {ERROR, OK}
            assert levels.index(OK) > levels.count(ERROR) - 1  # ERROR, then OK
        values = {kv.key: kv.value for kv in mon.latest(f'{node}: input').values}
        assert int(values['events']) >= 1 and values['rejected_topic'] == '/disturbance_torque'
        assert 'no input rejected' in mon.latest(f'{node}: input').message
    finally:
        h.close()


@pytest.fixture
def managed():
    h = Harness(
        {'damping': DAMPING, 'body_frame_id': ' '}, node_class=LifecycleAdvisor, wait=False
    )
    yield h
    h.close()


def test_an_unconfigured_managed_node_says_so_and_a_failed_configure_is_an_error(managed):
    h = managed
    mon = Monitor(h)
    node = h.node.full_name
    lifecycle = f'{node}: lifecycle'
    assert h.spin_until(lambda: mon.latest(lifecycle) is not None, timeout=15)
    st = mon.latest(lifecycle)
    assert _level(st) == WARN and st.message.startswith('unconfigured')
    assert 'unconfigured' in mon.latest(f'{node}: health').message
    # a configure that fails (body_frame_id blank): on /diagnostics, not only on /rosout
    h.node.trigger_configure()
    assert h.node._state_machine.current_state[0] == State.PRIMARY_STATE_UNCONFIGURED
    assert h.spin_until(lambda: _level(mon.latest(lifecycle)) == ERROR, timeout=15)
    st = mon.latest(lifecycle)
    assert 'configure failed' in st.message and 'body_frame_id' in st.message
    n = len(mon.seen[lifecycle])
    assert h.spin_until(
        lambda: len(mon.seen[lifecycle]) >= n + 2, timeout=10
    )  # and it keeps coming
    assert _level(mon.latest(lifecycle)) == ERROR
    mon.assert_never_stale(time.monotonic())


def test_a_managed_node_is_seen_in_every_state(tmp_path):
    h = Harness(
        {'damping': DAMPING, 'mcap.enabled': True, 'mcap.path': str(tmp_path / 'bag')},
        node_class=LifecycleAdvisor,
        wait=False,
    )
    try:
        mon = Monitor(h)
        lifecycle = f'{h.node.full_name}: lifecycle'

        def says(state: str):
            return lambda: (
                (st := mon.latest(lifecycle)) is not None and st.message.startswith(state)
            )

        assert h.spin_until(says('unconfigured'), timeout=15)
        for trigger, state in (
            (h.node.trigger_configure, 'inactive'),
            (h.node.trigger_activate, 'active'),
            (h.node.trigger_deactivate, 'inactive'),
            (h.node.trigger_cleanup, 'unconfigured'),
        ):
            trigger()
            assert h.spin_until(says(state), timeout=15), state
            n = len(mon.seen[lifecycle])
            assert h.spin_until(
                lambda: len(mon.seen[lifecycle]) >= n + 2, timeout=10
            )  # periodically, not once
            assert says(state)()
        # after cleanup the recording status keeps coming, saying where the bag is
        rec = mon.latest(f'{h.node.full_name}: recording')
        assert rec is not None and 'closed' in rec.message and str(tmp_path / 'bag') in rec.message
        mon.assert_never_stale(time.monotonic())
    finally:
        h.close()
