"""Replay of recorded advisor logs (MCAP, rosbag2 layout).

* ``replay_offline``: feed every recorded input through the current code (the same
  ``AdvisorState``/``AdvisorEngine`` as the node, with the parameters recorded in the
  file's metadata, changed in time order by the recorded ``/parameter_events``), write
  inputs and new outputs to an MCAP file, and compare the new outputs with the recorded ones,
  matched by stamp (an output's stamp is the newest input stamp it used).  The offline run
  re-solves on every accepted change; the node may have skipped some under its rate limit,
  so only recorded stamps are compared.
(``ros/player.py`` republishes a log's inputs on their topics: ``replay --publish``.)
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from msg_adapters import InvalidMessage, advice_to_msgs, offer_message, stamp_to_ns, target_from_msg, target_msg

from ..advisor.engine import AdvisorEngine
from ..advisor.parameters import (
    NODE_NAME,
    PARAMETER_EVENTS_TOPIC,
    PARAMETERS_METADATA,
    check_parameters,
    defaults,
    engine_config,
)
from ..advisor.state import AdvisorState
from ..core.attitude import dcm_from_quaternion_xyzw, rotation_angle
from ..errors import InputError, LogError
from .bag import BagMessage, read_messages, read_metadata
from .bagdir import log_files
from .definitions import qos_profiles_yaml_from_dicts

INPUTS = ("disturbance_torque", "inertia", "attitude", "rotor_momentum")
OUTPUTS = ("target_attitude", "equilibria", "classification")
#: topic leaf → the message type the advisor uses on it (a log may hold other nodes' topics)
ADVISOR_TYPES = {"disturbance_torque": "geometry_msgs/msg/Vector3Stamped",
                 "inertia": "geometry_msgs/msg/InertiaStamped", "attitude": "geometry_msgs/msg/QuaternionStamped",
                 "rotor_momentum": "geometry_msgs/msg/Vector3Stamped",
                 "target_attitude": "geometry_msgs/msg/QuaternionStamped", "equilibria": "geometry_msgs/msg/PoseArray",
                 "classification": "diagnostic_msgs/msg/DiagnosticStatus"}
PARAMETER_EVENT_TYPE = "rcl_interfaces/msg/ParameterEvent"
#: Targets closer than this are "the same" in the comparison.
SAME_TARGET_RAD = 1e-9


def advisor_kind(m: BagMessage, names: Iterable[str], problems: ReadProblems | None = None) -> str | None:
    """The advisor topic a recorded message is on (its topic's last name, if one of ``names``,
    with the advisor's type on it); a message on such a name with another type is noted in
    ``problems`` and is not the advisor's."""
    leaf = leaf_kind(m.topic, names)
    if leaf is None or m.msg is None:
        return None
    if m.type_name != ADVISOR_TYPES[leaf]:
        if problems is not None:
            problems.foreign.append(f"{m.topic} carries {m.type_name}, not {ADVISOR_TYPES[leaf]}")
        return None
    return leaf


def leaf_kind(topic: str, names: Iterable[str]) -> str | None:
    """The last name of ``topic`` if it is one of ``names`` (namespaces and remaps aside)."""
    leaf = topic.rsplit("/", 1)[-1]
    return leaf if leaf in names else None


def recorded_parameters(files: list[Path]) -> dict[str, object]:
    """The node's parameters recorded at start (defaults for anything missing); ``LogError``
    for recorded values that are not JSON or not of the parameter's type."""
    params: dict[str, object] = dict(defaults())
    meta = read_metadata(files[0]).get(PARAMETERS_METADATA, {})
    for key, text in meta.items():
        if key not in params and key != "__node":
            continue  # a parameter this version does not have
        try:
            value = json.loads(text)
        except ValueError:
            raise LogError(f"{files[0]}: recorded parameter {key} is not JSON: {text[:80]!r}") from None
        want = type(params.get(key, ""))
        if want is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, want):
            raise LogError(f"{files[0]}: recorded parameter {key} = {value!r} is not a {want.__name__}")
        params[key] = value
    return params


