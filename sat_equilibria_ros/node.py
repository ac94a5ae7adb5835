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
  transient-local, depth 1; stamp = newest input stamp used;
* out ``equilibria``         geometry_msgs/PoseArray — every equilibrium orientation;
* out ``classification``     diagnostic_msgs/DiagnosticStatus — count, stability, region;
* out ``/diagnostics``       diagnostic_msgs/DiagnosticArray — node health, 1 Hz, and each
  rejected input at once.

A message that cannot be used (non-finite, unphysical inertia, wrong frame, stamp older
than the last accepted on its topic) is rejected with a diagnostic on ``/diagnostics`` and
counted; the last good state is kept (and the latched classification keeps describing it).
No callback lets an exception escape.
"""

from __future__ import annotations

import json
import math
import sys
from collections import Counter
from pathlib import Path

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseArray, QuaternionStamped
from rcl_interfaces.msg import (FloatingPointRange, ParameterDescriptor, ParameterEvent, ParameterType,
                                SetParametersResult)
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from msg_adapters import INPUT_TYPES, InvalidMessage, advice_to_msgs, offer_message

from .engine import Advice, AdvisorEngine, AdvisorState, EngineConfig, InputError, engine_config
from .environment import MU_EARTH, CircularOrbit

NODE_NAME = "equilibrium_advisor"
#: MCAP metadata record holding the node's parameters (JSON values) at recorder start.
PARAMETERS_METADATA = "sat_equilibria_ros/parameters"
#: Recorded topic of the node's accepted parameter changes (rcl_interfaces/ParameterEvent).
PARAMETER_EVENTS_TOPIC = "/parameter_events"
#: A rejected input is reported on /diagnostics at once, at most this often per topic (the counts add up).
REJECTION_REPORT_PERIOD_NS = 100_000_000

#: Inputs: keep a few, reliable, volatile (a late joiner needs no old torque).
INPUT_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE,
                       history=HistoryPolicy.KEEP_LAST)
#: Outputs: the latest advice for late joiners.
LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL, history=HistoryPolicy.KEEP_LAST)
DIAGNOSTICS_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)


def _double(description: str, lo: float, hi: float, step: float = 0.0, read_only: bool = False) -> ParameterDescriptor:
    return ParameterDescriptor(type=ParameterType.PARAMETER_DOUBLE, description=description, read_only=read_only,
                               floating_point_range=[FloatingPointRange(from_value=lo, to_value=hi, step=step)])


#: name → (default, descriptor).  mcap.* are read-only: the recorder is opened at start-up.
PARAMETERS: dict[str, tuple[object, ParameterDescriptor]] = {
    "orbit.mean_motion": (0.0, _double("orbital rate ω0, rad/s; 0 = from orbit.altitude_m and orbit.mu", 0.0, 1.0)),
    "orbit.altitude_m": (500e3, _double("circular orbit altitude above the Earth's equatorial radius, m", 0.0, 1e9)),
    "orbit.mu": (MU_EARTH, _double("gravitational parameter of the central body, m^3/s^2", 1.0, 1e22)),
    "damping": (0.0, _double("scalar damping on the rate relative to the orbital frame, N·m·s", 0.0, 1e6)),
    "orbital_frame_id": ("orbital", ParameterDescriptor(type=ParameterType.PARAMETER_STRING,
                                                        description="frame of published attitudes (non-empty)")),
    "body_frame_id": ("base_link", ParameterDescriptor(type=ParameterType.PARAMETER_STRING,
                                                       description="frame required on torque and inertia inputs")),
    "orbit.type": ("circular", ParameterDescriptor(type=ParameterType.PARAMETER_STRING,
                                                   description="circular (about one body) | libration (seed 001)")),
    "libration.point": ("L1", ParameterDescriptor(type=ParameterType.PARAMETER_STRING,
                                                  description="libration point L1..L5 (orbit.type libration)")),
    "libration.mass_ratio": (0.012150584, _double("primaries' mass ratio μ = m2/(m1+m2)", 1e-12, 0.5)),
    "libration.mean_motion": (0.0, _double("primaries' orbital rate, rad/s; 0 = Earth–Moon", 0.0, 1.0)),
    "max_rate_hz": (10.0, _double("maximum re-solve rate, Hz", 0.01, 1000.0)),
    "stale_timeout_s": (5.0, _double("inputs older than this are reported stale, s", 0.0, 1e6)),
    "hysteresis_deg": (2.0, _double("switch target only if another is closer by more than this, deg", 0.0, 180.0)),
    "margin_period_s": (1.0, _double("recompute the target's torque margins at most this often while the target "
                                     "stays (0 = every update), s", 0.0, 3600.0)),
    "mcap.enabled": (False, ParameterDescriptor(type=ParameterType.PARAMETER_BOOL, read_only=True,
                                                description="record every input and output to MCAP")),
    "mcap.path": ("out/advisor", ParameterDescriptor(type=ParameterType.PARAMETER_STRING, read_only=True,
                                                     description="MCAP file prefix (directories are created)")),
    "mcap.flush_period_s": (1.0, _double("MCAP flush period, s", 0.01, 3600.0, read_only=True)),
    "mcap.max_file_mb": (64.0, _double("rotate MCAP files at this size, MB", 0.01, 1e6, read_only=True)),
}


class EquilibriumAdvisor(Node):
    """The advisory node; see the module docstring for topics and behaviour."""

    def __init__(self, **kwargs) -> None:
        super().__init__(NODE_NAME, **kwargs)
        for name, (default, descriptor) in PARAMETERS.items():
            self.declare_parameter(name, default, descriptor)
        self._check_parameters({n: self.get_parameter(n).value for n in PARAMETERS})
        self.engine = AdvisorEngine(self._engine_config())
        self.state = AdvisorState(self.engine, self.get_parameter("body_frame_id").value,
                                  self.get_parameter("orbital_frame_id").value)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.add_post_set_parameters_callback(self._record_parameter_change)
        self.rejected: Counter[str] = Counter()
        self.last_rejection = ""
        self._last_rejection_report: dict[str, int] = {}
        self.last_advice: Advice | None = None  # the last completed (classified) advice
        self._pending = False
        self._last_solve_ns: int | None = None

        self.recorder = self._open_recorder()
        self.pub_target = self._publisher(QuaternionStamped, "target_attitude", LATCHED_QOS)
        self.pub_equilibria = self._publisher(PoseArray, "equilibria", LATCHED_QOS)
        self.pub_classification = self._publisher(DiagnosticStatus, "classification", LATCHED_QOS)
        self.pub_diagnostics = self._publisher(DiagnosticArray, "/diagnostics", DIAGNOSTICS_QOS)
        for kind, msg_type in INPUT_TYPES.items():
            self._subscribe(msg_type, kind, self._input_handler(kind))
        self._unclassified: tuple[Advice, int] | None = None
        self._last_margin_ns: int | None = None  # when the target's margin was last computed
        self._classify_guard = self.create_guard_condition(self._publish_classification)
        self._rate_timer = self.create_timer(1.0 / self.get_parameter("max_rate_hz").value, self._on_rate_timer)
        self.create_timer(1.0, self._publish_health)

    # ----------------------------------------------------------------- parameters
    def _engine_config(self, overrides: dict | None = None) -> EngineConfig:
        p = {n: self.get_parameter(n).value for n in PARAMETERS}
        p.update(overrides or {})
        return engine_config(p)

    @staticmethod
    def _check_parameters(p: dict) -> None:
        """Raise ValueError with a reason when the combination is invalid."""
        for name in ("orbital_frame_id", "body_frame_id"):
            if not str(p[name]).strip():
                raise ValueError(f"{name} must not be empty")
        if p["orbit.type"] not in ("circular", "libration"):
            raise ValueError("orbit.type must be 'circular' or 'libration'")
        if p["libration.point"] not in ("L1", "L2", "L3", "L4", "L5"):
            raise ValueError("libration.point must be one of L1..L5")
        if p["orbit.mean_motion"] == 0.0:
            CircularOrbit.from_altitude(p["orbit.altitude_m"], mu=p["orbit.mu"])
        elif not (math.isfinite(p["orbit.mean_motion"]) and p["orbit.mean_motion"] > 0.0):
            raise ValueError("orbit.mean_motion must be positive (or 0 to use the altitude)")

    def _on_set_parameters(self, params) -> SetParametersResult:
        proposed = {n: self.get_parameter(n).value for n in PARAMETERS}
        for param in params:
            if param.name in PARAMETERS:
                proposed[param.name] = param.value
        try:
            self._check_parameters(proposed)
            config = self._engine_config(proposed)
        except (ValueError, TypeError) as err:
            return SetParametersResult(successful=False, reason=str(err))
        self.engine.reconfigure(config)
        if proposed["max_rate_hz"] != self.get_parameter("max_rate_hz").value:
            self.destroy_timer(self._rate_timer)
            self._rate_timer = self.create_timer(1.0 / proposed["max_rate_hz"], self._on_rate_timer)
        self._last_margin_ns = None  # new parameters: recompute the margins
        self.state.body_frame_id = proposed["body_frame_id"]
        self.state.orbital_frame_id = proposed["orbital_frame_id"]
        self._pending = self.state.ready
        return SetParametersResult(successful=True)

    def _parameters_metadata(self, changed: dict | None = None) -> dict[str, str]:
        values = {n: self.get_parameter(n).value for n in PARAMETERS}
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

    # ----------------------------------------------------------------- plumbing
    def _open_recorder(self):
        if not self.get_parameter("mcap.enabled").value:
            return None
        from .recorder import McapRecorder

        prefix = Path(self.get_parameter("mcap.path").value)
        prefix.parent.mkdir(parents=True, exist_ok=True)
        recorder = McapRecorder(prefix, flush_period_s=self.get_parameter("mcap.flush_period_s").value,
                                max_file_mb=self.get_parameter("mcap.max_file_mb").value)
        recorder.add_metadata(PARAMETERS_METADATA, self._parameters_metadata())
        recorder.add_topic(PARAMETER_EVENTS_TOPIC, ParameterEvent, DIAGNOSTICS_QOS)
        return recorder

    def _topic_name(self, topic: str) -> str:
        return self.resolve_topic_name(topic)

    def _publisher(self, msg_type, topic: str, qos: QoSProfile):
        pub = self.create_publisher(msg_type, topic, qos)
        if self.recorder is not None:
            self.recorder.add_topic(self._topic_name(topic), msg_type, qos)
        return pub

    def _subscribe(self, msg_type, topic: str, handler) -> None:
        name = self._topic_name(topic)
        if self.recorder is not None:
            self.recorder.add_topic(name, msg_type, INPUT_QOS)

        def callback(msg, _name=name, _handler=handler):
            self._record(_name, msg)
            try:
                _handler(msg)
            except (InvalidMessage, InputError, ValueError) as err:
                self._reject(_name, str(err))
            except Exception as err:  # noqa: BLE001 — the node never dies on a message
                self._reject(_name, f"internal error: {err!r}")
                self.get_logger().error(f"unexpected error on {_name}: {err!r}")

        self.create_subscription(msg_type, topic, callback, INPUT_QOS)

    def _record(self, topic: str, msg) -> None:
        if self.recorder is not None:
            try:
                self.recorder.write(topic, msg, self._now_ns())
            except Exception as err:  # noqa: BLE001 — logging must not take the node down
                self.get_logger().error(f"MCAP write failed on {topic}: {err!r}", throttle_duration_sec=10.0)

    def _publish(self, pub, msg) -> None:
        pub.publish(msg)
        self._record(pub.topic_name, msg)

    def _reject(self, topic: str, reason: str) -> None:
        self.rejected[topic] += 1
        self.last_rejection = f"{topic}: {reason}"
        self.get_logger().warn(f"rejected {self.last_rejection}", throttle_duration_sec=1.0)
        # reported at once on /diagnostics (ERROR); the latched classification keeps
        # describing the last good state, which is what a late joiner should see
        status = DiagnosticStatus(level=DiagnosticStatus.ERROR, name=f"{self.get_name()}: input",
                                  message=f"input rejected ({reason}); last good state kept",
                                  hardware_id=self.get_name(),
                                  values=[KeyValue(key="rejected_topic", value=topic),
                                          KeyValue(key="rejected_total", value=str(sum(self.rejected.values())))])
        now = self._now_ns()
        last = self._last_rejection_report.get(topic)
        if last is None or not 0 <= now - last < REJECTION_REPORT_PERIOD_NS:  # throttled per topic
            self._last_rejection_report[topic] = now
            self._publish_health(extra=status)

    # ----------------------------------------------------------------- inputs
    def _input_handler(self, kind: str):
        def handler(msg) -> None:
            if offer_message(self.state, kind, msg, self._now_ns()):
                self._pending = True
                self._maybe_solve()
        return handler

    def _now_ns(self) -> int:
        return self.get_clock().now().nanoseconds

    def _on_rate_timer(self) -> None:
        try:
            self._maybe_solve()
        except Exception as err:  # noqa: BLE001 — the node never dies in a callback
            self.get_logger().error(f"rate timer failed: {err!r}", throttle_duration_sec=10.0)

    def _maybe_solve(self) -> None:
        if not self._pending:
            return
        now = self._now_ns()
        period_ns = 1e9 / self.get_parameter("max_rate_hz").value
        if self._last_solve_ns is not None and 0 <= now - self._last_solve_ns < period_ns:
            return  # the rate timer picks it up
        self._pending = False
        self._last_solve_ns = now
        try:
            advice = self.state.advise()
        except Exception as err:  # noqa: BLE001
            self.get_logger().error(f"solve failed: {err!r}")
            self.rejected["solve"] += 1
            return
        self._publish_advice(advice)  # last_advice is set once the classification completes it

    # ----------------------------------------------------------------- outputs
    def _publish_advice(self, advice: Advice) -> None:
        """Equilibria and target now; the classification, which carries the target's torque
        margins (a few ms), from the next executor turn (guard condition), so that the
        target's latency does not include them."""
        frame = self.get_parameter("orbital_frame_id").value
        poses, target, _ = advice_to_msgs(advice, self.state.newest_stamp_ns, frame, self.get_name())
        self._publish(self.pub_equilibria, poses)
        if target is not None:
            self._publish(self.pub_target, target)
        self._unclassified = (advice, self.state.newest_stamp_ns)
        self._classify_guard.trigger()

    def _publish_classification(self) -> None:
        try:
            self._publish_classification_unguarded()
        except Exception as err:  # noqa: BLE001 — the node never dies in a callback
            self.get_logger().error(f"classification failed: {err!r}", throttle_duration_sec=10.0)

    def _publish_classification_unguarded(self) -> None:
        if self._unclassified is None:
            return
        advice, stamp = self._unclassified
        self._unclassified = None
        now = self._now_ns()
        age = None if self._last_margin_ns is None else now - self._last_margin_ns
        reuse = age is not None and 0 <= age < self.get_parameter("margin_period_s").value * 1e9
        try:
            advice = self.engine.complete(advice, reuse_margin=reuse)
        except Exception as err:  # noqa: BLE001 — never lose the classification
            self.get_logger().error(f"completing the advice failed: {err!r}", throttle_duration_sec=10.0)
            advice = self.engine.complete(advice, margin=False)
        if advice.margin is not None and not reuse:
            self._last_margin_ns = now
        self.last_advice = advice
        status = advice_to_msgs(advice, stamp, self.get_parameter("orbital_frame_id").value, self.get_name())[2]
        self._publish(self.pub_classification, status)

    def _publish_health(self, extra: DiagnosticStatus | None = None) -> None:
        try:
            self._publish_health_unguarded(extra)
        except Exception as err:  # noqa: BLE001 — a timer must not take the node down (e.g. ENOSPC)
            self.get_logger().error(f"health/flush failed: {err!r}", throttle_duration_sec=10.0)

    def _publish_health_unguarded(self, extra: DiagnosticStatus | None) -> None:
        now = self._now_ns()
        timeout = self.get_parameter("stale_timeout_s").value
        values, stale = [], []
        st = self.state
        for name, slot in (("disturbance_torque", st.torque), ("inertia", st.inertia), ("attitude", st.attitude),
                           ("rotor_momentum", st.rotor)):
            age = None if slot.received_ns is None else (now - slot.received_ns) / 1e9
            values.append(KeyValue(key=f"{name}_age_s", value="never" if age is None else f"{age:.3f}"))
            if name in ("disturbance_torque", "inertia") and (age is None or age > timeout):
                stale.append(name)
        values += [KeyValue(key=f"rejected:{t}", value=str(n)) for t, n in sorted(self.rejected.items())]
        values.append(KeyValue(key="rejected_total", value=str(sum(self.rejected.values()))))
        values.append(KeyValue(key="last_rejection", value=self.last_rejection))
        if self.last_advice is not None:
            values.append(KeyValue(key="solve_time_us", value=f"{self.last_advice.solve_time_us:.1f}"))
        level = DiagnosticStatus.WARN if stale else DiagnosticStatus.OK
        message = f"stale or missing: {', '.join(stale)}" if stale else "inputs fresh"
        arr = DiagnosticArray(status=[DiagnosticStatus(level=level, name=f"{self.get_name()}: health",
                                                       message=message, hardware_id=self.get_name(), values=values)]
                              + ([extra] if extra is not None else []))
        arr.header.stamp = self.get_clock().now().to_msg()
        self._publish(self.pub_diagnostics, arr)
        if self.recorder is not None:
            self.recorder.flush_if_due()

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
            except Exception as err:  # noqa: BLE001 — still destroy the node and shut down
                print(f"equilibrium_advisor: closing the MCAP log failed: {err!r}", file=sys.stderr)
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
