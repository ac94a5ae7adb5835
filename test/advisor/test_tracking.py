# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Target selection with hysteresis and continuity matching."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sat_equilibria_ros.advisor.tracking import (
    ACQUIRED,
    nearest_stable,
    NO_STABLE_EQUILIBRIUM,
    SWITCHED,
    TARGET_LOST_STABILITY,
    TARGET_VANISHED,
    TargetTracker,
)
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.solve import solve_dimensional
from sat_equilibria_ros.core.stability import assess_batch
from scipy.spatial.transform import Rotation


def rot(axis, deg):
    return Rotation.from_rotvec(np.radians(deg) * np.asarray(axis, float)).as_matrix()


X, Y, Z = np.eye(3)


def test_nearest_stable():
    eq = np.stack([np.eye(3), rot(Z, 90), rot(Z, 180), rot(X, 30)])
    assert nearest_stable(eq, [True, True, True, True], rot(Z, 80)) == (
        1,
        pytest.approx(math.radians(10)),
    )
    idx, ang = nearest_stable(eq, [True, False, True, False], rot(Z, 80))
    assert idx == 0 and ang == pytest.approx(math.radians(80))
    assert nearest_stable(eq, [False] * 4, np.eye(3)) == (None, math.inf)
    assert nearest_stable(np.empty((0, 3, 3)), [], np.eye(3)) == (None, math.inf)
    with pytest.raises(ValueError):
        nearest_stable(eq, [True], np.eye(3))


def test_start_without_attitude_picks_nearest_to_identity():
    tr = TargetTracker()
    eq = np.stack([rot(Z, 120), rot(X, 20), rot(Y, 50)])
    u = tr.update(eq, [True, True, True])
    assert u.index == 1 and u.events == (ACQUIRED,) and math.isnan(u.angle_rad)


def test_hysteresis():
    tr = TargetTracker(hysteresis_rad=math.radians(5), match_angle_rad=math.radians(10))
    eq = np.stack([np.eye(3), rot(Z, 40)])
    stable = [True, True]
    assert tr.update(eq, stable, rot(Z, 5)).index == 0
    # the other one is closer, but by less than the hysteresis: keep
    u = tr.update(eq, stable, rot(Z, 22))
    assert u.index == 0 and u.events == ()
    # closer by 4° < 5°: still keep
    u = tr.update(eq, stable, rot(Z, 22))
    assert u.index == 0
    # closer by 10° > 5°: switch
    u = tr.update(eq, stable, rot(Z, 25))
    assert u.index == 1 and u.events == (SWITCHED,)
    assert u.angle_rad == pytest.approx(math.radians(15))
    # and it does not switch straight back
    u = tr.update(eq, stable, rot(Z, 18.5))
    assert u.index == 1 and u.events == ()


def test_continuity_matching_survives_reordering_and_drift():
    tr = TargetTracker(hysteresis_rad=math.radians(5), match_angle_rad=math.radians(10))
    base = [np.eye(3), rot(Z, 90), rot(X, 90), rot(Y, 180)]
    tr.update(np.stack(base), [True] * 4)
    assert np.allclose(tr.target_dcm, np.eye(3))
    rng = np.random.default_rng(0)
    drift = np.eye(3)
    for _ in range(10):
        drift = drift @ rot(Y, 1.5)  # the equilibria move a little with the torque
        order = rng.permutation(4)
        moved = np.stack([base[k] @ drift for k in order])
        u = tr.update(moved, [True] * 4)
        assert u.events == ()
        assert order[u.index] == 0  # followed the same equilibrium, not the same list slot
        assert np.allclose(u.dcm, drift)


def test_vanished_target():
    tr = TargetTracker(match_angle_rad=math.radians(10))
    tr.update(np.stack([np.eye(3), rot(Z, 90)]), [True, True], np.eye(3))
    u = tr.update(np.stack([rot(Z, 90), rot(Z, 170)]), [True, True], rot(Z, 60))
    assert u.events == (TARGET_VANISHED, SWITCHED) and u.index == 0
    # everything vanishes
    u = tr.update(np.empty((0, 3, 3)), [])
    assert u.index is None and u.events == (TARGET_VANISHED, NO_STABLE_EQUILIBRIUM)


def test_lost_stability_and_no_stable_case():
    tr = TargetTracker()
    eq = np.stack([np.eye(3), rot(X, 60), rot(Y, 100)])
    tr.update(eq, [True, True, False])
    u = tr.update(eq, [False, True, False])
    assert u.events == (TARGET_LOST_STABILITY, SWITCHED) and u.index == 1
    u = tr.update(eq, [False, False, False], np.eye(3))
    assert u.index is None and u.dcm is None
    assert u.events == (TARGET_LOST_STABILITY, NO_STABLE_EQUILIBRIUM)
    assert tr.target_dcm is None
    u = tr.update(eq, [False, False, False])
    assert u.index is None and u.events == (NO_STABLE_EQUILIBRIUM,)
    # never an unstable target; once one is stable again it is acquired
    u = tr.update(eq, [False, False, True])
    assert u.index == 2 and u.events == (ACQUIRED,)


def test_tracks_a_stable_equilibrium_through_a_torque_sweep():
    w0 = 1.1e-3
    sc = Spacecraft.from_principal(10.0, 12.0, 3.0)
    tr = TargetTracker(hysteresis_rad=math.radians(3), match_angle_rad=math.radians(15))
    direction = np.array([-9.0, 7.0, 2.0]) * w0 * w0 * np.array([0.6, -0.5, 0.62])
    seen = []
    for s in np.linspace(0.0, 0.3, 16):
        sol = solve_dimensional(sc, s * direction, w0)
        mask = assess_batch(sol, 0.3 * 12 * w0).stable_mask
        u = tr.update(sol.equilibria.dcm[::-1], mask[::-1], np.eye(3))
        assert u.index is not None and mask[::-1][u.index]
        seen.append(u.events)
    assert seen[0] == (ACQUIRED,) and all(e == () for e in seen[1:])
