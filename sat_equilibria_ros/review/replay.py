# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Replay of a recorded advisor run through the node's own decision loop (``advisor.loop``).

The recorded events are fed to a fresh ``AdvisorLoop`` with the parameters recorded at start:

* inputs at their recorded (receive) times; the node logs the inputs it takes in one
  executor turn at that turn's time, newest last, and hands only the newest of each topic
  to the loop — so consecutive messages of one topic logged at one time are conflated the
  same way here (the older ones superseded), and those beyond ``events.TURN_MAX`` shed as the
  node shed them when it fell behind (the shed counts compared at each recorded health status);
* the recorded parameter changes (``/parameter_events`` of this node) at theirs;
* the node's timer-driven events, reconstructed from its recorded outputs: where the log
  holds a decision (a ``target_attitude``) that the replay has not made yet, its
  classification (published right after it) says whether the node shut down, was
  deactivated or activated, or else its rate timer or staleness check fired — a ``Tick``;
  where it holds a classification the replay has not made yet, the decision's follow-up ran
  — a ``Continue``.  Each at the clock reading the node's loop decided at, which the node
  records as the messages' publish time (``_Replay._at``).  The rate limit is thus the
  node's, on the node's clock.

The decision stream it produces is compared with the recorded one decision by decision, in
order: every target and NO TARGET (stamp, presence, attitude), every classification (level,
counts, region, target, status), and the rejection counts at each recorded health status;
the first divergence is reported with its log time and cause.  A recorded run replays with
no differences; ``overrides`` (e.g. ``{"damping": 0.02}``) show what a change would do.
"""

from __future__ import annotations

from dataclasses import dataclass
import json
from pathlib import Path
from typing import Any

from msg_adapters import input_event, stamp_to_ns, target_from_msg
from msg_adapters.decisions import decision_messages
import numpy as np

from .reading import (
    advisor_kind,
    CLOCK_TYPE,
    INPUTS,
    leaf_kind,
    OUTPUTS,
    PARAMETER_EVENT_TYPE,
    read_logs,
    recorded_parameters,
)
from .replay_report import compare, COMPARED_KEYS, ReplayReport
from ..advisor.events import (
    ClassificationUpdate,
    ClockJump,
    Continue,
    Decision,
    event_time_ns,
    Inputs,
    Lifecycle,
    newest,
    Output,
    ParametersChanged,
    Shutdown,
    Tick,
)
from ..advisor.loop import AdvisorLoop
from ..advisor.parameters import (
    CLOCK_JUMPS_METADATA,
    CLOCK_JUMPS_TOPIC,
    DECIDED_AT_PUBLISH,
    NODE_NAME,
    PARAMETER_EVENTS_TOPIC,
    PARAMETERS_METADATA,
)
from ..core.attitude import dcm_from_quaternion_xyzw
from ..errors import InputError, LogError
from ..logs.bag import BagMessage
from ..logs.bagdir import log_files
from ..logs.definitions import qos_profiles_yaml_from_dicts


def replay_offline(
    files: list[Path], out: Path | None = None, overrides: dict[str, object] | None = None
) -> ReplayReport:
    """
    Replay ``files`` (MCAP files and/or bag directories, in order) through the decision loop.

    The loop is the module docstring's; ``out``: a bag directory for the inputs and the
    replayed outputs; ``overrides``: parameters that replace the recorded ones (and any recorded
    change of them).
    """
    files = log_files([Path(f) for f in files])
    run = _Replay(files, out, dict(overrides or {}))
    for m in read_logs(files, run.report.problems):
        try:
            run.take(m)
        except (InputError, LogError):
            raise
        except Exception as err:  # a message of the right type but unusable: noted, not fatal
            run.report.problems.undecodable.append(
                f'{m.topic} at log time {m.log_time_ns}: unusable '
                f'({type(err).__name__}: {str(err)[:200]})'
            )
    return run.finish()


@dataclass
class _Group:
    topic: str
    kind: str
    log_ns: int
    messages: list[Any]


class _Replay:
    """One replay: the loop, the recorded and the replayed decision streams."""

    def __init__(self, files: list[Path], out: Path | None, overrides: dict[str, object]) -> None:
        params = recorded_parameters(files)
        self.node_name = str(params.pop('__node', '') or '')
        managed = bool(
            params.pop('__managed', False)
        )  # a lifecycle node: inactive until activated
        # the node's decisions carry the loop's clock reading as their publish time
        self.decided_at_publish = bool(params.pop(DECIDED_AT_PUBLISH, False))
        # where the node recorded its clock jumps (a log from before it did: None)
        recorded_jumps = params.pop(CLOCK_JUMPS_METADATA, None)
        params.update(overrides)
        try:
            self.loop = AdvisorLoop(
                params, active=not managed, node_name=self.node_name or NODE_NAME
            )
        except (ValueError, TypeError) as err:
            raise LogError(f'{files[0]}: the recorded parameters cannot be used: {err}') from None
        self.overrides = overrides
        self.report = ReplayReport()
        self.group: _Group | None = None
        self.recorded_targets: list[
            tuple[int, int, np.ndarray | None]
        ] = []  # (log ns, stamp, DCM or None)
        self.recorded_classes: list[
            tuple[int, dict[str, str], int]
        ] = []  # (log ns, values, level)
        self.new_decisions: list[Decision] = []
        self.new_classes: list[tuple[dict[str, str], int]] = []
        self.names, self.recorded_qos = _topic_names(files)
        # the node's own record of its clock jumps: the topic it says it records them on (its
        # namespace and remaps; a log of several nodes holds theirs too); a log that says so
        # has every jump recorded there, and a log time going back is not one (another node's
        # record, say); an older log has no records (a log time going back is taken as a jump),
        # and --out writes its jumps beside the outputs
        self.jumps_recorded = isinstance(recorded_jumps, str) and recorded_jumps.startswith('/')
        self.jumps_topic = (
            str(recorded_jumps) if self.jumps_recorded else self.names[CLOCK_JUMPS_TOPIC]
        )
        self.recorder = None
        if out is not None:
            from ..logs.recorder import McapRecorder

            self.recorder = McapRecorder(out, flush_period_s=60.0, max_file_mb=1e6)
            meta = {k: json.dumps(v) for k, v in self.loop.params.items()}
            meta[DECIDED_AT_PUBLISH] = json.dumps(True)  # (as the node's: see _take_output)
            meta[CLOCK_JUMPS_METADATA] = json.dumps(self.jumps_topic)  # every jump written there
            self.recorder.add_metadata(PARAMETERS_METADATA, meta)
        self.registered: set[str] = set()
        self.last_log_ns: int | None = None
        # a recorded decision the replay has not made: its classification (next) says how
        self.pending = False

    # ------------------------------------------------------------------ feeding the loop
    def take(self, m: BagMessage) -> None:
        problems = self.report.problems
        if m.topic == self.jumps_topic and m.type_name == CLOCK_TYPE and m.msg is not None:
            # the node's record of a jump: the reading its loop re-based on
            jump = _clock_jump_reading(m)
            if jump is None:
                problems.undecodable.append(
                    f'{m.topic} at log time {m.log_time_ns}: not a clock reading '
                    f'({m.msg.clock.sec} s, {m.msg.clock.nanosec} ns): ignored'
                )
                return
            self._flush()
            self._clock_jump(jump, m.log_time_ns)
            self.last_log_ns = m.log_time_ns
            return
        if (
            not self.jumps_recorded
            and self.last_log_ns is not None
            and m.log_time_ns < self.last_log_ns
        ):
            # the clock went back (a /clock reset) and the log has no record of the reading the
            # node re-based on (a log from before it recorded them): this message's log time
            self._flush()
            self._clock_jump(m.log_time_ns, m.log_time_ns)
        self.last_log_ns = m.log_time_ns
        kind_in = advisor_kind(m, INPUTS, problems)
        if kind_in is not None:
            g = self.group
            if g is not None and (g.topic != m.topic or g.log_ns != m.log_time_ns):
                self._flush()
            if self.group is None:
                self.group = _Group(m.topic, kind_in, m.log_time_ns, [])
            self.group.messages.append(m.msg)
            self.emit(m.topic, m.msg, m.log_time_ns)
            return
        self._flush()
        if m.topic == PARAMETER_EVENTS_TOPIC and m.type_name == PARAMETER_EVENT_TYPE:
            self._parameter_event(m)
            return
        kind_out = advisor_kind(m, OUTPUTS, None)
        if kind_out == 'target_attitude':
            q = target_from_msg(m.msg)
            self.recorded_targets.append(
                (
                    m.log_time_ns,
                    stamp_to_ns(m.msg.header.stamp),
                    None if q is None else dcm_from_quaternion_xyzw(q),
                )
            )
            # the node's timer or a lifecycle change decided here: its classification, published
            # right after the target, tells which (and when)
            self.pending = len(self.new_decisions) < len(self.recorded_targets)
        elif kind_out == 'classification' and self._is_ours(m.msg.name):
            values = {kv.key: kv.value for kv in m.msg.values}
            if self.pending:
                self.pending = False
                # (a paused clock: the node's reading did not move while it solved and wrote)
                paused = self.decided_at_publish and m.publish_time_ns == m.log_time_ns
                self._recorded_decision(
                    values.get('status', ''), m.msg.message, self._at(m), paused
                )
            self.recorded_classes.append(
                (m.log_time_ns, values, int.from_bytes(m.msg.level, 'little'))
            )
            while len(self.new_classes) < len(self.recorded_classes) and self.loop.wants_continue:
                self._feed(Continue(self._at(m), steps=None), m.log_time_ns)
        elif (
            m.topic.endswith('/diagnostics')
            and m.type_name == 'diagnostic_msgs/msg/DiagnosticArray'
        ):
            self._health(m)

    def _recorded_decision(self, status: str, message: str, now_ns: int, paused: bool) -> None:
        """
        Feed the event behind a recorded decision that no input or parameter change explains.

        Its classification's status says which: the node shut down (``shutdown``: the NO TARGET
        before exit), was deactivated (``inactive``) or activated (a decision while the replay's
        loop is inactive) — fed as those events; else its rate or staleness timer decided: a
        ``Tick`` at the node's reading.  On a ``paused`` clock, a second one at the same reading if
        the first finds nothing due: the node's own first look at that reading deferred the solve
        and decided nothing, so it is not in the log (on a running clock no second look is made:
        a replay with another rate, ``overrides``, must be free to decide less often).
        """
        if status == 'shutdown':
            self._feed(Shutdown(now_ns, message), now_ns)
            return
        if status == 'inactive':
            self._feed(Lifecycle('deactivate', now_ns), now_ns)
            return
        if not self.loop.active:
            self._feed(Lifecycle('activate', now_ns), now_ns)
        misses = 0
        while len(self.new_decisions) < len(self.recorded_targets) and misses < 1 + paused:
            before = len(self.new_decisions)
            self._feed(Tick(now_ns), now_ns)
            misses = 0 if len(self.new_decisions) > before else misses + 1

    def _at(self, m: BagMessage) -> int:
        """
        Return the node's loop clock when it made the recorded output ``m``.

        The node records it as the publish time, and says so in its parameters' metadata
        (``DECIDED_AT_PUBLISH``); the log time is when the message was written, after the solve —
        on a busy machine, later by the solve's duration, which would move the rate limit's
        reference.  A log without that mark (an older one, another recorder's), or a publish time
        after the log time, gives the log time.
        """
        if self.decided_at_publish and 0 <= m.publish_time_ns <= m.log_time_ns:
            return m.publish_time_ns
        return m.log_time_ns

    def _flush(self) -> None:
        g, self.group = self.group, None
        if g is None:
            return
        self.report.inputs += len(g.messages)
        # (shed as the node did: a turn's inputs beyond events.TURN_MAX; the node logs a turn's
        # inputs at its time, so a group is a turn — but for turns at one clock reading, which
        # the recorded health's shed count then shows as a difference)
        kept, shed = newest(g.messages)
        batch = tuple(input_event(g.kind, m, g.log_ns, g.topic) for m in kept)
        self._feed(Inputs(batch, shed=shed, topic=g.topic), g.log_ns)

    def _parameter_event(self, m: BagMessage) -> None:
        if self.node_name and m.msg.node != self.node_name:
            return  # another node's parameters (a log of the whole graph)
        from rclpy.parameter import parameter_value_to_python

        try:
            changed = {
                p.name: parameter_value_to_python(p.value)
                for p in m.msg.changed_parameters
                if p.name in self.loop.params and p.name not in self.overrides
            }
            self.emit(m.topic, m.msg, m.log_time_ns)
            if changed:
                self._feed(ParametersChanged(changed, m.log_time_ns), m.log_time_ns)
        except (ValueError, TypeError, KeyError, AttributeError) as err:
            self.report.problems.undecodable.append(
                f'{m.topic} at log time {m.log_time_ns}: unusable '
                f'parameter change ({type(err).__name__}: {err})'
            )

    def _feed(self, event, log_ns: int) -> None:
        decided_ns = event_time_ns(event)
        for out in self.loop.handle(event):
            self._take_output(out, log_ns, decided_ns)

    def _take_output(self, out: Output, log_ns: int, decided_ns: int | None = None) -> None:
        if isinstance(out, Decision):
            self.new_decisions.append(out)
            if out.why == 'advice':
                self.report.solves += 1
            elif out.why == 'solver_failed':
                self.report.solve_failures += 1
        if isinstance(out, Decision | ClassificationUpdate):
            self.new_classes.append((out.values, int(out.level)))
            frame = str(self.loop.params['orbital_frame_id'])
            for leaf, msg in decision_messages(out, frame, self.node_name or NODE_NAME):
                if leaf in self.names:  # (publish time: the reading it was decided at, as live)
                    self.emit(self.names[leaf], msg, log_ns, decided_ns)

    def _health(self, m: BagMessage) -> None:
        """Compare a recorded health status: its rejection counts against the replay's then."""
        for status in m.msg.status:
            if not (self._is_ours(status.name) and status.name.endswith(': health')):
                continue
            values = {kv.key: kv.value for kv in status.values}
            if 'rejected_total' not in values:
                continue
            self.report.recorded_rejected = int(values['rejected_total'])
            shed = values.get('shed_total', '0')
            self.report.recorded_shed = int(shed) if shed.isdigit() and len(shed) < 19 else 0
            mine_shed = sum(self.loop.shed.values())
            if self.report.recorded_shed != mine_shed:
                self._differ(
                    m.log_time_ns,
                    f'inputs shed: recorded {self.report.recorded_shed}, replayed {mine_shed}',
                )
            mine = sum(self.loop.rejected.values())
            if self.report.recorded_rejected != mine:
                self._differ(
                    m.log_time_ns,
                    f'rejections counted: recorded {self.report.recorded_rejected}, '
                    f'replayed {mine} (last replayed: {self.loop.last_rejection[:120]})',
                )

    def _is_ours(self, status_name: str) -> bool:
        return not self.node_name or status_name.startswith(f'{self.node_name}: ')

    # ------------------------------------------------------------------ output and comparison
    def _clock_jump(self, reading_ns: int, log_ns: int) -> None:
        """
        Re-base the loop on ``reading_ns`` (>= 0) as the node did; recorded first (``--out``).

        As the node: the record, then the decisions the jump makes (the order a replay of the
        replayed log reads them in).
        """
        if self.recorder is not None:
            from rosgraph_msgs.msg import Clock

            msg = Clock()
            msg.clock.sec, msg.clock.nanosec = divmod(reading_ns, 1_000_000_000)
            self.emit(self.jumps_topic, msg, log_ns, reading_ns)
        self._feed(ClockJump(reading_ns), log_ns)

    def emit(self, topic: str, msg, log_ns: int, publish_ns: int | None = None) -> None:
        if self.recorder is None:
            return
        if (
            topic not in self.registered
        ):  # offered as recorded (outputs absent from the log: latched)
            self.recorder.add_topic(
                topic, type(msg), self.recorded_qos.get(topic) or _LATCHED_QOS_YAML
            )
            self.registered.add(topic)
        self.recorder.write(
            topic, msg, log_ns, None if publish_ns is None else min(publish_ns, log_ns)
        )

    def _differ(self, log_ns: int, what: str) -> None:
        self.report.differences.append((log_ns, what))

    def finish(self) -> ReplayReport:
        self._flush()
        report = self.report
        report.rejected = sum(self.loop.rejected.values())
        if self.recorder is not None:
            self.recorder.close()
            report.out_files = self.recorder.files
        compare(
            report,
            self.recorded_targets,
            self.new_decisions,
            self.recorded_classes,
            self.new_classes,
        )
        return report


def _clock_jump_reading(m: BagMessage) -> int | None:
    """Return the reading (ns) of a record of a clock jump; None if it is not a time (< 0, …)."""
    sec, nanosec = int(m.msg.clock.sec), int(m.msg.clock.nanosec)
    if sec < 0 or not 0 <= nanosec < 1_000_000_000:
        return None
    return sec * 1_000_000_000 + nanosec


def _topic_names(files: list[Path]) -> tuple[dict[str, str], dict[str, str]]:
    """
    (leaf name → recorded topic name, topic → its recorded ``offered_qos_profiles``).

    Outputs missing from the log get the inputs' namespace.
    """
    from ..logs.bag import list_topics

    names: dict[str, str] = {}
    qos: dict[str, str] = {}
    leaves = INPUTS + OUTPUTS + ('equilibria_markers', 'advice_values', CLOCK_JUMPS_TOPIC)
    for f in files:
        for info in list_topics(f):
            qos.setdefault(info.topic, info.metadata.get('offered_qos_profiles', ''))
            leaf = leaf_kind(info.topic, leaves)
            if leaf:
                names.setdefault(leaf, info.topic)
    namespace = next((names[k].rsplit('/', 1)[0] for k in INPUTS if k in names), '')
    for leaf in leaves:
        names.setdefault(leaf, f'{namespace}/{leaf}')
    return names, qos


#: The advisor's output QoS (reliable, transient-local, depth 1) as rosbag2 metadata, for
#: outputs a log does not contain (``ros/qos.py``'s LATCHED_QOS).
_LATCHED_QOS_YAML = qos_profiles_yaml_from_dicts(
    [
        {
            'history': 'keep_last',
            'depth': 1,
            'reliability': 'reliable',
            'durability': 'transient_local',
            'deadline': {'sec': 0, 'nsec': 0},
            'lifespan': {'sec': 0, 'nsec': 0},
            'liveliness': 'system_default',
            'liveliness_lease_duration': {'sec': 0, 'nsec': 0},
            'avoid_ros_namespace_conventions': False,
        }
    ]
)


__all__ = ['COMPARED_KEYS', 'ReplayReport', 'replay_offline']
