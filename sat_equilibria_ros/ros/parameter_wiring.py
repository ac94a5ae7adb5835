# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The advisor's parameters and its log, as the plain and the managed node share them.

A mixin of ``wiring.AdvisorWiring``: ROS descriptors from ``advisor.parameters.PARAMETERS``,
validation before a set and application after it, accepted changes recorded as
ParameterEvents, and the MCAP recorder opened (or its failure reported and retried).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    ParameterEvent,
    ParameterType,
    SetParametersResult,
)

from ._mixin import NodeMixin
from .qos import DIAGNOSTICS_QOS
from ..advisor.events import ParametersChanged
from ..advisor.loop import AdvisorLoop
from ..advisor.parameters import (
    CLOCK_JUMPS_METADATA,
    CLOCK_JUMPS_TOPIC,
    DECIDED_AT_PUBLISH,
    PARAMETER_EVENTS_TOPIC,
    PARAMETERS,
    PARAMETERS_METADATA,
    ParameterSpec,
)
from ..errors import RecorderError

#: Under the ROS home: where an empty ``mcap.path`` records
#: (``<ROS home>/sat_equilibria_ros/advisor``).
LOG_SUBDIRECTORY = 'sat_equilibria_ros'


def ros_home() -> Path:
    """Return ``$ROS_HOME``, default ``~/.ros`` (as rcl and ros2cli resolve it)."""
    return Path(os.environ.get('ROS_HOME') or '~/.ros').expanduser()


def default_log_path(namespace: str) -> Path:
    """
    Where an empty ``mcap.path`` records.

    ``<ROS home>/sat_equilibria_ros/advisor``, or ``…/sat1_advisor`` under the namespace /sat1 (the
    launch file's ``log_dir`` naming).
    """
    ns = namespace.strip('/').replace('/', '_')
    return ros_home() / LOG_SUBDIRECTORY / (f'{ns}_advisor' if ns else 'advisor')


def descriptor(spec: ParameterSpec) -> ParameterDescriptor:
    """
    Return the ROS descriptor of one entry of ``advisor.parameters.PARAMETERS``.

    It carries the type, range and text.
    """
    kind = {
        bool: ParameterType.PARAMETER_BOOL,
        float: ParameterType.PARAMETER_DOUBLE,
        int: ParameterType.PARAMETER_INTEGER,
        str: ParameterType.PARAMETER_STRING,
    }[type(spec.default)]
    d = ParameterDescriptor(type=kind, description=spec.description, read_only=spec.read_only)
    if spec.bounds is not None and kind == ParameterType.PARAMETER_INTEGER:
        d.integer_range = [
            IntegerRange(from_value=int(spec.bounds[0]), to_value=int(spec.bounds[1]), step=1)
        ]
    elif spec.bounds is not None:
        d.floating_point_range = [
            FloatingPointRange(from_value=spec.bounds[0], to_value=spec.bounds[1], step=0.0)
        ]
    return d


