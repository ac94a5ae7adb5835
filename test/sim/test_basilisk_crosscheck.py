# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 19 §5, the project's own cross-check.

Every equilibrium of ``solve_dimensional`` flown in Basilisk (``sim.basilisk_scenario``: Basilisk's
Spacecraft, point-mass Earth, GravityGradientEffector, ExtForceTorque) for one orbit holds;
perturbed starts drift; the damped verdicts of ``core.stability`` agree (asymptotically stable
returns, unstable departs).

Spacecraft with full and diagonal tensors, on three orbits, with torques in two regions
(24 and 16 equilibria).  A torque and a full tensor make the frame conventions visible: the
transpose of an equilibrium, or one read in Basilisk's Hill axes, or under the opposite
torque, does not hold.

The hold threshold.  Basilisk integrates with fixed-step RK4; over one orbit its global
error at step h is e(h) ≈ C h⁴, so e(h/2) ≈ |R_h(t) − R_{h/2}(t)|/15 (Richardson).  Measured
over these cases the drift of an equilibrium is that error and nothing else (it falls 16×
per halving of h: 4e-6, 2.7e-7, 1.7e-8 rad at h = 10, 5, 2.5 s for the worst, an unstable
equilibrium that amplifies it by e^{2π·1.47}); the equilibria's rounding (~1e-15 rad) stays
below 1e-10 rad even so amplified.  Flown at h = 2.5 s, HOLD_RAD = 1e-5° (1.7e-7 rad) is
at least five times the Richardson estimate of every run (asserted), and a 0.5° offset moves
by more than 1000·HOLD_RAD.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np
import pytest
from sat_equilibria_ros.core.attitude import rotation_angle
from sat_equilibria_ros.core.environment import CircularOrbit
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.solve import solve_dimensional
from sat_equilibria_ros.core.stability import assess, linearize, Verdict
from sat_equilibria_ros.sim.basilisk_scenario import BasiliskScenario, PlantConfig
from sat_equilibria_ros.sim.frames import C_HO
from scipy.spatial.transform import Rotation

#: hold runs at HOLD_STEP_S (and 2·HOLD_STEP_S for the error estimate); offset runs at STEP_S
HOLD_STEP_S = 2.5
STEP_S = 10.0
#: the damped runs (the damper is held over a step: h·D/J ≤ 0.06 here)
DAMPED_STEP_S = 20.0
HOLD_RAD = math.radians(1e-5)
OFFSET_RAD = math.radians(0.5)
#: a generic body axis for the offsets (not a principal axis of any case)
OFFSET_AXIS = np.array([0.48, -0.6, 0.64]) / np.linalg.norm([0.48, -0.6, 0.64])


@dataclass(frozen=True)
class Case:
    name: str
    inertia: np.ndarray
    altitude_m: float
    torque: tuple[float, float, float]
    damping: float  # N·m·s for the damped verdicts, chosen so that every |Re λ| ≥ 0.12 ω0
    count: int
    inclination_deg: float = 51.6


MICROSAT = Spacecraft.from_tensor(10.2, 11.5, 1.8, 0.05, -0.03, 0.02).inertia
CASES = [
    Case('microsat_R24', MICROSAT, 500e3, (-3.6e-6, 2.0e-7, 1.0e-8), 5e-3, 24),
    Case('microsat_R16', MICROSAT, 500e3, (-1.2e-5, 2.0e-7, 1.0e-8), 1.15e-2, 16, 97.4),
    Case(
        'diagonal_R16', np.diag([6.0, 8.0, 3.0]), 700e3, (1.5e-6, -2.0e-6, 1.0e-6), 2.4e-3, 16, 0.0
    ),
    Case(
        'large_full_R24',
        Spacecraft.from_tensor(1200.0, 900.0, 400.0, 30.0, -50.0, 20.0).inertia,
        400e3,
        (2e-4, 3e-4, -1e-4),
        1.2,
        24,
        28.5,
    ),
]


def _solution(case: Case):
    sol = solve_dimensional(
        Spacecraft(case.inertia), case.torque, CircularOrbit.from_altitude(case.altitude_m)
    )
    assert sol.count == case.count
    return sol


def _fly(
    case: Case,
    R0,
    orbits: float = 1.0,
    step_s: float = STEP_S,
    damping: float = 0.0,
    torque=None,
    record_s: float = 60.0,
    omega_rel=(0.0, 0.0, 0.0),
) -> tuple[np.ndarray, np.ndarray]:
    """
    Fly a passive spacecraft released at rest in the orbital frame at R0.

    Return (R(t) every ``record_s`` from 0, R at the end).
    """
    cfg = PlantConfig(
        inertia=case.inertia,
        altitude_m=case.altitude_m,
        torque=np.asarray(case.torque if torque is None else torque, float),
        damping=damping,
        initial_dcm=R0,
        step_s=step_s,
        initial_omega_rel=np.asarray(omega_rel, float),
        inclination_rad=math.radians(case.inclination_deg),
        controller=False,
    )
    sc = BasiliskScenario(cfg, record_s=record_s)
    sc.run_to(round(orbits * cfg.period_s / step_s) * step_s)
    return sc.samples()[1], sc.dcm


def _offset(R):
    return R @ Rotation.from_rotvec(OFFSET_RAD * OFFSET_AXIS).as_matrix()


