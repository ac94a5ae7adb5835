# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
What the plain and the managed (lifecycle) advisor share.

Rclpy wiring around the one decision loop ``advisor.loop.AdvisorLoop`` (topics and behaviour in
``ros/node.py``).

subscribe → ``msg_adapters`` → loop → publish the decisions.  No decision is made here:

* inputs arrive raw (serialized); each is recorded as received and kept as the newest of its
  topic; once per executor turn the newest of each topic is converted and handed to the loop
  (the ones it replaced are counted as *superseded* — every one of them is still in the log);
* the loop's decisions are converted and published (``_publish_outputs``); a deferred solve
  gets a one-shot ``Tick`` one rate period later on the steady clock, the follow-up of a
  decision a ``Continue`` per executor turn (guard condition), the /diagnostics timer a
  ``Tick`` every second (``publishing.py``: every status, in every lifecycle state);
* parameter events become ``ParametersChanged`` (``parameter_wiring.py``), clock jumps
  ``ClockJump``, the lifecycle ``Lifecycle``, exit ``Shutdown``.
"""

from __future__ import annotations

from collections import Counter

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseArray, QuaternionStamped
from msg_adapters import INPUT_TYPES
from rclpy.clock import Clock, ClockType, JumpHandle, JumpThreshold
from rclpy.duration import Duration
from rclpy.qos import QoSProfile
from rclpy.subscription import Subscription
from rosgraph_msgs.msg import Clock as ClockMessage
from std_msgs.msg import Float64MultiArray
from visualization_msgs.msg import MarkerArray

from .inputs import Inputs
from .loop_views import LoopViews
from .parameter_wiring import descriptor, ParameterWiring
from .publishing import Publishing
from .qos import DIAGNOSTICS_QOS, fresh, LATCHED_QOS, overridable
from ..advisor.events import ClockJump, event_time_ns, Shutdown, Tick
from ..advisor.loop import AdvisorLoop
from ..advisor.parameters import CLOCK_JUMPS_TOPIC, PARAMETERS
from ..errors import RecorderError
from ..logs.cdr import serialize

__all__ = ['AdvisorWiring', 'descriptor']


class AdvisorWiring(Inputs, Publishing, ParameterWiring, LoopViews):
    """The advisor's callbacks and outputs; mixed into a Node or a LifecycleNode."""

    # -------------------------------------------------------------- set-up and tear-down
    def _declare(self) -> None:
        self._coerce_integer_overrides()
        for name, spec in PARAMETERS.items():
            self.declare_parameter(name, spec.default, descriptor(spec))
        self.loop: AdvisorLoop | None = None
        self.recorder = None
        self.recording_error = ''  # why recording is off ("" when on or disabled)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._entities: list = []  # publishers, subscriptions, timers, guards made by _build
        self._active = False
        # /diagnostics in every lifecycle state (publishing.py); before the parameter check,
        # which would refuse its QoS parameters when the advisor's values are not usable
        self._init_diagnostics()
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.add_post_set_parameters_callback(self._after_parameters_set)

    def _build(self, active: bool = True) -> None:
        """
        Build the loop, recorder, publishers, subscriptions and timers.

        Raises ``InputError`` for parameters that are not usable.
        """
        self.loop = AdvisorLoop(self._params(), active=active, node_name=self.full_name)
        self.lost: Counter[str] = Counter()  # inputs that never reached the node, per topic
        self._sequence: dict[str, int] = {}  # last publication sequence number per input topic
        self._inbox: dict[
            str, tuple[str, list[bytes]]
        ] = {}  # topic → (kind, raw messages since the last turn)
        self._started_steady_ns = self._steady.now().nanoseconds
        self._no_clock_warned = False
        self.recording_error = ''
        self._recorder_retry = False
        self._recorded_topics: list[
            tuple
        ] = []  # (topic, type, QoS) of every publisher and subscription
        self.recorder = self._open_recorder()
        self.pub_target = self._publisher(QuaternionStamped, 'target_attitude', LATCHED_QOS)
        self.pub_equilibria = self._publisher(PoseArray, 'equilibria', LATCHED_QOS)
        self.pub_classification = self._publisher(DiagnosticStatus, 'classification', LATCHED_QOS)
        self.pub_markers = self._publisher(MarkerArray, 'equilibria_markers', LATCHED_QOS)
        self.pub_values = self._publisher(Float64MultiArray, 'advice_values', LATCHED_QOS)
        self._register_topic(
            self.pub_diagnostics.topic_name, DiagnosticArray, self.pub_diagnostics.qos_profile
        )
        # recorded only (nothing is published on it): the clock reading of each jump back
        self._clock_jumps_topic = self.resolve_topic_name(CLOCK_JUMPS_TOPIC)
        self._register_topic(self._clock_jumps_topic, ClockMessage, DIAGNOSTICS_QOS)
        self._input_subscriptions: dict[str, Subscription] = {}
        self._offers: dict[
            str, dict[bytes, QoSProfile]
        ] = {}  # input topic → publisher gid → its QoS
        for kind, msg_type in INPUT_TYPES.items():
            self._subscribe(msg_type, kind)
        self._warn_unmatched_qos_overrides()
        self._work_guard = self.create_guard_condition(self._on_work)
        self._rate_timer = self._make_rate_timer()
        self._entities.append(self._work_guard)
        self._jump_handler: JumpHandle | None = self.get_clock().create_jump_callback(
            JumpThreshold(
                min_forward=None, min_backward=Duration(nanoseconds=-1), on_clock_change=True
            ),
            post_callback=self._on_clock_jump,
        )

    def _make_rate_timer(self):
        """
        Make the one-shot timer of a solve deferred by max_rate_hz, on the steady clock.

        It is armed only while a solve is deferred (idle otherwise); on the steady clock
        because a paused /clock must not hold a deferred solve.
        """
        timer = self.create_timer(
            1.0 / self._param('max_rate_hz'),
            self._on_rate_timer,
            clock=self._steady,
            autostart=False,
        )
        self._entities.append(timer)
        return timer

    def _teardown(self) -> None:
        """Destroy what ``_build`` made and finish the log (idempotent)."""
        for entity in reversed(self._entities):
            try:
                self._destroy(entity)
            except Exception as err:
                self.get_logger().error(f'destroying {entity!r} failed: {err!r}')
        self._entities = []
        handler = getattr(self, '_jump_handler', None)
        if handler is not None:
            handler.unregister()
            self._jump_handler = None
        if self.recorder is not None:
            self._last_bag = str(self.recorder.directory)  # (said on /diagnostics after the close)
        self.close()
        self.recorder = None
        self.loop = None

    def _destroy(self, entity) -> None:
        kind = type(entity).__name__
        if kind == 'GuardCondition':
            self.destroy_guard_condition(entity)
        elif kind == 'Timer':
            self.destroy_timer(entity)
        elif kind == 'Subscription':
            self.destroy_subscription(entity)
        elif kind == 'LifecyclePublisher':
            self.destroy_lifecycle_publisher(entity)
        else:
            self.destroy_publisher(entity)

    def close(self) -> None:
        """Finish the MCAP log; idempotent."""
        if self.recorder is not None:
            self.recorder.close()

    def _now_ns(self) -> int:
        return self.get_clock().now().nanoseconds

    # ----------------------------------------------------------------- plumbing
    def _make_publisher(self, msg_type, topic: str, qos: QoSProfile):
        return self.create_publisher(msg_type, topic, qos, qos_overriding_options=overridable())

    def _publisher(self, msg_type, topic: str, qos: QoSProfile):
        pub = self._make_publisher(msg_type, topic, fresh(qos))
        self._entities.append(pub)
        self._register_topic(pub.topic_name, msg_type, pub.qos_profile)
        return pub

    def _register_topic(self, name: str, msg_type, qos) -> None:
        """
        ``qos``: the publisher's (after the overrides).

        None for an input — its publishers' offers (``inputs.py``).
        """
        self._recorded_topics.append((name, msg_type, qos))
        if self.recorder is not None:
            try:
                self.recorder.add_topic(name, msg_type, qos)
                if qos is None:
                    self._push_offers(name)
            except RecorderError as err:
                self.get_logger().error(f'MCAP: {err}')

    def _warn_unmatched_qos_overrides(self) -> None:
        """
        Warn once of a ``qos_overrides.…`` given for a topic this node does not have.

        rclpy ignores it silently; topic names are resolved.
        """
        for name in getattr(self, '_parameter_overrides', {}):
            if name.startswith('qos_overrides.') and not self.has_parameter(name):
                self.get_logger().warn(
                    f'{name} matches no publisher or subscription of this node (topic names '
                    f'are resolved: under a namespace the key names /<namespace>/<topic>)'
                )

    def _publish(self, pub, msg, decided_ns: int | None = None) -> None:
        """
        Publish ``msg`` and record the same bytes (serialized once).

        A disabled lifecycle publisher publishes nothing, and nothing is recorded.
        ``decided_ns``: the loop's clock reading of the event that made ``msg`` — recorded as
        its publish time (the log time is when it was written, after the solve); the replay
        hands the loop that reading, not the log time (``review/replay.py``).
        """
        if not getattr(pub, 'is_activated', True):
            return
        data = serialize(msg)
        pub.publish(data)
        self._record(pub.topic_name, data, publish_time_ns=decided_ns)

    # ----------------------------------------------------------------- driving the loop
    def _run(self, event) -> None:
        """Hand one event to the loop and publish what it decides; never raises."""
        if self.loop is None:
            return
        try:
            outputs = self.loop.handle(event)
        except Exception as err:  # a callback must not take the node down
            self.get_logger().error(
                f'the advisor loop failed on {type(event).__name__}: {err!r}',
                throttle_duration_sec=10.0,
            )
            return
        self._publish_outputs(outputs, event_time_ns(event))
        if self.loop.wants_tick and self._rate_timer.is_canceled():
            self._rate_timer.reset()  # the deferred solve: a tick one period from now
        if self.loop.wants_continue:
            self._work_guard.trigger()

    def _on_rate_timer(self) -> None:
        self._rate_timer.cancel()  # one shot
        self._run(Tick(self._now_ns()))

    def _on_clock_jump(self, jump) -> None:
        """
        Re-base the loop on a ROS clock that went back or changed kind (ages, rate limit).

        The reading it re-bases on is recorded first (``CLOCK_JUMPS_TOPIC``, a
        rosgraph_msgs/Clock at that log time): the replay re-bases on the same reading, not on
        the log time of the next message.
        """
        if self.loop is None:
            return
        now = self._now_ns()
        self.get_logger().warn(
            f'the ROS clock jumped back to {now / 1e9:.3f} s: arrival times re-based'
        )
        if now >= 0:  # (ROS time is: a reading before 1970 could not be recorded)
            reading = ClockMessage()
            reading.clock.sec, reading.clock.nanosec = divmod(now, 1_000_000_000)
            self._record(self._clock_jumps_topic, reading, log_time_ns=now, publish_time_ns=now)
        self._run(ClockJump(now))

    def withdraw_before_exit(self, reason: str = 'advisor shutting down: no target') -> None:
        """
        NO TARGET before the node goes (shutdown, SIGINT/SIGTERM).

        A controller that holds the last target must not keep steering to it. Waits up to a second
        for the reliable subscribers' acknowledgement.
        """
        if self.loop is None:
            return
        try:
            self._run(Shutdown(self._now_ns(), reason))
            self.pub_target.wait_for_all_acked(Duration(seconds=1))
        except Exception as err:
            self.get_logger().error(f'withdrawing the target at exit failed: {err!r}')
