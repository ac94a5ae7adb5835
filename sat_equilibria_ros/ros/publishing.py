"""The advisor's outputs, as the wiring publishes them (a mixin of ``wiring.AdvisorWiring``):
the loop's decisions converted by ``msg_adapters.decisions`` and published (and recorded),
rejections and solver failures as statuses on /diagnostics, and the 1 Hz health (the loop's
``health`` plus the recording status and the latest classification)."""

from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from msg_adapters.decisions import decision_messages

from ..advisor.events import ClassificationUpdate, Decision, Rejection, SolverFailure, Tick
from ..errors import RecorderError
from .diagnostics import recording_status

#: With use_sim_time and no /clock for this long, the node says so on /rosout and /diagnostics.
NO_CLOCK_WARN_S = 3.0


class Publishing:
    """Outputs of ``AdvisorWiring`` (uses its loop, publishers and recorder)."""

    # ----------------------------------------------------------------- outputs
    def _publish_outputs(self, outputs: list) -> None:
        frame = self._param("orbital_frame_id")
        pubs = {"equilibria": self.pub_equilibria, "target_attitude": self.pub_target,
                "classification": self.pub_classification, "equilibria_markers": self.pub_markers,
                "advice_values": self.pub_values}
        for out in outputs:
            if isinstance(out, Decision | ClassificationUpdate):
                if isinstance(out, Decision) and out.why == "stale":
                    self.get_logger().warn(out.message)
                for leaf, msg in decision_messages(out, frame, self.full_name, self.hardware_id):
                    self._publish(pubs[leaf], msg)
                    if leaf == "classification":
                        self._classification_status = msg
                        self._publish_diagnostics([msg])  # diagnostic tools read only /diagnostics
            elif isinstance(out, Rejection):
                self.get_logger().warn(f"rejected {out.topic}: {out.reason}", throttle_duration_sec=1.0)
                if out.report:  # at once on /diagnostics; the latched classification keeps the last good state
                    self._publish_health(extra=self._error_status(
                        "input", f"input rejected ({out.reason}); last good state kept",
                        rejected_topic=out.topic, rejected_total=str(out.total)))
            elif isinstance(out, SolverFailure):
                self.get_logger().error(f"{out.message}; dropped from the inputs in force: "
                                        f"{', '.join(out.dropped) or 'none'}")
                self._publish_health(extra=self._error_status("solver", out.message,
                                                              dropped_inputs=",".join(out.dropped)))

    def _status(self, level: int, what: str, message: str, values: list[KeyValue] | None = None) -> DiagnosticStatus:
        return DiagnosticStatus(level=bytes([level]), name=f"{self.full_name}: {what}", message=message,
                                hardware_id=self.hardware_id, values=values or [])

    def _error_status(self, what: str, message: str, **values: str) -> DiagnosticStatus:
        return self._status(2, what, message, [KeyValue(key=k, value=v) for k, v in values.items()])

    def _publish_diagnostics(self, statuses: list[DiagnosticStatus]) -> None:
        arr = DiagnosticArray(status=statuses)
        arr.header.stamp = self.get_clock().now().to_msg()
        self._publish(self.pub_diagnostics, arr)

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

    def _publish_health(self, extra: DiagnosticStatus | None = None) -> None:
        try:
            self._publish_health_unguarded(extra)
        except Exception as err:
            self.get_logger().error(f"health/flush failed: {err!r}", throttle_duration_sec=10.0)

    def _publish_health_unguarded(self, extra: DiagnosticStatus | None) -> None:
        if self.loop is None:
            return
        if extra is None:
            self._run(Tick(self._now_ns()))  # staleness (and a deferred solve) on the clock in force
        level, message, values = self.loop.health(self._now_ns(), dict(self.lost), self._clock_status())
        health = self._status(level, "health", message, [KeyValue(key=k, value=v) for k, v in values.items()])
        statuses = [health, recording_status(self)]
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
