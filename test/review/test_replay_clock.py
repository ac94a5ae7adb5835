# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The replay feeds the node's timer events at the node's own clock readings, decided by the log.

A ROS-free stand-in for the node (``_Node``: the same loop, the same recording rules as
``ros/wiring.py`` — inputs logged at their turn's reading, a decision's messages written after
its solve with the reading as their publish time) writes logs whose timing is chosen exactly,
so each case is deterministic, not left to a machine's load:

* a rate-timer decision written long after its reading (a slow solve): the next input, one
  period after the reading, is decided at once by the node and by the replay;
* a deferred solve that is due on the clock when the node shuts down: the NO TARGET is the
  shutdown's, not a solve;
* a paused clock: the node's first look at a reading defers, the second decides (the first is
  not in the log);
* a log without the node's mark gives the log time (another recorder's publish times);
* a clock jump back: the replay re-bases on the reading the node recorded (``clock_jumps``),
  not on the next message's log time (which would reject an input the node took).
"""

from __future__ import annotations

import json
from pathlib import Path

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import InertiaStamped, PoseArray, QuaternionStamped, Vector3Stamped
from msg_adapters import inertia_to_msg, input_event, vector_to_msg
from msg_adapters.decisions import decision_messages
import numpy as np
import pytest
from rosgraph_msgs.msg import Clock
from sat_equilibria_ros.advisor.events import (
    ClassificationUpdate,
    ClockJump,
    Continue,
    Decision,
    Inputs,
    Shutdown,
    Tick,
)
from sat_equilibria_ros.advisor.loop import AdvisorLoop
from sat_equilibria_ros.advisor.parameters import (
    CLOCK_JUMPS_METADATA,
    DECIDED_AT_PUBLISH,
    defaults,
    PARAMETERS_METADATA,
)
from sat_equilibria_ros.logs.bag import read_messages
from sat_equilibria_ros.logs.recorder import McapRecorder
from sat_equilibria_ros.review.replay import replay_offline
from sat_equilibria_ros.ros.qos import DIAGNOSTICS_QOS, LATCHED_QOS, PUBLISHER_QOS
from std_msgs.msg import Float64MultiArray
from visualization_msgs.msg import MarkerArray

J = np.array([[10.2, 0.05, -0.03], [0.05, 11.5, 0.02], [-0.03, 0.02, 1.8]])
T = np.array([-3.6e-6, 2.0e-7, 1.0e-8])
S = 1_000_000_000
NAME = '/equilibrium_advisor'
OUTPUTS = {
    'equilibria': PoseArray,
    'target_attitude': QuaternionStamped,
    'classification': DiagnosticStatus,
    'equilibria_markers': MarkerArray,
    'advice_values': Float64MultiArray,
}


class _Node:
    """The node's loop and recording rules without ROS (``ros/wiring.py``)."""

    def __init__(
        self,
        directory: Path,
        params: dict,
        marked: bool = True,
        jumps_topic: str | None = '/clock_jumps',
    ) -> None:
        """``jumps_topic``: where it records its clock jumps (None: a log from before it did)."""
        self.loop = AdvisorLoop({**defaults(), **params}, node_name=NAME)
        self.rec = McapRecorder(directory, flush_period_s=60)
        meta = {k: json.dumps(v) for k, v in self.loop.params.items()}
        meta['__node'] = json.dumps(NAME)
        meta['__managed'] = 'false'
        if marked:
            meta[DECIDED_AT_PUBLISH] = json.dumps(True)
        if jumps_topic is not None:
            meta[CLOCK_JUMPS_METADATA] = json.dumps(jumps_topic)
        self.jumps_topic = jumps_topic or '/clock_jumps'
        self.rec.add_metadata(PARAMETERS_METADATA, meta)
        self.rec.add_topic('/disturbance_torque', Vector3Stamped, PUBLISHER_QOS)
        self.rec.add_topic('/inertia', InertiaStamped, PUBLISHER_QOS)
        for leaf, cls in OUTPUTS.items():
            self.rec.add_topic('/' + leaf, cls, LATCHED_QOS)
        self.rec.add_topic(self.jumps_topic, Clock, DIAGNOSTICS_QOS)
        self.decisions: list[tuple[str, str | None]] = []

    def run(self, event, now_ns: int, solve_ns: int = 1_000_000) -> list:
        outputs = self.loop.handle(event)
        t = now_ns + solve_ns  # written after the solve, at the reading's publish time
        for out in outputs:
            if isinstance(out, Decision):
                self.decisions.append((out.why, out.values.get('status')))
            if isinstance(out, Decision | ClassificationUpdate):
                for leaf, msg in decision_messages(out, 'orbital', NAME):
                    self.rec.write('/' + leaf, msg, t, now_ns)
                    t += 1000 if solve_ns else 0  # (a paused clock: all at one reading)
        return outputs

    def send(self, kind: str, value, now_ns: int, stamp_ns: int | None = None) -> None:
        msg = (
            InertiaStamped(inertia=inertia_to_msg(value))
            if kind == 'inertia'
            else Vector3Stamped(vector=vector_to_msg(value))
        )
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(
            now_ns if stamp_ns is None else stamp_ns, S
        )
        msg.header.frame_id = 'base_link'
        self.rec.write('/' + kind, msg, now_ns)
        batch = (input_event(kind, msg, now_ns, '/' + kind),)
        self.run(Inputs(batch, topic='/' + kind), now_ns)

    def jump(self, now_ns: int, recorded: bool = True) -> None:
        """Jump the ROS clock back to ``now_ns``: recorded (as the node does), then re-based."""
        if recorded:
            msg = Clock()
            msg.clock.sec, msg.clock.nanosec = divmod(now_ns, S)
            self.rec.write(self.jumps_topic, msg, now_ns, now_ns)
        self.run(ClockJump(now_ns), now_ns)

    def follow(self, t: int) -> int:
        while self.loop.wants_continue:
            t += 5_000_000
            self.run(Continue(t, steps=1), t)
        return t

    def start(self) -> int:
        """Inertia and torque at 10 s, decided, follow-ups done: the clock reading after them."""
        self.send('inertia', J, 10 * S)
        self.send('disturbance_torque', T, 10 * S + 1000)
        return self.follow(10 * S + 2000)

    def replay(self, directory: Path):
        self.rec.close()
        report = replay_offline([directory])
        text = report.text()
        assert report.recorded_outputs == len(self.decisions), text
        return report, text


