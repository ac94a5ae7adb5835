# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The Basilisk plant.

A rigid spacecraft on a circular orbit about a point-mass Earth (imports Basilisk).

Built from Basilisk's own modules: ``spacecraft.Spacecraft`` (full inertia tensor, kg·m²,
about the centre of mass B), a point-mass Earth from ``simIncludeGravBody`` with the μ
(m³/s²) and radius (m) given to this package's solver (so both use one ω0 = √(μ/r³)),
``GravityGradientEffector``, an ``ExtForceTorque`` carrying the disturbance
(``TorqueProfile``), a second one carrying the damper −D ω_rel (``RateDamper``), and a third
the attitude controller: ``simpleNav`` → ``hillPoint`` (the Hill frame) → ``attTrackingError``
(``sigma_R0R`` = the target body frame in the Hill frame, ``frames.hill_from_target``) →
``mrpFeedback`` → ``ControlGate`` (slews, then switches itself off).  One task, one step
``step_s`` (Basilisk's fixed-step RK4 by default); ``run_to`` advances simulated time.

Attitudes in and out are this package's R = C_{O←B} (``sim.frames``, ``core.attitude``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
import math

from Basilisk.architecture import messaging
from Basilisk.fswAlgorithms import attTrackingError, hillPoint, mrpFeedback
from Basilisk.simulation import (
    extForceTorque,
    GravityGradientEffector,
    simpleNav,
    spacecraft,
    svIntegrators,
)
from Basilisk.utilities import simIncludeGravBody, SimulationBaseClass
import numpy as np

from .basilisk_modules import ControlGate, RateDamper, TorqueProfile
from .frames import (
    attitude_from_bn,
    bn_from_attitude,
    circular_orbit_state,
    dcm_to_mrp,
    hill_from_target,
    mrp_to_dcm,
    omega_relative,
    orbital_rate_inertial,
)
from ..core.environment import MU_EARTH, R_EARTH
from ..core.stability import DampingModel

INTEGRATORS = {
    'rk4': svIntegrators.svIntegratorRK4,
    'rkf78': svIntegrators.svIntegratorRKF78,
    'rk2': svIntegrators.svIntegratorRK2,
}


def ramp(start, end, ramp_s: float) -> Callable[[float], np.ndarray]:
    """T(t) = start + (end − start)·clip(t/ramp_s, 0, 1) (N·m, body axes): the demo's leak."""
    a, b = np.asarray(start, dtype=float).reshape(3), np.asarray(end, dtype=float).reshape(3)
    if ramp_s <= 0.0:
        return lambda t: b.copy()
    return lambda t: a + (b - a) * min(max(t / ramp_s, 0.0), 1.0)


def _constant(torque) -> Callable[[float], np.ndarray]:
    T = np.asarray(torque, dtype=float).reshape(3).copy()
    return lambda t: T


@dataclass
class PlantConfig:
    """What the plant flies.  SI units; body axes for J, D and T; angles in rad unless named."""

    inertia: np.ndarray  # 3×3 tensor about the centre of mass, kg·m²
    altitude_m: float
    mu: float = MU_EARTH  # m³/s², the solver's
    body_radius_m: float = R_EARTH  # m, the solver's
    inclination_rad: float = math.radians(51.6)
    raan_rad: float = 0.0
    damping: float | np.ndarray = 0.0  # N·m·s, scalar D·I or 3×3
    torque: Callable[[float], np.ndarray] | np.ndarray = field(default_factory=lambda: np.zeros(3))
    initial_dcm: np.ndarray = field(default_factory=lambda: np.eye(3))
    initial_omega_rel: np.ndarray = field(default_factory=lambda: np.zeros(3))  # rad/s, body axes
    step_s: float = 1.0
    integrator: str = 'rk4'
    mass_kg: float = 50.0
    controller: bool = True  # False: no FSW modules at all (a passive spacecraft)
    # slew controller: mrpFeedback K = 4 J_max ωn², P = 2 J_max ζ ωn (linearized σ ≈ θ/4)
    slew_natural_frequency_rad_s: float = 0.02
    slew_damping_ratio: float = 0.9
    off_angle_rad: float = math.radians(0.002)
    off_rate_rad_s: float = 2e-7
    settle_s: float = 60.0

    @property
    def radius_m(self) -> float:
        return self.body_radius_m + self.altitude_m

    @property
    def mean_motion(self) -> float:
        r = self.radius_m
        return math.sqrt(self.mu / r / r / r)

    @property
    def period_s(self) -> float:
        return 2.0 * math.pi / self.mean_motion


class BasiliskScenario:
    """
    One Basilisk simulation of a ``PlantConfig``; ``t`` simulated seconds since the start.

    ``record_s`` > 0 adds a state recorder sampling every that many seconds (``samples``).
    """

    TASK = 'plantTask'

    def __init__(self, config: PlantConfig, record_s: float = 0.0) -> None:
        self.config = c = config
        J = np.asarray(c.inertia, dtype=float).reshape(3, 3)
        self.sim = sim = SimulationBaseClass.SimBaseClass()
        self.step_ns = int(round(c.step_s * 1e9))
        sim.CreateNewProcess('plant').addTask(sim.CreateNewTask(self.TASK, self.step_ns))

        sc = self.spacecraft = spacecraft.Spacecraft()
        sc.ModelTag = 'spacecraft'
        sc.hub.mHub = c.mass_kg
        sc.hub.r_BcB_B = [[0.0], [0.0], [0.0]]
        sc.hub.IHubPntBc_B = J.tolist()
        self._integrator = INTEGRATORS[c.integrator](sc)
        sc.setIntegrator(self._integrator)
        self.gravity = simIncludeGravBody.gravBodyFactory()
        earth = self.gravity.createEarth()
        earth.isCentralBody = True
        earth.mu, earth.radEquator = float(c.mu), float(c.body_radius_m)
        self.gravity.addBodiesTo(sc)

        r_N, v_N = circular_orbit_state(c.mu, c.radius_m, c.inclination_rad, c.raan_rad)
        BN0 = bn_from_attitude(c.initial_dcm, r_N, v_N)
        w0 = BN0 @ orbital_rate_inertial(r_N, v_N) + np.asarray(c.initial_omega_rel, dtype=float)
        sc.hub.r_CN_NInit = [[x] for x in r_N]
        sc.hub.v_CN_NInit = [[x] for x in v_N]
        sc.hub.sigma_BNInit = [[x] for x in dcm_to_mrp(BN0)]
        sc.hub.omega_BN_BInit = [[x] for x in w0]

        gg = self.gravity_gradient = GravityGradientEffector.GravityGradientEffector()
        gg.ModelTag = 'gravityGradient'
        gg.addPlanetName(earth.planetName)
        sc.addDynamicEffector(gg)

        self.disturbance = TorqueProfile(c.torque if callable(c.torque) else _constant(c.torque))
        self.damper = RateDamper(DampingModel.of(c.damping).matrix)
        self.damper.scStateInMsg.subscribeTo(sc.scStateOutMsg)

        # the attitude controller: Basilisk's FSW modules, gated
        self.nav = simpleNav.SimpleNav()
        self.nav.ModelTag = 'simpleNav'
        self.nav.scStateInMsg.subscribeTo(sc.scStateOutMsg)
        self.hill = hillPoint.hillPoint()
        self.hill.ModelTag = 'hillPoint'
        self.hill.transNavInMsg.subscribeTo(self.nav.transOutMsg)
        self.tracking = attTrackingError.attTrackingError()
        self.tracking.ModelTag = 'attTrackingError'
        self.tracking.attNavInMsg.subscribeTo(self.nav.attOutMsg)
        self.tracking.attRefInMsg.subscribeTo(self.hill.attRefOutMsg)
        Jmax = float(np.max(np.linalg.eigvalsh(J)))
        wn, zeta = c.slew_natural_frequency_rad_s, c.slew_damping_ratio
        self.feedback = mrpFeedback.mrpFeedback()
        self.feedback.ModelTag = 'mrpFeedback'
        self.feedback.K, self.feedback.P = 4.0 * Jmax * wn * wn, 2.0 * Jmax * zeta * wn
        self.feedback.Ki = -1.0  # no integral term: the target is an equilibrium, nothing to trim
        self.feedback.guidInMsg.subscribeTo(self.tracking.attGuidOutMsg)
        vehicle = messaging.VehicleConfigMsgPayload(ISCPntB_B=J.ravel().tolist())
        self._vehicle = messaging.VehicleConfigMsg().write(vehicle)
        self.feedback.vehConfigInMsg.subscribeTo(self._vehicle)
        self.gate = ControlGate(c.off_angle_rad, c.off_rate_rad_s, c.settle_s)
        self.gate.guidInMsg.subscribeTo(self.tracking.attGuidOutMsg)
        self.gate.torqueInMsg.subscribeTo(self.feedback.cmdTorqueOutMsg)

        # three ExtForceTorque effectors; a constant disturbance and a zero damper need no Python
        # module (each Python module costs ~50 µs a step), nor does a passive spacecraft a
        # controller
        self.effectors = {}
        sources = [
            ('disturbance', self.disturbance if callable(c.torque) else None),
            ('damper', None if DampingModel.of(c.damping).is_zero else self.damper),
            ('control', self.gate if c.controller else None),
        ]
        for name, source in sources:
            eff = extForceTorque.ExtForceTorque()
            eff.ModelTag = name
            if source is not None:
                eff.cmdTorqueInMsg.subscribeTo(source.cmdTorqueOutMsg)
            elif name == 'disturbance':
                eff.extTorquePntB_B = [[float(x)] for x in self.disturbance.last_torque]
            sc.addDynamicEffector(eff)
            self.effectors[name] = eff

        # execution order within the step: higher priority first; outputs before their readers
        fsw = (
            [self.nav, self.hill, self.tracking, self.feedback, self.gate] if c.controller else []
        )
        models = [m for _, m in sources[:2] if m is not None]
        order = [*models, *fsw, *self.effectors.values(), gg, sc]
        for prio, model in enumerate(reversed(order), start=1):
            sim.AddModelToTask(self.TASK, model, prio)
        self.recorder = None
        if record_s > 0.0:
            self.recorder = sc.scStateOutMsg.recorder(int(round(record_s * 1e9)))
            sim.AddModelToTask(self.TASK, self.recorder)
        sim.InitializeSimulation()
        self.t = 0.0
        self.target: np.ndarray | None = None  # the last slew's target

    # ------------------------------------------------------------------ driving
    def run_to(self, t_s: float) -> None:
        """Advance the simulation to ``t_s`` simulated seconds (a multiple of the step)."""
        if self.gate.active and self.target is not None:
            self._feed_forward()
        n = int(round(t_s * 1e9 / self.step_ns))
        self.sim.ConfigureStopTime(n * self.step_ns)
        self.sim.ExecuteSimulation()
        self.t = n * self.step_ns * 1e-9

    def slew_to(self, R_target: np.ndarray) -> None:
        """
        Track the attitude R* = C_{O←B*} until the gate switches the controller off.

        The rows of R* are the orbital axes in body axes.
        """
        self.tracking.sigma_R0R = dcm_to_mrp(hill_from_target(R_target)).tolist()
        self.target = np.asarray(R_target, dtype=float).copy()
        if not self.config.controller:
            raise RuntimeError(
                'this scenario was built without a controller (PlantConfig.controller)'
            )
        self.gate.start(self.t)
        self._feed_forward()

    def _feed_forward(self) -> None:
        """
        Set ``mrpFeedback.knownTorquePntB_B`` to the environment's torque at the target.

        The torque is 3 ω0² z* × (J z*) + T(t) (N·m, body axes; z* = R*[2]): it balances the
        gyroscopic term the controller adds for the rotating reference, so the slew ends on the
        target (without it the error stalls where K σ meets that term, ~0.04° for the demo's
        spacecraft).
        """
        assert self.target is not None
        J = np.asarray(self.config.inertia, dtype=float)
        z = self.target[2]
        gg = 3.0 * self.config.mean_motion**2 * np.cross(z, J @ z)
        T = np.asarray(self.disturbance.torque_of_t(self.t), dtype=float)
        self.feedback.knownTorquePntB_B = (gg + T).tolist()

    @property
    def control_on(self) -> bool:
        return self.gate.active

    # ---------------------------------------------------------- state, this package's conventions
    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """(R = C_{O←B}, ω_rel in body axes, rad/s) now."""
        s = self.spacecraft.scStateOutMsg.read()
        BN = mrp_to_dcm(s.sigma_BN)
        return attitude_from_bn(BN, s.r_BN_N, s.v_BN_N), omega_relative(
            s.omega_BN_B, BN, s.r_BN_N, s.v_BN_N
        )

    @property
    def dcm(self) -> np.ndarray:
        return self.state()[0]

    def samples(self) -> tuple[np.ndarray, np.ndarray]:
        """(t (m,) s, R (m, 3, 3)) of the recorder (``record_s``)."""
        if self.recorder is None:
            raise RuntimeError('no recorder: build the scenario with record_s > 0')
        rec = self.recorder
        t = rec.times() * 1e-9
        R = np.array(
            [
                attitude_from_bn(mrp_to_dcm(s), r, v)
                for s, r, v in zip(rec.sigma_BN, rec.r_BN_N, rec.v_BN_N)
            ]
        )
        return t, R


__all__ = ['INTEGRATORS', 'BasiliskScenario', 'PlantConfig', 'ramp']
