# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Put the equilibrium advisor into your own Basilisk scenario (issue 19 §4).

A plain Basilisk attitude scenario — Spacecraft, point-mass Earth, GravityGradientEffector,
an ExtForceTorque disturbance, simpleNav → attTrackingError → mrpFeedback → ExtForceTorque —
where the reference attitude comes from ``AdvisorBridge``: it publishes the spacecraft's state
to the advisor's topics and turns the advised target back into an AttRefMsg.  The advisor
runs here in-process on the bridge's /clock; it could as well be ``ros2 run
sat_equilibria_ros equilibrium_advisor`` on the same ROS domain.

    ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST .venv/bin/python examples/advisor_in_basilisk.py
"""

from __future__ import annotations

import math

from Basilisk.architecture import messaging
from Basilisk.fswAlgorithms import attTrackingError, mrpFeedback
from Basilisk.simulation import extForceTorque, GravityGradientEffector, simpleNav, spacecraft
from Basilisk.utilities import macros, orbitalMotion, simIncludeGravBody, SimulationBaseClass
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
from sat_equilibria_ros.core.attitude import rotation_angle
from sat_equilibria_ros.ros.basilisk_bridge import AdvisorBridge
from sat_equilibria_ros.ros.node import EquilibriumAdvisor

J = [[10.2, 0.05, -0.03], [0.05, 11.5, 0.02], [-0.03, 0.02, 1.8]]  # kg·m², body axes
TORQUE = [-3.6e-6, 2.0e-7, 1.0e-8]  # N·m, body axes
ALTITUDE = 500e3


def run(orbits: float = 1.0, domain_id: int | None = None) -> tuple[AdvisorBridge, float]:
    """Fly ``orbits`` orbits; return the bridge and the final angle (deg) to the advised target."""
    scSim = SimulationBaseClass.SimBaseClass()
    scSim.CreateNewProcess('dyn').addTask(scSim.CreateNewTask('task', macros.sec2nano(1.0)))
    sc = spacecraft.Spacecraft()
    sc.ModelTag = 'sat'
    sc.hub.mHub, sc.hub.IHubPntBc_B = 50.0, J
    grav = simIncludeGravBody.gravBodyFactory()
    earth = grav.createEarth()
    earth.isCentralBody = True
    earth.mu, earth.radEquator = (
        3.986004418e14,
        6378137.0,
    )  # the advisor's orbit.mu and Earth radius
    grav.addBodiesTo(sc)
    oe = orbitalMotion.ClassicElements()
    oe.a, oe.e, oe.i, oe.Omega, oe.omega, oe.f = (
        earth.radEquator + ALTITUDE,
        0.0,
        math.radians(51.6),
        0.0,
        0.0,
        0.0,
    )
    r, v = orbitalMotion.elem2rv(earth.mu, oe)
    sc.hub.r_CN_NInit, sc.hub.v_CN_NInit = r, v
    sc.hub.sigma_BNInit, sc.hub.omega_BN_BInit = [[0.1], [0.05], [-0.1]], [[0.0], [0.0], [0.0]]
    gg = GravityGradientEffector.GravityGradientEffector()
    gg.ModelTag = 'gg'
    gg.addPlanetName(earth.planetName)
    sc.addDynamicEffector(gg)
    leak = extForceTorque.ExtForceTorque()
    leak.ModelTag, leak.extTorquePntB_B = 'leak', [[x] for x in TORQUE]
    sc.addDynamicEffector(leak)
    nav = simpleNav.SimpleNav()
    nav.scStateInMsg.subscribeTo(sc.scStateOutMsg)
    err = attTrackingError.attTrackingError()
    ctl = mrpFeedback.mrpFeedback()
    ctl.K, ctl.P, ctl.Ki = 0.02, 0.4, -1.0
    vc = messaging.VehicleConfigMsg().write(
        messaging.VehicleConfigMsgPayload(ISCPntB_B=sum(J, []))
    )
    ctl.vehConfigInMsg.subscribeTo(vc)
    act = extForceTorque.ExtForceTorque()
    act.ModelTag = 'actuator'
    sc.addDynamicEffector(act)

    # --- the advisor and the bridge
    context = rclpy.context.Context()
    rclpy.init(context=context, domain_id=domain_id)
    advisor = EquilibriumAdvisor(
        context=context,
        parameter_overrides=[
            Parameter('use_sim_time', value=True),
            Parameter('mcap.enabled', value=False),
            Parameter('damping', value=5e-3),
            Parameter('orbit.altitude_m', value=ALTITUDE),
            Parameter('stale_timeout_s', value=900.0),
        ],
    )  # (inputs come every 60 s of simulated time)
    bridge_node = Node('basilisk_bridge', context=context)
    bridge = AdvisorBridge(
        bridge_node, J, publish_period_s=60.0, inertia_period_s=300.0, torque_nm=TORQUE
    )
    bridge.executor.add_node(advisor)
    bridge.scStateInMsg.subscribeTo(sc.scStateOutMsg)
    err.attNavInMsg.subscribeTo(nav.attOutMsg)
    err.attRefInMsg.subscribeTo(bridge.attRefOutMsg)  # the advised target as the reference
    ctl.guidInMsg.subscribeTo(err.attGuidOutMsg)
    act.cmdTorqueInMsg.subscribeTo(ctl.cmdTorqueOutMsg)
    for prio, m in enumerate(reversed([nav, bridge, err, ctl, act, leak, gg, sc]), start=1):
        scSim.AddModelToTask('task', m, prio)
    scSim.InitializeSimulation()
    period = 2 * math.pi * math.sqrt(oe.a**3 / earth.mu)
    try:
        for k in range(1, int(orbits * period / 60.0) + 1):
            scSim.ConfigureStopTime(macros.sec2nano(60.0 * k))
            scSim.ExecuteSimulation()
        from sat_equilibria_ros.sim.frames import attitude_from_bn, mrp_to_dcm

        s = sc.scStateOutMsg.read()
        R = attitude_from_bn(mrp_to_dcm(s.sigma_BN), s.r_BN_N, s.v_BN_N)
        angle = (
            math.nan
            if bridge.target_dcm is None
            else math.degrees(float(rotation_angle(R, bridge.target_dcm)))
        )
    finally:
        advisor.close()
        bridge.executor.shutdown()
        rclpy.try_shutdown(context=context)
    return bridge, angle


if __name__ == '__main__':
    bridge, angle = run()
    print(
        f"the advisor's target heard {bridge.targets_heard} times; "
        f'after one orbit the spacecraft is {angle:.3f}° from it'
    )