@pytest.mark.parametrize('marked', [True, False])
def test_a_timer_decision_written_late_replays_the_same(tmp_path, marked):
    node = _Node(tmp_path / 'run', {'max_rate_hz': 1.0}, marked)
    node.start()
    node.send('disturbance_torque', T * 1.01, int(10.5 * S))  # within the period: deferred
    assert node.loop.wants_tick
    node.run(Tick(int(11.5 * S)), int(11.5 * S), solve_ns=int(1.5 * S))  # written at 13 s
    assert len(node.decisions) == 2
    t = node.follow(13 * S + 10_000)  # (the clock went on during the solve)
    # one period after the reading, less than one after the writing
    node.send('disturbance_torque', T * 1.02, max(t, int(13.1 * S)))
    assert len(node.decisions) == 3 and not node.loop.wants_tick  # decided at once
    node.follow(int(13.2 * S))
    report, text = node.replay(tmp_path / 'run')
    if marked:
        assert report.differences == [] and report.unmatched == 0, text
    else:  # another recorder's publish times are not trusted: the log time, as before the fix
        assert report.differences, text


def test_a_shutdown_with_a_due_solve_replays_as_the_shutdown(tmp_path):
    node = _Node(tmp_path / 'run', {'max_rate_hz': 1.0})
    node.start()
    node.send('disturbance_torque', T * 1.01, int(10.5 * S))  # deferred: the timer at 11.5 s
    assert node.loop.wants_tick
    node.run(Shutdown(int(11.2 * S)), int(11.2 * S))  # due on the clock, the timer not yet run
    assert len(node.decisions) == 2 and node.decisions[-1][1] == 'shutdown', node.decisions
    report, text = node.replay(tmp_path / 'run')
    assert report.differences == [] and report.unmatched == 0, text


def test_a_paused_clock_decision_replays(tmp_path):
    node = _Node(tmp_path / 'run', {'max_rate_hz': 1.0})
    node.start()
    node.send('disturbance_torque', T * 1.01, int(10.5 * S))  # deferred
    assert node.run(Tick(int(10.9 * S)), int(10.9 * S)) == []  # not due: nothing in the log
    node.run(Tick(int(10.9 * S)), int(10.9 * S), solve_ns=0)  # the clock has not moved: decided
    assert len(node.decisions) == 2 and node.decisions[-1][0] == 'advice'
    node.follow(int(10.9 * S))
    report, text = node.replay(tmp_path / 'run')
    assert report.differences == [] and report.unmatched == 0, text