@dataclass
class ReplayReport:
    inputs: int = 0
    rejected: int = 0
    solves: int = 0
    solve_failures: int = 0
    recorded_outputs: int = 0
    compared: int = 0
    changed_counts: list[tuple[int, int, int]] = field(default_factory=list)  # stamp, recorded, new
    changed_targets: list[tuple[int, float]] = field(default_factory=list)    # stamp, angle rad (inf: presence)
    unmatched: int = 0
    out_files: list[Path] = field(default_factory=list)
    problems: ReadProblems = field(default_factory=lambda: ReadProblems())

    def text(self) -> str:
        lines = [f"inputs {self.inputs} ({self.rejected} rejected), offline solves {self.solves} "
                 f"({self.solve_failures} failed), "
                 f"recorded outputs {self.recorded_outputs}, compared {self.compared}, unmatched {self.unmatched}",
                 f"changed equilibrium counts: {len(self.changed_counts)}",
                 *[f"  stamp {s / 1e9:.3f} s: {old} → {new}" for s, old, new in self.changed_counts[:20]],
                 f"changed targets: {len(self.changed_targets)}",
                 *[f"  stamp {s / 1e9:.3f} s: " + ("target appeared/disappeared" if math.isinf(a)
                                                   else f"moved {math.degrees(a):.6f}°")
                   for s, a in self.changed_targets[:20]]]
        if self.out_files:
            lines.append(f"outputs written to the bag {self.out_files[0].parent} "
                         f"({', '.join(f.name for f in self.out_files)})")
        return "\n".join(lines)


def replay_offline(files: list[Path], out: Path | None = None,
                   overrides: dict[str, object] | None = None) -> ReplayReport:
    """Re-solve every recorded input with the current code (module docstring); ``files``: MCAP
    files and/or bag directories, in order; ``out``: a bag directory for the inputs and the new
    outputs; ``overrides``: parameters that replace the recorded ones (and any recorded change
    of them)."""
    files = log_files([Path(f) for f in files])
    run = _Replay(files, out, overrides or {})
    for m in read_logs(files, run.report.problems):
        try:
            run.take(m)
        except Exception as err:  # a message of the right type but unusable: noted, not fatal
            run.report.problems.undecodable.append(f"{m.topic} at log time {m.log_time_ns}: unusable "
                                                   f"({type(err).__name__}: {str(err)[:200]})")
    return run.finish()


