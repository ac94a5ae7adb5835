"""What the plain and the managed (lifecycle) advisor share: the rclpy wiring around
``advisor.state.AdvisorState`` and ``advisor.engine.AdvisorEngine`` (topics and behaviour in
``ros/node.py``).

``AdvisorWiring`` is a mixin for ``rclpy.node.Node`` / ``rclpy.lifecycle.LifecycleNode``:
``_declare`` (parameters, at construction), ``_build`` (engine, state, recorder,
publishers, subscriptions, timers: construction for the plain node, ``configure`` for the
managed one), ``_teardown`` (the reverse).  Solves happen only while ``active``.  Parameters
and the log are ``parameter_wiring.ParameterWiring``.
"""

from __future__ import annotations

from collections import Counter

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseArray, QuaternionStamped
from rclpy.clock import Clock, ClockType, JumpThreshold
from rclpy.duration import Duration
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.qos import QoSProfile
from std_msgs.msg import Float64MultiArray
from visualization_msgs.msg import MarkerArray

from msg_adapters import INPUT_TYPES, InvalidMessage, advice_to_msgs, classification_msg, offer_message, target_msg

from ..advisor.engine import Advice, AdvisorEngine, ConfidenceJob, Level
from ..advisor.parameters import PARAMETERS, check_parameters
from ..advisor.state import AdvisorState
from ..core.attitude import rotation_angle
from ..errors import InputError, RecorderError
from ..logs.cdr import serialize
from .diagnostics import health_values, recording_status
from .markers import advice_values, equilibria_markers, withdrawn_markers, withdrawn_values
from .parameter_wiring import ParameterWiring, descriptor
from .qos import DIAGNOSTICS_QOS, INPUT_QOS, LATCHED_QOS, fresh, overridable

#: A rejected input is reported on /diagnostics at once, at most this often per topic (the counts add up).
REJECTION_REPORT_PERIOD_NS = 100_000_000
#: With use_sim_time and no /clock for this long, the node says so on /rosout and /diagnostics.
NO_CLOCK_WARN_S = 3.0
#: Longest rejection reason kept (characters).
REASON_MAX = 300
#: The markers are rebuilt when an equilibrium turned by more than this (rad), or the verdicts
#: or the target changed: the same picture is not sent again.
MARKER_STILL_RAD = 1e-3