@pytest.mark.parametrize('recorded', [True, False])
def test_a_clock_jump_back_replays_at_the_nodes_reading(tmp_path, recorded):
    # not recorded: a log from before the node recorded its jumps (no metadata key either)
    node = _Node(tmp_path / 'run', {}, jumps_topic='/clock_jumps' if recorded else None)
    node.start()  # the torque stamped 10 s
    node.jump(5 * S, recorded)  # a sim restart: the node re-bases on 5 s (stamps to <= 5 s)
    node.send('disturbance_torque', T * 1.01, 7 * S, 6 * S)  # stamped 6 s: after 5 s
    assert len(node.decisions) == 2 and node.loop.state.time_jumps == 1
    node.follow(7 * S + 1000)
    report, text = node.replay(tmp_path / 'run')
    if recorded:
        assert report.differences == [] and report.unmatched == 0 and report.rejected == 0, text
        # replay --out writes the jump too: the replayed log replays the same
        out = replay_offline([tmp_path / 'run'], tmp_path / 'out')
        jumps = [m for f in out.out_files for m in read_messages(f) if m.topic == '/clock_jumps']
        assert [(m.msg.clock.sec, m.log_time_ns) for m in jumps] == [(5, 5 * S)]
        again = replay_offline(out.out_files)
        assert again.differences == [] and again.rejected == 0, again.text()
    else:  # re-based on the next message's log time (7 s): its stamp (6 s) is before it
        assert report.rejected == 1, text


@pytest.mark.parametrize('out', [False, True])
def test_another_nodes_clock_jumps_and_a_malformed_record_are_not_the_nodes(tmp_path, out):
    # a log of several nodes: another advisor's clock_jumps is not this node's; a record that
    # is not a clock reading (sec < 0, nanosec >= 1e9) is reported and ignored, with or without
    # replay --out (which must not change the verdict)
    node = _Node(tmp_path / 'run', {})
    node.start()
    node.rec.add_topic('/other_robot/clock_jumps', Clock, DIAGNOSTICS_QOS)
    t = int(10.5 * S)
    node.rec.write('/other_robot/clock_jumps', Clock(clock=_time(1, 0)), t, t)
    node.rec.write('/clock_jumps', Clock(clock=_time(-3, 0)), t + 1, t + 1)
    node.rec.write('/clock_jumps', Clock(clock=_time(11, 2_000_000_000)), t + 2, t + 2)
    node.send('disturbance_torque', T * 1.01, 11 * S)
    node.follow(11 * S + 1000)
    node.rec.close()
    report = replay_offline([tmp_path / 'run'], tmp_path / 'out' if out else None)
    text = report.text()
    assert report.differences == [] and report.unmatched == 0 and report.rejected == 0, text
    assert report.recorded_outputs == len(node.decisions) == 2, text
    bad = [p for p in report.problems.undecodable if 'not a clock reading' in p]
    assert len(bad) == 2 and len(report.problems.undecodable) == 2, report.problems.undecodable


def _time(sec: int, nanosec: int):
    from builtin_interfaces.msg import Time

    return Time(sec=sec, nanosec=nanosec)


def test_a_remapped_clock_jumps_topic_is_the_nodes_and_no_other_log_time_jumps(tmp_path):
    # the node says where it records its jumps (remapped here): the replay re-bases on those
    # records only; another node's record logged earlier than the last message (a log time
    # going back) is no jump of this node's
    node = _Node(tmp_path / 'run', {}, jumps_topic='/fleet/clock_jumps')
    node.start()
    node.rec.add_topic('/other/clock_jumps', Clock, DIAGNOSTICS_QOS)
    node.rec.write('/other/clock_jumps', Clock(clock=_time(3, 0)), 3 * S, 3 * S)
    node.jump(5 * S)
    node.send('disturbance_torque', T * 1.01, 7 * S, 6 * S)  # stamped after the re-based 5 s
    node.follow(7 * S + 1000)
    assert node.loop.state.time_jumps == 1
    report, text = node.replay(tmp_path / 'run')
    assert report.differences == [] and report.rejected == 0, text
    out = replay_offline([tmp_path / 'run'], tmp_path / 'out')
    jumps = [
        (m.topic, m.log_time_ns)
        for f in out.out_files
        for m in read_messages(f)
        if m.topic.endswith('clock_jumps')
    ]
    assert jumps == [('/fleet/clock_jumps', 5 * S)], jumps
    again = replay_offline(out.out_files)
    assert again.differences == [] and again.rejected == 0, again.text()
