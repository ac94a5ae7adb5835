# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Spacecraft model, principal frame and dimensional entry (model.py, solve/dimensional.py)."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest
from sat_equilibria_ros.core.environment import CircularOrbit, MU_EARTH, R_EARTH
from sat_equilibria_ros.core.model import InvalidInertia, Spacecraft
from sat_equilibria_ros.core.solve import solve, solve_dimensional, Status
from scipy.spatial.transform import Rotation

from ..helpers import same_dcm_sets


def test_diagonal_tensor_keeps_the_body_axes():
    sc = Spacecraft.from_principal(10.0, 12.0, 3.0)
    np.testing.assert_array_equal(sc.body_from_principal, np.eye(3))
    np.testing.assert_array_equal(sc.principal_moments, [10.0, 12.0, 3.0])


@pytest.mark.parametrize(
    'J, why',
    [
        (np.diag([1.0, -2.0, 3.0]), 'positive definite'),
        (np.diag([1.0, 2.0, 5.0]), 'triangle'),
        (np.array([[2.0, 0.1, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]]), 'symmetric'),
        (np.diag([1.0, np.nan, 1.0]), 'non-finite'),
        (np.zeros((3, 3)), 'symmetric'),
        (np.ones((2, 2)), '3x3'),
    ],
)
def test_unphysical_inertia_is_rejected_with_a_reason(J, why):
    with pytest.raises(InvalidInertia, match=why):
        Spacecraft(J)


def test_flat_plate_is_accepted():
    Spacecraft.from_principal(1.0, 2.0, 3.0)  # A + B = C: a lamina


def test_mean_motion_from_altitude():
    orbit = CircularOrbit.from_altitude(500e3)
    r = R_EARTH + 500e3
    assert orbit.mean_motion == pytest.approx(math.sqrt(MU_EARTH / r**3), rel=1e-15)
    assert orbit.period_s / 60 == pytest.approx(94.6, abs=0.1)  # the textbook 500 km LEO period
    with pytest.raises(ValueError):
        CircularOrbit(-1.0)


def test_dimensionless_parameters_follow_seed_000_section_2():
    sc = Spacecraft.from_principal(4.0, 5.0, 7.0)
    w0 = 1e-3
    a, b, c = sc.dimensionless_torque(np.array([1e-6, 2e-6, -3e-6]), w0)
    assert a == pytest.approx(1e-6 / (w0**2 * (7 - 5)))
    assert b == pytest.approx(2e-6 / (w0**2 * (4 - 7)))
    assert c == pytest.approx(-3e-6 / (w0**2 * (5 - 4)))


moments = st.tuples(*[st.floats(1.0, 20.0) for _ in range(3)]).filter(
    lambda m: (
        max(m) <= sum(m) - max(m)
        and min(abs(m[0] - m[1]), abs(m[1] - m[2]), abs(m[0] - m[2])) > 0.05
    )
)


@settings(max_examples=60, deadline=None)
@given(moments, st.integers(0, 10_000), st.tuples(*[st.floats(-1.0, 1.0) for _ in range(3)]))
def test_dimensional_and_dimensionless_entry_agree(m, seed, tau):
    """
    A rotated tensor and a body torque give the dimensionless solutions, rotated back.

    Every attitude balances the torque in N·m in the body frame.
    """
    w0 = 1.1e-3
    Q = Rotation.random(random_state=seed).as_matrix()
    J = Q @ np.diag(m) @ Q.T
    sc = Spacecraft(J)
    T = np.array(tau) * w0**2 * min(m) * 0.5
    sol = solve_dimensional(sc, T, CircularOrbit(w0))
    assert sol.status is Status.ISOLATED
    P = sc.body_from_principal
    np.testing.assert_allclose(P @ np.diag(sc.principal_moments) @ P.T, J, atol=1e-12 * max(m))
    ref = solve(*sol.abc)
    assert same_dcm_sets(sol.equilibria.dcm, ref.dcm @ P.T, atol=1e-9)
    scale = w0**2 * max(m)
    assert sol.count == 0 or sol.torque_residual.max() < 1e-10 * scale


def test_equal_moments_with_axial_torque_have_no_equilibrium():
    sol = solve_dimensional(Spacecraft.from_principal(10.0, 10.0, 4.0), [0.0, 0.0, 1e-7], 1e-3)
    assert sol.status is Status.NONE and sol.count == 0
    assert 'cannot be balanced' in sol.message


def test_equal_moments_give_a_continuum_of_true_equilibria():
    sc = Spacecraft.from_principal(10.0, 10.0, 4.0)
    w0 = 1e-3
    sol = solve_dimensional(sc, [2e-7, -1e-7, 0.0], w0)
    assert sol.status is Status.CONTINUUM and sol.count == 0
    assert sol.equilibria.count >= 8
    assert sol.torque_residual.max() < 1e-12 * w0**2 * 10.0
    # the members differ: it is a family, not one attitude
    spread = np.abs(sol.equilibria.dcm[0] - sol.equilibria.dcm[4]).max()
    assert spread > 1e-3


def test_sphere():
    sc = Spacecraft.from_principal(5.0, 5.0, 5.0)
    assert solve_dimensional(sc, [0, 0, 0], 1e-3).status is Status.CONTINUUM
    assert solve_dimensional(sc, [1e-9, 0, 0], 1e-3).status is Status.NONE


def test_large_torque_is_beyond_the_bound():
    sol = solve_dimensional(Spacecraft.from_principal(10.0, 12.0, 3.0), [1e-3, 0, 0], 1e-3)
    assert sol.status is Status.ISOLATED and sol.count == 0
    assert '13/3' in sol.message