class AdvisorWiring(ParameterWiring):
    """The advisor's callbacks and outputs; mixed into a Node or a LifecycleNode."""

    # -------------------------------------------------------------- set-up and tear-down
    def _declare(self) -> None:
        for name, spec in PARAMETERS.items():
            self.declare_parameter(name, spec.default, descriptor(spec))
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.add_post_set_parameters_callback(self._after_parameters_set)
        self.active = False
        self.engine: AdvisorEngine | None = None
        self.state: AdvisorState | None = None
        self.recorder = None
        self.recording_error = ""  # why recording is off ("" when on or disabled)
        self.last_advice: Advice | None = None  # the last completed (classified) advice
        self.target_valid = False  # whether the latched target_attitude is a target (not NO TARGET)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._entities: list = []  # publishers, subscriptions, timers, guard made by _build

    def _build(self) -> None:
        """Engine, state, recorder, publishers, subscriptions and timers (raises ``InputError``
        for parameters that are not usable)."""
        check_parameters(self._params())
        self.engine = AdvisorEngine(self._engine_config())
        self.state = AdvisorState(self.engine, self._param("body_frame_id"), self._param("orbital_frame_id"),
                                  future_tolerance_ns=int(self._param("future_stamp_tolerance_s") * 1e9))
        self.rejected: Counter[str] = Counter()
        self.received: Counter[str] = Counter()  # input messages taken, per topic
        self.lost: Counter[str] = Counter()  # inputs that never reached the node, per topic
        self.solve_failures = 0
        self.last_rejection = ""
        self._last_rejection_report: dict[str, int] = {}
        self._sequence: dict[str, int] = {}  # last publication sequence number per input topic
        self._uncountable: set[str] = set()  # topics whose losses cannot be counted (several publishers)
        self._stale_reported = False
        self._pending = False
        self._last_solve_ns: int | None = None
        self._started_steady_ns = self._steady.now().nanoseconds
        self._no_clock_warned = False
        self._unclassified: tuple[Advice, int] | None = None
        self._confidence_job: tuple[ConfidenceJob, int] | None = None  # the classification's, in steps
        self._markers_shown: tuple | None = None  # what the latched markers show
        self._last_margin_ns: int | None = None  # when the target's margin was last computed
        self._classification_status: DiagnosticStatus | None = None  # the latest, repeated on /diagnostics
        self.recording_error = ""
        self._recorder_retry = False
        self._recorded_topics: list[tuple] = []  # (topic, type, QoS) of every publisher and subscription
        self.recorder = self._open_recorder()
        self.pub_target = self._publisher(QuaternionStamped, "target_attitude", LATCHED_QOS)
        self.pub_equilibria = self._publisher(PoseArray, "equilibria", LATCHED_QOS)
        self.pub_classification = self._publisher(DiagnosticStatus, "classification", LATCHED_QOS)
        self.pub_markers = self._publisher(MarkerArray, "equilibria_markers", LATCHED_QOS)
        self.pub_values = self._publisher(Float64MultiArray, "advice_values", LATCHED_QOS)
        self.pub_diagnostics = self._publisher(DiagnosticArray, "/diagnostics", DIAGNOSTICS_QOS)
        self._input_subscriptions: dict[str, object] = {}
        for kind, msg_type in INPUT_TYPES.items():
            self._subscribe(msg_type, kind, self._input_handler(kind))
        self._warn_unmatched_qos_overrides()
        self._classify_guard = self.create_guard_condition(self._publish_classification)
        # one-shot: armed only while a solve is deferred by max_rate_hz (idle otherwise)
        self._rate_timer = self.create_timer(1.0 / self._param("max_rate_hz"), self._on_rate_timer, autostart=False)
        # health on the steady clock: it keeps coming with use_sim_time and no /clock
        self._health_timer = self.create_timer(1.0, self._publish_health, clock=self._steady)
        self._entities += [self._classify_guard, self._rate_timer, self._health_timer]
        self._jump_handler = self.get_clock().create_jump_callback(
            JumpThreshold(min_forward=None, min_backward=Duration(nanoseconds=-1), on_clock_change=True),
            post_callback=self._on_clock_jump)

    def _teardown(self) -> None:
        """Destroy what ``_build`` made and finish the log (idempotent)."""
        self.active = False
        for entity in reversed(self._entities):
            try:
                self._destroy(entity)
            except Exception as err:
                self.get_logger().error(f"destroying {entity!r} failed: {err!r}")
        self._entities = []
        handler = getattr(self, "_jump_handler", None)
        if handler is not None:
            handler.unregister()
            self._jump_handler = None
        self.close()
        self.recorder = None
        self.engine = self.state = None
        self.last_advice = None  # (a reconfigured node must not describe the old inputs)
        self.target_valid = False

    def _destroy(self, entity) -> None:
        kind = type(entity).__name__
        if kind == "GuardCondition":
            self.destroy_guard_condition(entity)
        elif kind == "Timer":
            self.destroy_timer(entity)
        elif kind == "Subscription":
            self.destroy_subscription(entity)
        elif kind == "LifecyclePublisher":
            self.destroy_lifecycle_publisher(entity)
        else:
            self.destroy_publisher(entity)

    @property
    def idle(self) -> bool:
        """No accepted input waits for a solve (deferred by max_rate_hz) and no classification
        for a published target is still to come (it follows on the next executor turn)."""
        waiting = getattr(self, "_pending", False) and self.active and not self._stale_inputs()
        return not waiting and getattr(self, "_unclassified", None) is None and \
            getattr(self, "_confidence_job", None) is None

    @property
    def full_name(self) -> str:
        """The node's fully qualified name: names its /diagnostics statuses (two advisors in two
        namespaces stay apart)."""
        return self.get_fully_qualified_name()

    @property
    def hardware_id(self) -> str:
        return str(self._param("diagnostics.hardware_id")) or self.full_name

    def close(self) -> None:
        """Finish the MCAP log; idempotent."""
        if self.recorder is not None:
            self.recorder.close()

    # ----------------------------------------------------------------- plumbing
    def _make_publisher(self, msg_type, topic: str, qos: QoSProfile):
        return self.create_publisher(msg_type, topic, qos, qos_overriding_options=overridable())

    def _publisher(self, msg_type, topic: str, qos: QoSProfile):
        pub = self._make_publisher(msg_type, topic, fresh(qos))
        self._entities.append(pub)
        self._recorded_topics.append((pub.topic_name, msg_type, pub.qos_profile))
        if self.recorder is not None:
            try:
                self.recorder.add_topic(pub.topic_name, msg_type, pub.qos_profile)  # (after the overrides)
            except RecorderError as err:
                self.get_logger().error(f"MCAP: {err}")
        return pub

    def _subscribe(self, msg_type, topic: str, handler) -> None:
        name = self.resolve_topic_name(topic)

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

        sub = self.create_subscription(msg_type, topic, callback, fresh(INPUT_QOS),
                                       event_callbacks=SubscriptionEventCallbacks(message_lost=on_lost),
                                       qos_overriding_options=overridable())
        self._entities.append(sub)
        self._input_subscriptions[name] = sub
        self._recorded_topics.append((name, msg_type, sub.qos_profile))
        if self.recorder is not None:
            try:
                self.recorder.add_topic(name, msg_type, sub.qos_profile)
            except RecorderError as err:
                self.get_logger().error(f"MCAP: {err}")

    def _warn_unmatched_qos_overrides(self) -> None:
        """A ``qos_overrides.…`` given for a topic this node does not have is said once (rclpy
        ignores it silently; topic names are resolved: under /sat1 the key is
        ``qos_overrides./sat1/disturbance_torque…``)."""
        for name in getattr(self, "_parameter_overrides", {}):
            if name.startswith("qos_overrides.") and not self.has_parameter(name):
                self.get_logger().warn(f"{name} matches no publisher or subscription of this node (topic names "
                                       f"are resolved: under a namespace the key names /<namespace>/<topic>)")

    def _count_gap(self, topic: str, info: dict) -> None:
        """Inputs lost between the publisher and this node: gaps in the publication sequence
        numbers (counted while the topic has exactly one publisher; with several they
        interleave), besides the RMW's message-lost event."""
        seq = info.get("publication_sequence_number") if isinstance(info, dict) else None
        if seq is None:
            return
        if self._input_subscriptions[topic].get_publisher_count() != 1:
            self._sequence.pop(topic, None)  # several writers interleave their numbers: not countable
            self._uncountable.add(topic)
            return
        self._uncountable.discard(topic)
        last = self._sequence.get(topic)
        self._sequence[topic] = seq
        if last is not None and seq > last + 1:
            self.lost[topic] += seq - last - 1

    def _publish(self, pub, msg) -> None:
        """Publish ``msg`` and record the same bytes (serialized once, exact: ``logs/cdr.py``);
        a disabled lifecycle publisher publishes nothing, and nothing is recorded."""
        if not getattr(pub, "is_activated", True):
            return
        data = serialize(msg)
        pub.publish(data)
        self._record(pub.topic_name, data)

    def _reject(self, topic: str, reason: str) -> None:
        if len(reason) > REASON_MAX:  # (a hostile message must not fill /diagnostics and the log)
            reason = reason[:REASON_MAX] + f"… ({len(reason)} characters)"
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

    def _status(self, level: int, what: str, message: str, values: list[KeyValue] | None = None) -> DiagnosticStatus:
        return DiagnosticStatus(level=bytes([level]), name=f"{self.full_name}: {what}", message=message,
                                hardware_id=self.hardware_id, values=values or [])

    def _error_status(self, what: str, message: str, **values: str) -> DiagnosticStatus:
        return self._status(2, what, message, [KeyValue(key=k, value=v) for k, v in values.items()])

    # ----------------------------------------------------------------- inputs and solving
    def _input_handler(self, kind: str):
        def handler(msg) -> None:
            assert self.state is not None
            try:
                changed = offer_message(self.state, kind, msg, self._now_ns())
            finally:
                self._report_dropped()  # (an inertia may drop a torque that was never usable)
            if changed:
                self._pending = True
                self._maybe_solve()
        return handler

    def _report_dropped(self) -> list[str]:
        """Inputs the state dropped (never usable, or failing the solver) are rejections too."""
        assert self.state is not None
        dropped = self.state.take_dropped()
        for name, reason in dropped:
            self._reject(self.resolve_topic_name(name), f"dropped from the inputs in force: {reason}")
        return [name for name, _ in dropped]

    def _now_ns(self) -> int:
        return self.get_clock().now().nanoseconds

    def _on_clock_jump(self, jump) -> None:
        """The ROS clock went back or changed kind (a /clock reset, use_sim_time switched): ages
        and the rate limit are re-based on the new clock (nothing waits for time to return)."""
        try:
            if self.state is None:
                return
            now = self._now_ns()
            self.state.clock_jumped_back(now)
            self._last_solve_ns = None
            self._last_margin_ns = None
            self._last_rejection_report = {}
            self.get_logger().warn(f"the ROS clock jumped back to {now / 1e9:.3f} s: arrival times re-based")
            if self._pending:
                self._rate_timer.cancel()
                self._classify_guard.trigger()  # solve on the next executor turn
        except Exception as err:  # a callback must not take the node down
            self.get_logger().error(f"clock jump handling failed: {err!r}")

    def _on_rate_timer(self) -> None:
        try:
            self._rate_timer.cancel()  # one shot
            self._maybe_solve()
        except Exception as err:
            self.get_logger().error(f"rate timer failed: {err!r}", throttle_duration_sec=10.0)

    def _stale_inputs(self) -> list[str]:
        if not self._param("withdraw_when_stale") or self.state is None:
            return []
        return self.state.stale(self._now_ns(), int(self._param("stale_timeout_s") * 1e9))

    def _maybe_solve(self) -> None:
        if not self.active or not self._pending or self._stale_inputs():
            return  # (inactive: on activation; stale: the next fresh torque or inertia solves)
        assert self.state is not None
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
        assert self.state is not None
        self.solve_failures += 1
        what = f"solver failed ({type(err).__name__}: {str(err)[:REASON_MAX]})"
        dropped = self.state.isolate_failure(err)
        self.get_logger().error(f"{what}; dropped from the inputs in force: {', '.join(dropped) or 'none'}")
        self._unclassified = None
        self._withdraw(stamp_ns, Level.ERROR, f"{what}; target withdrawn; {', '.join(dropped) or 'nothing'} dropped",
                       {"status": "solver_failed", "events": "target_withdrawn", "error": str(err)[:REASON_MAX],
                        "dropped_inputs": ",".join(dropped)})
        self._publish_health(extra=self._error_status("solver", f"{what}; target withdrawn",
                                                      dropped_inputs=",".join(dropped)))
        self._report_dropped()
        if self.state.ready:  # the inputs in force without the culprit: advised one rate period later
            self._pending = True
            self._rate_timer.reset()

    def _withdraw(self, stamp_ns: int, level: Level, message: str, values: dict[str, str]) -> None:
        """NO TARGET on target_attitude and a classification saying why (and on /diagnostics)."""
        self._confidence_job = None
        self._publish(self.pub_target, target_msg(None, stamp_ns, self._param("orbital_frame_id")))
        self.target_valid = False
        status = classification_msg(int(level), message, {**values, "stamp_ns": str(int(stamp_ns))}, self.full_name,
                                    self.hardware_id)
        self._publish(self.pub_classification, status)
        self._classification_status = status
        frame = self._param("orbital_frame_id")
        self._publish(self.pub_markers, withdrawn_markers(stamp_ns, frame, message))
        self._markers_shown = None
        self._publish(self.pub_values, withdrawn_values(values, int(level)))
        self._publish_diagnostics([status])

    def withdraw_before_exit(self, reason: str = "advisor shutting down: no target") -> None:
        """NO TARGET before the node goes (shutdown, SIGINT/SIGTERM): a controller that holds
        the last target must not keep steering to it.  Waits up to a second for the reliable
        subscribers' acknowledgement."""
        if not self.active or self.state is None or not self.state.ready:
            return
        try:
            self._withdraw(self.state.newest_stamp_ns, Level.WARN, reason,
                           {"status": "shutdown", "events": "target_withdrawn"})
            self.pub_target.wait_for_all_acked(Duration(seconds=1))
        except Exception as err:
            self.get_logger().error(f"withdrawing the target at exit failed: {err!r}")

    # ----------------------------------------------------------------- outputs
    def _publish_advice(self, advice: Advice) -> None:
        """Equilibria and target (or NO TARGET) now; the classification, which carries the
        target's torque margins (a few ms), and the markers (~100 Marker messages to build)
        from the next executor turn (guard condition), so that the target's latency does not
        include them."""
        assert self.state is not None
        frame = self._param("orbital_frame_id")
        stamp = self.state.newest_stamp_ns
        poses, target, _ = advice_to_msgs(advice, stamp, frame, self.full_name)
        self._publish(self.pub_equilibria, poses)
        self._publish(self.pub_target, target)
        self.target_valid = advice.target_index is not None
        self._unclassified = (advice, stamp)
        self._classify_guard.trigger()

    def _publish_classification(self) -> None:
        try:
            self._publish_classification_unguarded()
        except Exception as err:
            self.get_logger().error(f"classification failed: {err!r}", throttle_duration_sec=10.0)

    def _publish_classification_unguarded(self) -> None:
        if self._unclassified is None and self._pending:
            self._maybe_solve()  # (after a clock jump)
        if self._unclassified is None or self.engine is None:
            if self._confidence_job is not None:
                self._step_confidence()
            return
        advice, stamp = self._unclassified
        self._unclassified = None
        self._confidence_job = None  # (a newer advice: the older one's confidence is moot)
        now = self._now_ns()
        age = None if self._last_margin_ns is None else now - self._last_margin_ns
        reuse = age is not None and 0 <= age < self._param("margin_period_s") * 1e9
        try:
            advice = self.engine.complete(advice, reuse_margin=reuse, confidence=False)
        except Exception as err:
            self.get_logger().error(f"completing the advice failed: {err!r}", throttle_duration_sec=10.0)
            advice = self.engine.complete(advice, margin=False)
        if advice.margin is not None and not reuse:
            self._last_margin_ns = now
        self._publish_markers(advice, stamp)
        result = self.engine.confidence_job(advice, reuse)
        if isinstance(result, ConfidenceJob):  # a step per executor turn: inputs are answered in between
            self._confidence_job = (result, stamp)
            self._classify_guard.trigger()
            return
        self._emit_classification(result, stamp)

    def _publish_markers(self, advice: Advice, stamp: int) -> None:
        """The 3D markers of ``advice``, unless they would show the same picture as the latched
        ones: the same equilibria (to 0.05°), verdicts and target."""
        key = (tuple(advice.stability.verdicts), advice.target_index)
        last = self._markers_shown
        if last is not None and last[0] == key and len(last[1]) == len(advice.dcm) and (
                len(advice.dcm) == 0 or float(np.max(rotation_angle(last[1], advice.dcm))) < MARKER_STILL_RAD):
            return
        self._publish(self.pub_markers, equilibria_markers(advice, stamp, self._param("orbital_frame_id")))
        self._markers_shown = (key, np.array(advice.dcm, copy=True))

    def _step_confidence(self) -> None:
        assert self._confidence_job is not None
        job, stamp = self._confidence_job
        advice = job.step()
        if advice is None:
            self._classify_guard.trigger()
            return
        self._confidence_job = None
        self._emit_classification(advice, stamp)

    def _emit_classification(self, advice: Advice, stamp: int) -> None:
        self.last_advice = advice
        status = advice_to_msgs(advice, stamp, self._param("orbital_frame_id"), self.full_name, self.hardware_id)[2]
        self._publish(self.pub_classification, status)
        self._publish(self.pub_values, advice_values(advice))
        self._classification_status = status
        self._publish_diagnostics([status])  # diagnostic tools read only /diagnostics

    def _withdraw_if_stale(self) -> None:
        """While the torque or the inertia is stale: NO TARGET on target_attitude (once) and a
        STALE classification describing why."""
        assert self.state is not None
        stale = self._stale_inputs() if self.state.ready else []
        if not stale or self._stale_reported or not self.active:
            return
        self._stale_reported = True
        timeout = self._param("stale_timeout_s")
        message = f"inputs stale ({', '.join(stale)} older than stale_timeout_s = {timeout:g} s): target withdrawn"
        values = dict(self.last_advice.values()) if self.last_advice is not None else {}
        values.update({"status": "stale", "events": "target_withdrawn", "target_index": "",
                       "target_angle_deg": "", "stale_inputs": ",".join(stale)})
        self._withdraw(self.state.newest_stamp_ns, Level.STALE, message, values)
        self.get_logger().warn(message)

    def _publish_diagnostics(self, statuses: list[DiagnosticStatus]) -> None:
        arr = DiagnosticArray(status=statuses)
        arr.header.stamp = self.get_clock().now().to_msg()
        self._publish(self.pub_diagnostics, arr)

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
        if self.state is None:
            return
        if extra is None:
            self._withdraw_if_stale()
        level, message, values = health_values(self, self._clock_status())
        statuses = [self._status(level, "health", message, values), recording_status(self)]
        if extra is not None:
            statuses.append(extra)
        elif self._classification_status is not None:
            statuses.append(self._classification_status)  # aggregators expect it every second
        self._publish_diagnostics(statuses)
        if self.recorder is not None:
            try:
                self.recorder.flush_if_due()
            except RecorderError as err:
                self.get_logger().error(f"MCAP: {err}", throttle_duration_sec=10.0)