def _unstable_start(case: Case, R, damping: float, angle_rad: float):
    """
    Return (R0, ω_rel0) displaced along the real part of the linearization's most unstable mode.

    The mode is ``core.stability.linearize``'s: δφ body axes, δω absolute;
    ω_rel = δω − ω0 [y0]× δφ.
    """
    w0 = CircularOrbit.from_altitude(case.altitude_m).mean_motion
    lam, vec = np.linalg.eig(linearize(case.inertia, case.torque, w0, R, damping))
    v = np.real(vec[:, int(np.argmax(lam.real))])
    v = v * (angle_rad / np.linalg.norm(v[:3]))
    dphi, dw = v[:3], v[3:]
    return R @ Rotation.from_rotvec(dphi).as_matrix(), dw - w0 * np.cross(R[1], dphi)


@pytest.mark.parametrize('case', CASES, ids=lambda c: c.name)
def test_every_equilibrium_holds_for_an_orbit_and_an_offset_start_drifts(case):
    sol = _solution(case)
    for i, R in enumerate(sol.equilibria.dcm):
        Rt, R_end = _fly(case, R, step_s=HOLD_STEP_S)
        hold = float(np.max(rotation_angle(R[None], Rt)))
        assert hold < HOLD_RAD, f'{case.name} equilibrium {i}: {hold:.3g} rad after one orbit'
        _, R_end_2h = _fly(case, R, step_s=2 * HOLD_STEP_S)
        step_error = float(rotation_angle(R_end, R_end_2h)) / 15.0  # Richardson, RK4
        assert step_error < HOLD_RAD / 5, (
            f'{case.name} equilibrium {i}: step error {step_error:.3g} rad'
        )
        Rt, _ = _fly(case, _offset(R))
        err = rotation_angle(R[None], Rt)
        assert abs(err[0] - OFFSET_RAD) < 1e-9
        drift = float(np.max(np.abs(err - err[0])))
        assert drift > 1000 * HOLD_RAD, (
            f'{case.name} equilibrium {i}: an offset start moved only {drift:.3g} rad'
        )


def test_the_drift_of_an_equilibrium_is_the_integrators_fourth_order_error():
    """
    Halving Basilisk's step divides the drift by ~16 (RK4).

    It is integration error, not a residual of the equilibrium or a mismatch of the models (those
    would not depend on h).
    """
    case = CASES[0]
    R = _solution(case).equilibria.dcm[20]  # the fastest instability: the largest drift
    drift = [
        float(rotation_angle(R, _fly(case, R, step_s=h, record_s=1e4)[1]))
        for h in (10.0, 5.0, 2.5)
    ]
    assert all(10.0 < drift[k] / drift[k + 1] < 24.0 for k in range(2)), drift


def test_the_conventions_a_full_tensor_and_a_torque_can_see():
    """
    The transpose (R vs Rᵀ), the Hill axes taken for the orbital axes, the opposite torque.

    None holds, while the equilibrium itself does (test above).
    """
    case = CASES[0]
    for R in _solution(case).equilibria.dcm[
        [4, 9]
    ]:  # an asymptotically stable one, an unstable one
        for wrong, torque in ((R.T, None), (C_HO @ R, None), (R, -np.asarray(case.torque))):
            Rt, _ = _fly(case, wrong, torque=torque)
            assert float(np.max(rotation_angle(wrong[None], Rt))) > 1e-3


@pytest.mark.parametrize('case', CASES, ids=lambda c: c.name)
def test_the_damped_verdicts_agree(case):
    """
    With the damper −D ω_rel (a Basilisk module).

    From a 0.5° offset about a generic axis an asymptotically stable equilibrium returns (the
    offset at least halves in two orbits: every decay rate ≥ 0.12 ω0 predicts a factor ≤ 0.22); an
    unstable one, displaced 0.1° along its most unstable mode, departs (at least 2.5× in two
    orbits, where Re λ ≥ 0.12 ω0 predicts ≥ 4.5×).
    """
    sol = _solution(case)
    results = assess(sol, case.damping)
    assert {r.verdict for r in results} == {Verdict.ASYMPTOTICALLY_STABLE, Verdict.UNSTABLE}
    assert min(abs(r.max_real_part_normalized) for r in results) > 0.12
    for i, (R, r) in enumerate(zip(sol.equilibria.dcm, results)):
        if r.verdict is Verdict.ASYMPTOTICALLY_STABLE:
            Rt, _ = _fly(
                case,
                _offset(R),
                orbits=2.0,
                damping=case.damping,
                step_s=DAMPED_STEP_S,
                record_s=120.0,
            )
            err = rotation_angle(R[None], Rt)
            assert err[-1] < 0.5 * OFFSET_RAD, (
                f'{case.name} #{i} ({r.verdict.value}) ends {math.degrees(err[-1]):.3f}°'
            )
        else:
            start = math.radians(0.1)
            R0, w_rel = _unstable_start(case, R, case.damping, start)
            Rt, _ = _fly(
                case,
                R0,
                orbits=2.0,
                damping=case.damping,
                step_s=DAMPED_STEP_S,
                record_s=120.0,
                omega_rel=w_rel,
            )
            err = rotation_angle(R[None], Rt)
            assert err.max() > 2.5 * start, (
                f'{case.name} #{i} (unstable) at most {math.degrees(err.max()):.3f}°'
            )