class _Replay:
    """One offline replay: the input gate and engine of the node, fed in log order."""

    def __init__(self, files: list[Path], out: Path | None, overrides: dict[str, object]) -> None:
        params = recorded_parameters(files)
        params.update(overrides)
        try:
            check_parameters(params)
            config = engine_config(params)
        except (ValueError, TypeError) as err:
            raise LogError(f"{files[0]}: the recorded parameters cannot be used: {err}") from None
        self.params, self.overrides = params, overrides
        self.state = AdvisorState(AdvisorEngine(config), str(params["body_frame_id"]), str(params["orbital_frame_id"]),
                                  future_tolerance_ns=int(float(params["future_stamp_tolerance_s"]) * 1e9))
        self.report = ReplayReport()
        self.recorded_counts: dict[int, int] = {}
        self.recorded_targets: dict[int, np.ndarray] = {}
        self.new_counts: dict[int, int] = {}
        self.new_targets: dict[int, np.ndarray] = {}
        self.solve_stamp: int | None = None  # stamp of the recorded solve whose target comes next
        self.advisor_name = str(params.get("__node", ""))
        self.recorder = None
        if out is not None:
            from .recorder import McapRecorder

            self.recorder = McapRecorder(out, flush_period_s=60.0, max_file_mb=1e6)
            self.recorder.add_metadata(PARAMETERS_METADATA, {k: json.dumps(v) for k, v in params.items()})
        self.names, self.recorded_qos = _topic_names(files)
        self.registered: set[str] = set()

    def emit(self, topic: str, msg, log_ns: int) -> None:
        if self.recorder is None:
            return
        if topic not in self.registered:  # offered as recorded (outputs absent from the log: latched)
            self.recorder.add_topic(topic, type(msg), self.recorded_qos.get(topic) or _LATCHED_QOS_YAML)
            self.registered.add(topic)
        self.recorder.write(topic, msg, log_ns)

    def solve_and_emit(self, log_ns: int) -> None:
        state, frame = self.state, str(self.params["orbital_frame_id"])
        stamp = state.newest_stamp_ns
        try:
            advice = state.engine.complete(state.advise())
        except Exception as err:  # as the node: the failing input dropped, no target
            state.isolate_failure(err)
            self.report.solve_failures += 1
            self.new_counts.pop(stamp, None)
            self.new_targets.pop(stamp, None)
            self.emit(self.names["target_attitude"], target_msg(None, stamp, frame), log_ns)
            return
        self.report.solves += 1
        poses, target, status = advice_to_msgs(advice, stamp, frame, NODE_NAME)
        self.new_counts[stamp] = advice.solution.count
        self.new_targets.pop(stamp, None)
        if advice.target_index is not None:
            self.new_targets[stamp] = advice.dcm[advice.target_index]
        for leaf, msg in (("equilibria", poses), ("target_attitude", target), ("classification", status)):
            self.emit(self.names[leaf], msg, log_ns)

    def take(self, m: BagMessage) -> None:
        problems = self.report.problems
        if m.topic == PARAMETER_EVENTS_TOPIC and m.type_name == PARAMETER_EVENT_TYPE:
            if self.advisor_name and m.msg.node != self.advisor_name:
                return  # another node's parameters (a log of the whole graph)
            try:
                _apply_parameter_event(self.state, self.params, m.msg, self.overrides)
            except (ValueError, TypeError, KeyError, AttributeError) as err:
                problems.undecodable.append(f"{m.topic} at log time {m.log_time_ns}: unusable "
                                            f"parameter change ({type(err).__name__}: {err})")
                return
            self.emit(m.topic, m.msg, m.log_time_ns)
            if self.state.ready:  # the node re-solves its current inputs at once after a change: so do we
                self.solve_and_emit(m.log_time_ns)
            return
        kind_out = advisor_kind(m, OUTPUTS, problems)
        if kind_out == "equilibria":  # one solve: equilibria first, then its decision on the target
            self.solve_stamp = stamp_to_ns(m.msg.header.stamp)
            self.recorded_counts[self.solve_stamp] = len(m.msg.poses)
            self.recorded_targets.pop(self.solve_stamp, None)  # a re-solve at the same stamp replaces the last
            self.report.recorded_outputs += 1
        elif kind_out == "target_attitude" and self.solve_stamp == stamp_to_ns(m.msg.header.stamp):
            # the solve's own decision; a later NO TARGET without a solve (stale inputs, a
            # solver failure) is not a solve's output and is not compared
            q = target_from_msg(m.msg)
            if q is not None:
                self.recorded_targets[self.solve_stamp] = dcm_from_quaternion_xyzw(q)
            self.solve_stamp = None
        kind_in = advisor_kind(m, INPUTS, problems)
        if kind_in is None:
            return
        self.report.inputs += 1
        self.emit(m.topic, m.msg, m.log_time_ns)
        try:
            changed = offer_message(self.state, kind_in, m.msg, m.log_time_ns)
        except (InvalidMessage, InputError, ValueError):
            self.report.rejected += 1
            return
        finally:
            self.state.take_dropped()
        if changed:
            self.solve_and_emit(m.log_time_ns)

    def finish(self) -> ReplayReport:
        report = self.report
        if self.recorder is not None:
            self.recorder.close()
            report.out_files = self.recorder.files
        for stamp, count in sorted(self.recorded_counts.items()):
            if stamp not in self.new_counts:
                report.unmatched += 1
                continue
            report.compared += 1
            if self.new_counts[stamp] != count:
                report.changed_counts.append((stamp, count, self.new_counts[stamp]))
            old_t, new_t = self.recorded_targets.get(stamp), self.new_targets.get(stamp)
            if (old_t is None) != (new_t is None):
                report.changed_targets.append((stamp, math.inf))
            elif old_t is not None and float(rotation_angle(old_t, new_t)) > SAME_TARGET_RAD:
                report.changed_targets.append((stamp, float(rotation_angle(old_t, new_t))))
        return report


