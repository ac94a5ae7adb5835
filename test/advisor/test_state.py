"""The ROS-free input gate and engine (``AdvisorState``, ``AdvisorEngine``): no ROS context.

Issue 9: stamps ahead of the clock, clock resets, inputs whose derived quantities overflow,
rollback after a solver failure, staleness."""

from __future__ import annotations

import numpy as np
import pytest

from sat_equilibria_ros.advisor.engine import AdvisorEngine, EngineConfig, Level
from sat_equilibria_ros.advisor.state import AdvisorState
from sat_equilibria_ros.errors import InputError, InvalidInertia, SolverError

J = np.array([[10.2, 0.05, -0.03], [0.05, 11.5, 0.02], [-0.03, 0.02, 1.8]])
T = np.array([-3.6e-6, 2.0e-7, 1.0e-8])
W0 = 1.1e-3
S = 1_000_000_000


def state(**kw) -> AdvisorState:
    return AdvisorState(AdvisorEngine(EngineConfig(mean_motion=W0, damping=5e-3)), "base_link", "orbital", **kw)


def ready_state() -> AdvisorState:
    st = state()
    st.offer_inertia(J, "base_link", 1 * S, 10 * S)
    assert st.offer_torque(T, "base_link", 2 * S, 10 * S)
    return st


def test_a_stamp_ahead_of_the_clock_is_rejected_and_does_not_lock_the_topic():
    st = ready_state()
    with pytest.raises(InputError, match="ahead of the clock"):
        st.offer_torque(T * 2, "base_link", (2**31 - 1) * S, 10 * S)
    assert st.torque.stamp_ns == 2 * S
    assert st.offer_torque(T * 3, "base_link", 11 * S, 10 * S)  # within the 2 s tolerance
    with pytest.raises(InputError, match="older"):
        st.offer_torque(T * 4, "base_link", 5 * S, 10 * S)


def test_after_the_clock_jumps_back_older_stamps_are_accepted_again():
    st = ready_state()
    st.offer_torque(T * 2, "base_link", 9 * S, 10 * S)
    # /clock restarts at 1 s (a bag loop): the last stamp, 9 s, now lies in the future
    assert st.offer_torque(T * 3, "base_link", 1 * S, 1 * S)
    assert st.torque.stamp_ns == 1 * S and st.time_jumps == 1


def test_inputs_whose_derived_quantities_overflow_are_rejected_at_the_door():
    st = ready_state()
    with pytest.raises(InvalidInertia, match="range"):
        st.offer_inertia(np.diag([9e307, 1.0e308, 5e307]), "base_link", 3 * S, 10 * S)
    with pytest.raises(InputError, match="overflows"):
        st.offer_torque([1e306, 0, 0], "base_link", 3 * S, 10 * S)
    with pytest.raises(InputError, match="out of range"):
        st.offer_rotor_momentum([1e308, 0, 0], "base_link", 3 * S, 10 * S)
    np.testing.assert_array_equal(st.torque.value, T)
    assert st.rotor.value is None and st.inertia.stamp_ns == 1 * S


def test_rollback_restores_the_inputs_of_the_last_successful_solve(monkeypatch):
    st = ready_state()
    good = st.advise()
    assert good.target_index is not None
    st.offer_torque(-T, "base_link", 3 * S, 10 * S)
    st.offer_attitude(np.eye(3), "orbital", 3 * S, 10 * S)

    def fail(*_a, **_k):
        raise SolverError("injected")

    monkeypatch.setattr(st.engine, "advise", fail)
    with pytest.raises(SolverError):
        st.advise()
    assert sorted(st.rollback()) == ["attitude", "disturbance_torque"]
    np.testing.assert_array_equal(st.torque.value, T)
    assert st.attitude.value is None and st.torque.stamp_ns == 2 * S


def test_rollback_before_any_solve_empties_the_state():
    st = ready_state()
    st.rollback()
    assert not st.ready


def test_stale_lists_missing_and_old_required_inputs():
    st = state()
    assert st.stale(0, 5 * S) == ["disturbance_torque", "inertia"]
    st.offer_inertia(J, "base_link", 1 * S, 1 * S)
    st.offer_torque(T, "base_link", 2 * S, 8 * S)
    assert st.stale(8 * S, 5 * S) == ["inertia"]
    assert st.stale(8 * S, 0) == []  # 0: nothing is ever stale


def test_beyond_existence_is_an_error_without_target_not_a_failure():
    st = ready_state()
    st.offer_torque([-1e-3, 0, 0], "base_link", 3 * S, 10 * S)
    advice = st.advise()
    assert advice.level is Level.ERROR and advice.target_index is None and advice.solution.count == 0
