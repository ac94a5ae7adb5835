# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The ROS 2 node ``basilisk_plant``.

The spacecraft of the ground-simulation graph, flown in Basilisk.

    ros2 run sat_equilibria_ros basilisk_plant --ros-args --params-file config/basilisk_plant.yaml
    (under a namespace: -r __ns:=/sat1, next to an advisor in the same namespace)

Runs ``sim.basilisk_scenario`` on simulated time and publishes, every ``output_period_s``
simulated seconds: ``/clock``; ``attitude`` (QuaternionStamped, frame ``orbital_frame_id``:
Hamilton x y z w of R = C_{O←B}, orbital X along-track, Y orbit normal, Z radial, w ≥ 0);
``disturbance_torque`` (Vector3Stamped, body axes, N·m: the truth + ``torque_bias_nm`` +
N(0, ``torque_noise_nm``²) per axis, as an estimator would deliver it); every
``inertia_period_s``: ``inertia`` (InertiaStamped, kg·m²: the truth + ``inertia_error``).
Subscribes to ``target_attitude``: a target more than ``slew.retarget_deg`` from the last
slew's starts a slew (attTrackingError + mrpFeedback), which switches itself off on arrival
and leaves the spacecraft passive with its damper; NO TARGET (the all-zero quaternion) never
starts one.  ``lockstep``: after each output wait (≤ ``lockstep_timeout_s`` wall seconds)
for the advisor's classification of it, so that the run is deterministic.
"""

from __future__ import annotations

import math
import time

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import InertiaStamped, QuaternionStamped, Vector3Stamped
from msg_adapters import (
    inertia_to_msg,
    InvalidMessage,
    ns_to_stamp,
    quaternion_to_msg,
    target_from_msg,
    vector_to_msg,
)
import numpy as np
from rclpy.clock import Clock as RclClock
from rclpy.clock import ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from scipy.spatial.transform import Rotation

from .basilisk_plant_parameters import descriptor, PARAMETERS
from .demo_summary import LEVEL_NAMES
from .qos import CLOCK_QOS, LATCHED_QOS, PUBLISHER_QOS
from ..core.attitude import (
    dcm_from_quaternion_xyzw,
    EULER_SEQUENCE,
    quaternions_xyzw,
    rotation_angle,
)
from ..core.model import Spacecraft
from ..sim import require_basilisk

NAME = 'basilisk_plant'


class BasiliskPlant(Node):
    """The plant node.  ``drive=False``: no timer; the owner calls ``advance()`` (the demo)."""

    def __init__(self, drive: bool = True, **kw) -> None:
        super().__init__(NAME, **kw)
        self.basilisk_version = require_basilisk()
        from ..sim.basilisk_scenario import (
            BasiliskScenario,
            PlantConfig,
            ramp,
        )  # Basilisk only now

        for name, (default, text, bounds) in PARAMETERS.items():
            self.declare_parameter(
                name, default, descriptor(text, bounds if isinstance(default, float) else None)
            )
        p = {name: self.get_parameter(name).value for name in PARAMETERS}
        self.p = p
        J = Spacecraft.from_tensor(*p['inertia_tensor']).inertia
        self.inertia = J
        R0 = Rotation.from_euler(
            EULER_SEQUENCE, p['initial_pitch_yaw_roll_deg'], degrees=True
        ).as_matrix()
        cfg = PlantConfig(
            inertia=J,
            altitude_m=p['orbit.altitude_m'],
            mu=p['orbit.mu'],
            body_radius_m=p['orbit.body_radius_m'],
            inclination_rad=math.radians(p['orbit.inclination_deg']),
            damping=p['damping'],
            step_s=p['step_s'],
            initial_dcm=R0,
            slew_natural_frequency_rad_s=p['slew.natural_frequency_rad_s'],
            slew_damping_ratio=p['slew.damping_ratio'],
            off_angle_rad=math.radians(p['slew.off_angle_deg']),
            off_rate_rad_s=p['slew.off_rate_rad_s'],
            settle_s=p['slew.settle_s'],
        )
        cfg.torque = ramp(p['torque_nm'], p['torque_end_nm'], p['ramp_orbits'] * cfg.period_s)
        self.period_s = cfg.period_s
        self.scenario = BasiliskScenario(cfg)
        self.rng = np.random.default_rng(int(p['noise_seed']))
        self.dt = float(p['output_period_s'])
        self.body, self.orbital = p['body_frame_id'], p['orbital_frame_id']

        self.pub_clock = self.create_publisher(Clock, '/clock', CLOCK_QOS)
        self.pub_attitude = self.create_publisher(QuaternionStamped, 'attitude', PUBLISHER_QOS)
        self.pub_torque = self.create_publisher(
            Vector3Stamped, 'disturbance_torque', PUBLISHER_QOS
        )
        self.pub_inertia = self.create_publisher(InertiaStamped, 'inertia', PUBLISHER_QOS)
        self.create_subscription(
            QuaternionStamped, 'target_attitude', self._on_target, LATCHED_QOS
        )
        self.create_subscription(
            DiagnosticStatus, 'classification', self._on_classification, LATCHED_QOS
        )

        self.target: np.ndarray | None = None  # the advised target now (None: none, or NO TARGET)
        self.target_stamp_ns = -1
        self.slew_target: np.ndarray | None = None
        self.slews = 0
        self.classified_stamp_ns = -1
        self.classifications: list[dict] = []
        self.hold_max_rad = 0.0  # max |attitude − target| since the controller went off
        self.sim_wall_s = 0.0  # wall time spent inside Basilisk
        self.last_output_ns = -1
        self._next_inertia_s = 0.0
        self._published_wall = 0.0
        self.get_logger().info(
            f'Basilisk {self.basilisk_version}: orbit period {self.period_s:.1f} s, '
            f'step {cfg.step_s:g} s, outputs every {self.dt:g} s'
        )
        self.publish_outputs()
        if drive:
            rtf = float(p['real_time_factor'])
            self.create_timer(
                self.dt / rtf if rtf > 0 else 0.001,
                self._tick,
                clock=RclClock(clock_type=ClockType.STEADY_TIME),
            )

    # ------------------------------------------------------------------ time
    @property
    def t(self) -> float:
        return self.scenario.t

    def advance(self) -> None:
        """Fly ``output_period_s`` of simulated time, then publish the outputs at the new time."""
        t0 = time.perf_counter()
        self.scenario.run_to(self.t + self.dt)
        self.sim_wall_s += time.perf_counter() - t0
        self._update_hold()
        self.publish_outputs()

    def _tick(self) -> None:
        limit = float(self.p['duration_orbits']) * self.period_s
        if limit > 0 and self.t >= limit - 1e-9:
            return
        if self.p['lockstep'] and self.classified_stamp_ns < self.last_output_ns:
            if time.monotonic() - self._published_wall < float(self.p['lockstep_timeout_s']):
                return
        self.advance()

    # ------------------------------------------------------------------ outputs
    def publish_outputs(self) -> None:
        ns = int(round(self.t * 1e9))
        stamp = ns_to_stamp(ns)
        self.pub_clock.publish(Clock(clock=stamp))
        if self.t >= self._next_inertia_s - 1e-9:
            J = Spacecraft.from_tensor(
                *np.add(self.p['inertia_tensor'], self.p['inertia_error'])
            ).inertia
            msg = InertiaStamped(inertia=inertia_to_msg(J))
            msg.header.stamp, msg.header.frame_id = stamp, self.body
            self.pub_inertia.publish(msg)
            self._next_inertia_s = self.t + float(self.p['inertia_period_s'])
        T = self.scenario.disturbance.torque_of_t(self.t) + np.asarray(
            self.p['torque_bias_nm'], float
        )
        if self.p['torque_noise_nm'] > 0:
            T = T + self.rng.normal(0.0, float(self.p['torque_noise_nm']), 3)
        tq = Vector3Stamped(vector=vector_to_msg(T))
        tq.header.stamp, tq.header.frame_id = stamp, self.body
        self.pub_torque.publish(tq)
        att = QuaternionStamped(
            quaternion=quaternion_to_msg(quaternions_xyzw(self.scenario.dcm[None])[0])
        )
        att.header.stamp, att.header.frame_id = stamp, self.orbital
        self.pub_attitude.publish(att)
        self.last_output_ns = ns
        self._published_wall = time.monotonic()

    # ------------------------------------------------------------------ inputs
    def _on_target(self, msg: QuaternionStamped) -> None:
        try:
            q = target_from_msg(msg)
        except InvalidMessage as e:
            self.get_logger().warning(f'target_attitude ignored: {e}')
            return
        self.target_stamp_ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        if q is None:  # NO TARGET: the advice was withdrawn; never steer on it
            self.target = None
            return
        self.target = dcm_from_quaternion_xyzw(q)
        moved = (
            math.inf
            if self.slew_target is None
            else float(rotation_angle(self.slew_target, self.target))
        )
        if moved > math.radians(float(self.p['slew.retarget_deg'])):
            self.slew_target = self.target
            self.scenario.slew_to(self.target)
            self.slews += 1
            self.hold_max_rad = 0.0
            away = math.degrees(float(rotation_angle(self.scenario.dcm, self.target)))
            log = (
                self.get_logger().info
                if away > 1.0 or self.slews == 1
                else self.get_logger().debug
            )
            log(
                f't = {self.t / self.period_s:.2f} orbits: slew #{self.slews} to the target '
                f'({away:.3f}° away)'
            )

    def _on_classification(self, msg: DiagnosticStatus) -> None:
        values = {kv.key: kv.value for kv in msg.values}
        values['level'] = LEVEL_NAMES.get(int.from_bytes(msg.level, 'little'), '?')
        values['message'] = msg.message
        self.classifications.append(values)
        if values.get('stamp_ns'):
            self.classified_stamp_ns = max(self.classified_stamp_ns, int(values['stamp_ns']))

    # ------------------------------------------------------------------ the passive hold
    @property
    def control_on(self) -> bool:
        return self.scenario.control_on

    @property
    def switched_off_s(self) -> float | None:
        """
        When the controller last went off, in simulated time.

        None while it is on, or before a slew.
        """
        return None if self.control_on else self.scenario.gate.switched_off_s

    @property
    def hold_s(self) -> float:
        """
        How long the spacecraft has been passive since its last slew ended.

        Measured in s of simulated time.
        """
        off = self.switched_off_s
        return 0.0 if off is None else self.t - off

    def _update_hold(self) -> None:
        if self.switched_off_s is not None and self.target is not None:
            self.hold_max_rad = max(
                self.hold_max_rad, float(rotation_angle(self.scenario.dcm, self.target))
            )

    @property
    def real_time_factor(self) -> float:
        """Ratio of simulated seconds to the wall seconds spent in Basilisk."""
        return self.t / self.sim_wall_s if self.sim_wall_s > 0 else math.inf


def main(args: list[str] | None = None) -> int:
    import rclpy

    from ..sim import BasiliskUnavailable

    rclpy.init(args=args)
    try:
        node = BasiliskPlant()
    except BasiliskUnavailable as e:
        print(f'basilisk_plant: {e}')
        rclpy.try_shutdown()
        return 2
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