def _apply_parameter_event(state: AdvisorState, params: dict, event, overrides: dict) -> None:
    """Apply a recorded change; the caller's overrides stay in force over it."""
    from rclpy.parameter import parameter_value_to_python

    changed = {p.name: parameter_value_to_python(p.value) for p in event.changed_parameters if p.name in params}
    if not changed:
        return
    trial = {**params, **changed, **overrides}
    check_parameters(trial)  # raises for values the node would not have accepted
    config = engine_config(trial)
    params.update(trial)
    state.engine.reconfigure(config)
    state.body_frame_id, state.orbital_frame_id = str(params["body_frame_id"]), str(params["orbital_frame_id"])


def _topic_names(files: list[Path]) -> tuple[dict[str, str], dict[str, str]]:
    """(leaf name → recorded topic name, topic → its recorded ``offered_qos_profiles``);
    outputs missing from the log get the inputs' namespace."""
    from .bag import list_topics

    names: dict[str, str] = {}
    qos: dict[str, str] = {}
    for f in files:
        for info in list_topics(f):
            qos.setdefault(info.topic, info.metadata.get("offered_qos_profiles", ""))
            leaf = leaf_kind(info.topic, INPUTS + OUTPUTS)
            if leaf:
                names.setdefault(leaf, info.topic)
    namespace = next((names[k].rsplit("/", 1)[0] for k in INPUTS if k in names), "")
    for leaf in OUTPUTS:
        names.setdefault(leaf, f"{namespace}/{leaf}")
    return names, qos


#: The advisor's output QoS (reliable, transient-local, depth 1) as rosbag2 metadata, for
#: outputs a log does not contain (``ros/qos.py``'s LATCHED_QOS; logs/ imports no ros/).
_LATCHED_QOS_YAML = qos_profiles_yaml_from_dicts([{
    "history": "keep_last", "depth": 1, "reliability": "reliable", "durability": "transient_local",
    "deadline": {"sec": 0, "nsec": 0}, "lifespan": {"sec": 0, "nsec": 0}, "liveliness": "system_default",
    "liveliness_lease_duration": {"sec": 0, "nsec": 0}, "avoid_ros_namespace_conventions": False}])


@dataclass
class ReadProblems:
    """What reading a log met short of failing: undecodable messages (skipped) and files that
    end without a footer or at damage (read up to there)."""

    undecodable: list[str] = field(default_factory=list)
    incomplete: list[str] = field(default_factory=list)
    foreign: list[str] = field(default_factory=list)  # advisor topic names with other message types

    def warnings(self) -> list[str]:
        out = [f"{f} (run `sat-equilibria recover` for a finished copy)" for f in self.incomplete]
        if self.undecodable:
            out.append(f"{len(self.undecodable)} message(s) could not be decoded and were skipped; first: "
                       f"{self.undecodable[0]}")
        if self.foreign:
            out.append(f"{len(self.foreign)} message(s) on advisor topic names with another type, ignored; first: "
                       f"{self.foreign[0]}")
        return out


def read_logs(files: list[Path], problems: ReadProblems | None = None) -> Iterable[BagMessage]:
    """Every message of ``files`` in order; undecodable ones skipped and damaged ends noted in
    ``problems``; a file that is not MCAP raises ``LogError``."""
    from .bag import ScanResult

    problems = problems if problems is not None else ReadProblems()
    for f in files:
        result = ScanResult()
        yield from read_messages(f, undecodable=problems.undecodable, scan_result=result)
        if not result.complete:
            problems.incomplete.append(f"{f}: incomplete, {result.reason}")
        if result.orphans:
            problems.undecodable.append(f"{f}: {result.orphans} message(s) without a channel record")