class ParameterWiring(NodeMixin):
    """Parameters and recording of ``AdvisorWiring`` (uses its state, engine and timers)."""

    # ----------------------------------------------------------------- parameters
    def _param(self, name: str):
        return self.get_parameter(name).value

    def _params(self) -> dict:
        return {n: self._param(n) for n in PARAMETERS}

    def _coerce_integer_overrides(self) -> None:
        """
        Take an integer given for a double parameter as that double, before it is declared.

        For example ``damping: 0`` in a YAML file, ``-p damping:=0``; rclpy would refuse the
        type.
        """
        overrides = getattr(self, '_parameter_overrides', None)
        if not isinstance(overrides, dict):
            return
        from rclpy.parameter import Parameter

        for name, spec in PARAMETERS.items():
            given = overrides.get(name)
            if (
                type(spec.default) is float
                and given is not None
                and given.type_ == Parameter.Type.INTEGER
            ):
                overrides[name] = Parameter(name, Parameter.Type.DOUBLE, float(given.value))

    def log_path(self) -> Path:
        """
        Return the bag directory asked for.

        ``mcap.path``, or under the ROS home when it is empty (``default_log_path``); the recorder
        picks ``<path>_<UTC stamp>`` if it is taken.
        """
        path = str(self._param('mcap.path')).strip()
        return Path(path).expanduser() if path else default_log_path(self.get_namespace())

    def _on_set_parameters(self, params) -> SetParametersResult:
        """Validate only: a set that fails ``check_parameters`` is refused, the old values stay."""
        proposed = self._params()
        for param in params:
            if param.name in PARAMETERS:
                proposed[param.name] = param.value
        try:
            AdvisorLoop.check(proposed)
        except (ValueError, TypeError) as err:
            return SetParametersResult(successful=False, reason=str(err))
        return SetParametersResult(successful=True)

    def _after_parameters_set(self, params) -> None:
        """
        Apply accepted values.

        recorded, then handed to the loop (``ParametersChanged``: the engine's configuration, the
        frames, a re-decision at once); the rate timer follows ``max_rate_hz``. A replay of the log
        does the same at the recorded change.
        """
        try:
            ours = {
                p.name: p.value for p in params if p.name in PARAMETERS
            }  # not use_sim_time and the like
            if not ours:
                return
            now = self._now_ns()  # one reading: the recorded change's time is the loop's
            self._record_parameter_change(params, now)
            if self.loop is None:
                return  # (a managed node not configured yet)
            if 'max_rate_hz' in ours:
                self._entities.remove(self._rate_timer)
                self.destroy_timer(self._rate_timer)
                self._rate_timer = self._make_rate_timer()
            self._run(ParametersChanged(ours, now))
        except Exception as err:  # a callback must not take the node down
            self.get_logger().error(f'applying parameters failed: {err!r}')

    def _parameters_metadata(self, changed: dict | None = None) -> dict[str, str]:
        values = self._params()
        values.update(changed or {})
        meta = {n: json.dumps(v) for n, v in values.items()}
        meta['__node'] = json.dumps(self.full_name)
        # a managed node starts inactive: its replay must too (review/replay.py)
        meta['__managed'] = json.dumps(hasattr(self, 'trigger_activate'))
        # the decisions' MCAP publish time is the loop's clock reading when it decided (not the
        # send time): the replay trusts it only in a log that says so
        meta[DECIDED_AT_PUBLISH] = json.dumps(True)
        # where its clock jumps are recorded (``wiring._on_clock_jump``), as resolved here
        meta[CLOCK_JUMPS_METADATA] = json.dumps(self.resolve_topic_name(CLOCK_JUMPS_TOPIC))
        return meta

    def _record_parameter_change(self, params, now_ns: int) -> None:
        """
        Record accepted changes in the log (ParameterEvent on /parameter_events).

        That way a replay re-solves every input with the parameters in force at that moment.
        """
        ours = [p for p in params if p.name in PARAMETERS]
        if self.recorder is None or not ours:
            return
        event = ParameterEvent(
            node=self.full_name, changed_parameters=[p.to_parameter_msg() for p in ours]
        )
        event.stamp = self.get_clock().now().to_msg()
        self._record(PARAMETER_EVENTS_TOPIC, event, now_ns)
        # files opened by later rotations start from the parameters in force then
        self.recorder.set_metadata_for_rotation(
            PARAMETERS_METADATA, self._parameters_metadata({p.name: p.value for p in ours})
        )

    # ----------------------------------------------------------------- recording
    def _open_recorder(self):
        """
        Open the MCAP recorder and return it, or None.

        None when disabled, or when it cannot start: then ``recording_error`` says why,
        /diagnostics carries it as an ERROR, and the node advises all the same.
        """
        if not self._param('mcap.enabled'):
            return None
        from ..logs.recorder import McapRecorder

        try:
            recorder = McapRecorder(
                self.log_path(),
                flush_period_s=self._param('mcap.flush_period_s'),
                max_file_mb=self._param('mcap.max_file_mb'),
            )
            recorder.add_metadata(PARAMETERS_METADATA, self._parameters_metadata())
            recorder.add_topic(PARAMETER_EVENTS_TOPIC, ParameterEvent, DIAGNOSTICS_QOS)
        except (RecorderError, OSError, ValueError) as err:
            cause = err.__cause__ if isinstance(err.__cause__, OSError) else err
            self._recorder_retry = (
                isinstance(cause, OSError) and cause.errno in McapRecorder.RETRYABLE
            )
            then = (
                'retrying every second'
                if self._recorder_retry
                else 'it will not retry (fix mcap.path and restart)'
            )
            self.recording_error = f'recording off: {err}; {then}'
            self.get_logger().error(self.recording_error, throttle_duration_sec=30.0)
            return None
        self._recorder_retry = False
        if recorder.directory != recorder.requested:
            self.get_logger().warn(
                f'{recorder.requested} exists: recording to the new bag {recorder.directory}'
            )
        return recorder

    def retry_recorder(self) -> bool:
        """
        Once a second while the log could not be opened for a cause that may pass (a full disk).

        Try again, and register every topic; True when recording now.
        """
        if self.recorder is not None or not self._recorder_retry:
            return False
        recorder = self._open_recorder()
        if recorder is None:
            return False
        for topic, msg_type, qos in self._recorded_topics:
            recorder.add_topic(topic, msg_type, qos)
        self.recorder, self.recording_error = recorder, ''
        for topic in self._offers:
            self._push_offers(topic)
        self.get_logger().warn(f'MCAP recording started late, in {recorder.directory}')
        return True

    def _record(
        self,
        topic: str,
        msg,
        log_time_ns: int | None = None,
        publish_time_ns: int | None = None,
    ) -> None:
        if self.recorder is None:
            return
        try:
            self.recorder.write(
                topic,
                msg,
                self._now_ns() if log_time_ns is None else log_time_ns,
                publish_time_ns,
            )
        except RecorderError as err:
            self.get_logger().error(f'MCAP: {err}', throttle_duration_sec=10.0)
        except Exception as err:
            self.get_logger().error(
                f'MCAP write failed on {topic}: {err!r}', throttle_duration_sec=10.0
            )
