"""ROS 2 node ``equilibrium_advisor``: thin wiring around ``engine.AdvisorEngine``.

Topics (relative names: they follow the namespace and remaps):

* in  ``disturbance_torque`` geometry_msgs/Vector3Stamped — N·m, body frame
  (``header.frame_id`` must be ``body_frame_id``);
* in  ``inertia``            geometry_msgs/InertiaStamped — kg·m², body frame (m, com ignored);
* in  ``attitude``           geometry_msgs/QuaternionStamped — current attitude, Hamilton
  x y z w, maps body vectors to orbital vectors (``header.frame_id`` = ``orbital_frame_id``);
* in  ``rotor_momentum``     geometry_msgs/Vector3Stamped — optional gyrostat rotor momentum,
  N·m·s, body frame (switches to the seed 001 solver);
* out ``target_attitude``    geometry_msgs/QuaternionStamped — same convention, reliable,
  transient-local, depth 1; stamp = newest input stamp used.  Every decision is published:
  a target, or the explicit NO TARGET (the all-zero quaternion, ``msg_adapters.is_no_target``)
  when there is none (no stable equilibrium, none at all, a solver failure, stale inputs), so
  that no subscriber, early or late, can take a withdrawn target for a current one;
* out ``equilibria``         geometry_msgs/PoseArray — every equilibrium orientation;
* out ``classification``     diagnostic_msgs/DiagnosticStatus — count, stability, region;
* out ``/diagnostics``       diagnostic_msgs/DiagnosticArray — node health (inputs, losses,
  recording), 1 Hz on the steady clock (it runs without /clock too), and each rejected
  input at once.

A message that cannot be used (non-finite, unphysical inertia, out-of-range derived
quantities, wrong frame, stamp older than the last accepted on its topic or ahead of the
node's clock by more than ``future_stamp_tolerance_s``) is rejected with a diagnostic on
``/diagnostics`` and counted; the last good state is kept (and the latched classification
keeps describing it).  A solver failure restores the inputs of the last successful solve,
withdraws the target and is an ERROR on /diagnostics and in the classification.  No
callback lets an exception escape.
"""

from __future__ import annotations

import errno
import json
import sys
from collections import Counter
from pathlib import Path

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseArray, QuaternionStamped
from rcl_interfaces.msg import (
    FloatingPointRange,
    ParameterDescriptor,
    ParameterEvent,
    ParameterType,
    SetParametersResult,
)
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile

from msg_adapters import INPUT_TYPES, InvalidMessage, advice_to_msgs, classification_msg, offer_message, target_msg

from ..advisor.engine import Advice, AdvisorEngine, EngineConfig, Level
from ..advisor.parameters import (
    NODE_NAME,
    PARAMETER_EVENTS_TOPIC,
    PARAMETERS,
    PARAMETERS_METADATA,
    ParameterSpec,
    check_parameters,
    engine_config,
)
from ..advisor.state import AdvisorState
from ..errors import InputError, RecorderError
from .qos import DIAGNOSTICS_QOS, INPUT_QOS, LATCHED_QOS

#: A rejected input is reported on /diagnostics at once, at most this often per topic (the counts add up).
REJECTION_REPORT_PERIOD_NS = 100_000_000
#: With use_sim_time and no /clock for this long, the node says so on /rosout and /diagnostics.
NO_CLOCK_WARN_S = 3.0


def descriptor(spec: ParameterSpec) -> ParameterDescriptor:
    """The ROS descriptor of one entry of ``advisor.parameters.PARAMETERS`` (type, range, text)."""
    kind = {bool: ParameterType.PARAMETER_BOOL, float: ParameterType.PARAMETER_DOUBLE,
            str: ParameterType.PARAMETER_STRING}[type(spec.default)]
    d = ParameterDescriptor(type=kind, description=spec.description, read_only=spec.read_only)
    if spec.range is not None:
        d.floating_point_range = [FloatingPointRange(from_value=spec.range[0], to_value=spec.range[1], step=0.0)]
    return d


class EquilibriumAdvisor(Node):
    """The advisory node; see the module docstring for topics and behaviour."""

    def __init__(self, **kwargs) -> None:
        super().__init__(NODE_NAME, **kwargs)
        for name, spec in PARAMETERS.items():
            self.declare_parameter(name, spec.default, descriptor(spec))
        check_parameters(self._params())
        self.engine = AdvisorEngine(self._engine_config())
        self.state = AdvisorState(self.engine, self._param("body_frame_id"), self._param("orbital_frame_id"),
                                  future_tolerance_ns=int(self._param("future_stamp_tolerance_s") * 1e9))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.add_post_set_parameters_callback(self._record_parameter_change)
        self.rejected: Counter[str] = Counter()
        self.received: Counter[str] = Counter()  # input messages taken, per topic
        self.lost: Counter[str] = Counter()  # inputs that never reached the node, per topic
        self.solve_failures = 0
        self.last_rejection = ""
        self._last_rejection_report: dict[str, int] = {}
        self._sequence: dict[str, int] = {}  # last publication sequence number per input topic
        self.last_advice: Advice | None = None  # the last completed (classified) advice
        self.target_valid = False  # whether the latched target_attitude is a target (not NO TARGET)
        self._stale_reported = False
        self._pending = False
        self._last_solve_ns: int | None = None
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._started_steady_ns = self._steady.now().nanoseconds
        self._no_clock_warned = False

        self.recording_error = ""  # why recording is off ("" when on or disabled)
        self.recorder = self._open_recorder()
        self.pub_target = self._publisher(QuaternionStamped, "target_attitude", LATCHED_QOS)
        self.pub_equilibria = self._publisher(PoseArray, "equilibria", LATCHED_QOS)
        self.pub_classification = self._publisher(DiagnosticStatus, "classification", LATCHED_QOS)
        self.pub_diagnostics = self._publisher(DiagnosticArray, "/diagnostics", DIAGNOSTICS_QOS)
        self._subscriptions_by_topic = {}
        for kind, msg_type in INPUT_TYPES.items():
            self._subscribe(msg_type, kind, self._input_handler(kind))
        self._unclassified: tuple[Advice, int] | None = None
        self._last_margin_ns: int | None = None  # when the target's margin was last computed
        self._classify_guard = self.create_guard_condition(self._publish_classification)
        # one-shot: armed only while a solve is deferred by max_rate_hz (idle otherwise)
        self._rate_timer = self.create_timer(1.0 / self._param("max_rate_hz"), self._on_rate_timer, autostart=False)
        # health on the steady clock: it keeps coming with use_sim_time and no /clock
        self.create_timer(1.0, self._publish_health, clock=self._steady)

    @property
    def idle(self) -> bool:
        """No accepted input waits for a solve (deferred by max_rate_hz) and no classification
        for a published target is still to come (it follows on the next executor turn)."""
        return not self._pending and self._unclassified is None

    # ----------------------------------------------------------------- parameters
    def _param(self, name: str):
        return self.get_parameter(name).value

    def _params(self) -> dict:
        return {n: self._param(n) for n in PARAMETERS}

    def _engine_config(self, overrides: dict | None = None) -> EngineConfig:
        p = self._params()
        p.update(overrides or {})
        return engine_config(p)

    def _on_set_parameters(self, params) -> SetParametersResult:
        proposed = self._params()
        for param in params:
            if param.name in PARAMETERS:
                proposed[param.name] = param.value
        try:
            check_parameters(proposed)
            config = self._engine_config(proposed)
        except (ValueError, TypeError) as err:
            return SetParametersResult(successful=False, reason=str(err))
        self.engine.reconfigure(config)
        if proposed["max_rate_hz"] != self._param("max_rate_hz"):
            self.destroy_timer(self._rate_timer)
            self._rate_timer = self.create_timer(1.0 / proposed["max_rate_hz"], self._on_rate_timer,
                                                 autostart=False)
        self._last_margin_ns = None  # new parameters: recompute the margins
        self.state.body_frame_id = proposed["body_frame_id"]
        self.state.orbital_frame_id = proposed["orbital_frame_id"]
        self.state.future_tolerance_ns = int(proposed["future_stamp_tolerance_s"] * 1e9)
        self._pending = self.state.ready
        if self._pending:  # re-solve the inputs in force with the new values, once they are set
            self._rate_timer.reset()
        return SetParametersResult(successful=True)

    def _parameters_metadata(self, changed: dict | None = None) -> dict[str, str]:
        values = self._params()
        values.update(changed or {})
        meta = {n: json.dumps(v) for n, v in values.items()}
        meta["__node"] = json.dumps(self.get_fully_qualified_name())
        return meta

    def _record_parameter_change(self, params) -> None:
        """Accepted changes go into the log (ParameterEvent on /parameter_events), so that a
        replay re-solves every input with the parameters in force at that moment."""
        ours = [p for p in params if p.name in PARAMETERS]  # not use_sim_time and the like
        if self.recorder is None or not ours:
            return
        event = ParameterEvent(node=self.get_fully_qualified_name(),
                               changed_parameters=[p.to_parameter_msg() for p in ours])
        event.stamp = self.get_clock().now().to_msg()
        self._record(PARAMETER_EVENTS_TOPIC, event)
        # files opened by later rotations start from the parameters in force then
        self.recorder.set_metadata_for_rotation(
            PARAMETERS_METADATA, self._parameters_metadata({p.name: p.value for p in ours}))

    # ----------------------------------------------------------------- recording
    def _open_recorder(self):
        """The MCAP recorder, or None (disabled, or it cannot start: then ``recording_error``
        says why, /diagnostics carries it as an ERROR, and the node advises all the same)."""
        if not self._param("mcap.enabled"):
            return None
        from ..logs.recorder import McapRecorder

        try:
            recorder = McapRecorder(Path(str(self._param("mcap.path"))),
                                    flush_period_s=self._param("mcap.flush_period_s"),
                                    max_file_mb=self._param("mcap.max_file_mb"))
            recorder.add_metadata(PARAMETERS_METADATA, self._parameters_metadata())
            recorder.add_topic(PARAMETER_EVENTS_TOPIC, ParameterEvent, DIAGNOSTICS_QOS)
        except (RecorderError, OSError, ValueError) as err:
            self.recording_error = f"recording off: {err}; it will not retry (fix mcap.path and restart)"
            self.get_logger().error(self.recording_error)
            return None
        return recorder

    def _record(self, topic: str, msg) -> None:
        if self.recorder is None:
            return
        try:
            self.recorder.write(topic, msg, self._now_ns())
        except RecorderError as err:
            self.get_logger().error(f"MCAP: {err}", throttle_duration_sec=10.0)
        except Exception as err:
            self.get_logger().error(f"MCAP write failed on {topic}: {err!r}", throttle_duration_sec=10.0)

    def _recording_status(self) -> DiagnosticStatus:
        """``<node>: recording`` for /diagnostics; retries a suspended recorder (at 1 Hz)."""
        name = f"{self.get_name()}: recording"
        rec = self.recorder
        if rec is None:
            if self.recording_error:
                return DiagnosticStatus(level=DiagnosticStatus.ERROR, name=name, hardware_id=self.get_name(),
                                        message=self.recording_error)
            return DiagnosticStatus(level=DiagnosticStatus.OK, name=name, hardware_id=self.get_name(),
                                    message="recording disabled (mcap.enabled false)")
        if rec.error is not None and rec.retryable and rec.resume():
            self.get_logger().warn(f"MCAP recording resumed in {rec.files[-1]} ({rec.dropped} messages not recorded)")
        values = [KeyValue(key="files", value=",".join(map(str, rec.files))),
                  KeyValue(key="not_recorded", value=str(rec.dropped))]
        if rec.error is not None:
            retry = ("retrying every second" if rec.retryable
                     else "it will not retry (fix the path and restart)")
            code = errno.errorcode.get(rec.error.errno or 0, "")
            return DiagnosticStatus(level=DiagnosticStatus.ERROR, name=name, hardware_id=self.get_name(),
                                    message=f"recording suspended: {rec.error} {code}; {retry}; the last file is "
                                            f"readable up to its last flush (sat-equilibria recover)",
                                    values=values)
        return DiagnosticStatus(level=DiagnosticStatus.OK, name=name, hardware_id=self.get_name(),
                                message=f"recording to {rec.files[-1]}" if rec.files else "recording", values=values)

    # ----------------------------------------------------------------- plumbing
    def _topic_name(self, topic: str) -> str:
        return self.resolve_topic_name(topic)

    def _publisher(self, msg_type, topic: str, qos: QoSProfile):
        pub = self.create_publisher(msg_type, topic, qos)
        if self.recorder is not None:
            try:
                self.recorder.add_topic(self._topic_name(topic), msg_type, qos)
            except RecorderError as err:
                self.get_logger().error(f"MCAP: {err}")
        return pub

    def _subscribe(self, msg_type, topic: str, handler) -> None:
        name = self._topic_name(topic)
        if self.recorder is not None:
            try:
                self.recorder.add_topic(name, msg_type, INPUT_QOS)
            except RecorderError as err:
                self.get_logger().error(f"MCAP: {err}")

        def callback(msg, info, _name=name, _handler=handler):
            self.received[_name] += 1
            try:
                self._count_gap(_name, info)
            except Exception as err:
                self.get_logger().error(f"loss accounting failed on {_name}: {err!r}", throttle_duration_sec=10.0)
            self._record(_name, msg)
            try:
                _handler(msg)
            except (InvalidMessage, InputError, ValueError) as err:
                self._reject(_name, str(err))
            except Exception as err:
                self._reject(_name, f"internal error: {err!r}")
                self.get_logger().error(f"unexpected error on {_name}: {err!r}")

        def on_lost(info, _name=name) -> None:
            self.lost[_name] += int(info.total_count_change)

        sub = self.create_subscription(msg_type, topic, callback, INPUT_QOS,
                                       event_callbacks=SubscriptionEventCallbacks(message_lost=on_lost))
        self._subscriptions_by_topic[name] = sub

    def _count_gap(self, topic: str, info: dict) -> None:
        """Inputs lost between the publisher and this node: gaps in the publication sequence
        numbers (counted while the topic has exactly one publisher; with several they
        interleave), besides the RMW's message-lost event."""
        seq = info.get("publication_sequence_number") if isinstance(info, dict) else None
        if seq is None:
            return
        last = self._sequence.get(topic)
        self._sequence[topic] = seq
        if last is not None and seq > last + 1 and self._subscriptions_by_topic[topic].get_publisher_count() == 1:
            self.lost[topic] += seq - last - 1

    def _publish(self, pub, msg) -> None:
        pub.publish(msg)
        self._record(pub.topic_name, msg)

    def _reject(self, topic: str, reason: str) -> None:
        self.rejected[topic] += 1
        self.last_rejection = f"{topic}: {reason}"
        self.get_logger().warn(f"rejected {self.last_rejection}", throttle_duration_sec=1.0)
        # reported at once on /diagnostics (ERROR); the latched classification keeps
        # describing the last good state, which is what a late joiner should see
        now = self._now_ns()
        last = self._last_rejection_report.get(topic)
        if last is None or not 0 <= now - last < REJECTION_REPORT_PERIOD_NS:  # throttled per topic
            self._last_rejection_report[topic] = now
            self._publish_health(extra=self._error_status(
                "input", f"input rejected ({reason}); last good state kept",
                rejected_topic=topic, rejected_total=str(sum(self.rejected.values()))))

    def _error_status(self, what: str, message: str, **values: str) -> DiagnosticStatus:
        return DiagnosticStatus(level=DiagnosticStatus.ERROR, name=f"{self.get_name()}: {what}", message=message,
                                hardware_id=self.get_name(),
                                values=[KeyValue(key=k, value=v) for k, v in values.items()])

    # ----------------------------------------------------------------- inputs
    def _input_handler(self, kind: str):
        def handler(msg) -> None:
            changed = offer_message(self.state, kind, msg, self._now_ns())
            # after a withdrawal for staleness, the refresh itself (even with the same values)
            # brings the advice back
            if changed or (self._stale_reported and self.state.ready and not self._stale_inputs()):
                self._pending = True
                self._maybe_solve()
        return handler

    def _now_ns(self) -> int:
        return self.get_clock().now().nanoseconds

    def _on_rate_timer(self) -> None:
        try:
            self._rate_timer.cancel()  # one shot
            self._maybe_solve()
        except Exception as err:
            self.get_logger().error(f"rate timer failed: {err!r}", throttle_duration_sec=10.0)

    def _stale_inputs(self) -> list[str]:
        if not self._param("withdraw_when_stale"):
            return []
        return self.state.stale(self._now_ns(), int(self._param("stale_timeout_s") * 1e9))

    def _maybe_solve(self) -> None:
        if not self._pending or self._stale_inputs():
            return  # (stale: the next fresh torque or inertia solves)
        now = self._now_ns()  # ROS time: under simulation the same solves at the same simulated times
        period_ns = 1e9 / self._param("max_rate_hz")
        if self._last_solve_ns is not None and 0 <= now - self._last_solve_ns < period_ns:
            if self._rate_timer.is_canceled():
                self._rate_timer.reset()  # the deferred solve runs one period from now
            return
        self._pending = False
        self._last_solve_ns = now
        stamp = self.state.newest_stamp_ns
        try:
            advice = self.state.advise()
        except Exception as err:
            self._solve_failed(err, stamp)
            return
        self._stale_reported = False
        self._publish_advice(advice)  # last_advice is set once the classification completes it

    def _solve_failed(self, err: Exception, stamp_ns: int) -> None:
        """ERROR on /diagnostics and in the classification, the target withdrawn, and the inputs
        of the last successful solve restored (the failing input never becomes the state)."""
        self.solve_failures += 1
        restored = self.state.rollback()
        what = f"solver failed ({type(err).__name__}: {err})"
        self.get_logger().error(f"{what}; inputs {', '.join(restored) or 'none'} restored to the last good state")
        self._unclassified = None
        frame = self._param("orbital_frame_id")
        self._publish(self.pub_target, target_msg(None, stamp_ns, frame))
        self.target_valid = False
        values = {"status": "solver_failed", "events": "target_withdrawn", "error": str(err)[:500],
                  "restored_inputs": ",".join(restored)}
        self._publish(self.pub_classification, classification_msg(
            int(Level.ERROR), f"{what}; target withdrawn; last good inputs kept", values, self.get_name()))
        self._publish_health(extra=self._error_status("solver", f"{what}; target withdrawn", **values))

    # ----------------------------------------------------------------- outputs
    def _publish_advice(self, advice: Advice) -> None:
        """Equilibria and target (or NO TARGET) now; the classification, which carries the
        target's torque margins (a few ms), from the next executor turn (guard condition), so
        that the target's latency does not include them."""
        frame = self._param("orbital_frame_id")
        poses, target, _ = advice_to_msgs(advice, self.state.newest_stamp_ns, frame, self.get_name())
        self._publish(self.pub_equilibria, poses)
        self._publish(self.pub_target, target)
        self.target_valid = advice.target_index is not None
        self._unclassified = (advice, self.state.newest_stamp_ns)
        self._classify_guard.trigger()

    def _publish_classification(self) -> None:
        try:
            self._publish_classification_unguarded()
        except Exception as err:
            self.get_logger().error(f"classification failed: {err!r}", throttle_duration_sec=10.0)

    def _publish_classification_unguarded(self) -> None:
        if self._unclassified is None:
            return
        advice, stamp = self._unclassified
        self._unclassified = None
        now = self._now_ns()
        age = None if self._last_margin_ns is None else now - self._last_margin_ns
        reuse = age is not None and 0 <= age < self._param("margin_period_s") * 1e9
        try:
            advice = self.engine.complete(advice, reuse_margin=reuse)
        except Exception as err:
            self.get_logger().error(f"completing the advice failed: {err!r}", throttle_duration_sec=10.0)
            advice = self.engine.complete(advice, margin=False)
        if advice.margin is not None and not reuse:
            self._last_margin_ns = now
        self.last_advice = advice
        status = advice_to_msgs(advice, stamp, self._param("orbital_frame_id"), self.get_name())[2]
        self._publish(self.pub_classification, status)

    def _withdraw_if_stale(self) -> None:
        """While the torque or the inertia is stale: NO TARGET on target_attitude (once) and a
        STALE classification describing why."""
        stale = self._stale_inputs() if self.state.ready else []
        if not stale or self._stale_reported:
            return
        self._stale_reported = True
        timeout = self._param("stale_timeout_s")
        stamp = self.state.newest_stamp_ns
        self._publish(self.pub_target, target_msg(None, stamp, self._param("orbital_frame_id")))
        self.target_valid = False
        message = f"inputs stale ({', '.join(stale)} older than stale_timeout_s = {timeout:g} s): target withdrawn"
        values = dict(self.last_advice.values()) if self.last_advice is not None else {}
        values.update({"status": "stale", "events": "target_withdrawn", "target_index": "",
                       "target_angle_deg": "", "stale_inputs": ",".join(stale)})
        self._publish(self.pub_classification, classification_msg(int(Level.STALE), message, values, self.get_name()))
        self.get_logger().warn(message)

    def _publish_health(self, extra: DiagnosticStatus | None = None) -> None:
        try:
            self._publish_health_unguarded(extra)
        except Exception as err:
            self.get_logger().error(f"health/flush failed: {err!r}", throttle_duration_sec=10.0)

    def _clock_status(self) -> str:
        """Non-empty when use_sim_time is on and no /clock has arrived (the ROS clock reads 0)."""
        if not self.get_parameter("use_sim_time").value or self._now_ns() != 0:
            return ""
        waited = (self._steady.now().nanoseconds - self._started_steady_ns) / 1e9
        if waited < NO_CLOCK_WARN_S:
            return ""
        text = f"use_sim_time is true but no /clock has arrived in {waited:.0f} s: simulated time is frozen at 0"
        if not self._no_clock_warned:
            self._no_clock_warned = True
            self.get_logger().warn(text)
        return text

    def _publish_health_unguarded(self, extra: DiagnosticStatus | None) -> None:
        if extra is None:
            self._withdraw_if_stale()
        now = self._now_ns()
        st = self.state
        stale = st.stale(now, int(self._param("stale_timeout_s") * 1e9))
        values = [KeyValue(key=f"{name}_age_s", value="never" if slot.received_ns is None
                           else f"{(now - slot.received_ns) / 1e9:.3f}") for name, slot in st.slots.items()]
        values += [KeyValue(key=f"rejected:{t}", value=str(n)) for t, n in sorted(self.rejected.items())]
        values.append(KeyValue(key="rejected_total", value=str(sum(self.rejected.values()))))
        values.append(KeyValue(key="last_rejection", value=self.last_rejection))
        values += [KeyValue(key=f"received:{t}", value=str(n)) for t, n in sorted(self.received.items())]
        values += [KeyValue(key=f"lost:{t}", value=str(n)) for t, n in sorted(self.lost.items())]
        values.append(KeyValue(key="lost_total", value=str(sum(self.lost.values()))))
        values.append(KeyValue(key="solve_failures", value=str(self.solve_failures)))
        values.append(KeyValue(key="clock_jumps_back", value=str(st.time_jumps)))
        values.append(KeyValue(key="target_valid", value=str(self.target_valid).lower()))
        if self.last_advice is not None:
            values.append(KeyValue(key="solve_time_us", value=f"{self.last_advice.solve_time_us:.1f}"))
        problems = []
        if stale:
            problems.append(f"stale or missing: {', '.join(stale)}")
        if sum(self.lost.values()):
            problems.append(f"{sum(self.lost.values())} inputs lost before reaching the node")
        clock = self._clock_status()
        if clock:
            problems.append(clock)
        level = DiagnosticStatus.WARN if problems else DiagnosticStatus.OK
        message = "; ".join(problems) if problems else "inputs fresh"
        statuses = [DiagnosticStatus(level=level, name=f"{self.get_name()}: health", message=message,
                                     hardware_id=self.get_name(), values=values), self._recording_status()]
        arr = DiagnosticArray(status=statuses + ([extra] if extra is not None else []))
        arr.header.stamp = self.get_clock().now().to_msg()
        self._publish(self.pub_diagnostics, arr)
        if self.recorder is not None:
            try:
                self.recorder.flush_if_due()
            except RecorderError as err:
                self.get_logger().error(f"MCAP: {err}", throttle_duration_sec=10.0)

    def close(self) -> None:
        """Finish the MCAP file; idempotent."""
        if self.recorder is not None:
            self.recorder.close()


def main(argv: list[str] | None = None) -> int:
    """Console script ``equilibrium_advisor`` (``ros2 run sat_equilibria_ros equilibrium_advisor``)."""
    rclpy.init(args=argv if argv is not None else sys.argv)
    node = None
    try:
        node = EquilibriumAdvisor()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            try:
                node.close()
            except Exception as err:
                print(f"equilibrium_advisor: closing the MCAP log failed: {err!r}", file=sys.stderr)
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
