# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The ROS-free input gate and engine (``AdvisorState``, ``AdvisorEngine``): no ROS context.

Issue 9: stamps ahead of the clock, clock resets, inputs whose derived quantities overflow,
isolating a solver failure, staleness, the order inputs arrive in.
"""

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
    return AdvisorState(
        AdvisorEngine(EngineConfig(mean_motion=W0, damping=5e-3)), 'base_link', 'orbital', **kw
    )


def ready_state() -> AdvisorState:
    st = state()
    st.offer_inertia(J, 'base_link', 1 * S, 10 * S)
    assert st.offer_torque(T, 'base_link', 2 * S, 10 * S)
    return st


def test_a_stamp_ahead_of_the_clock_is_rejected_and_does_not_lock_the_topic():
    st = ready_state()
    with pytest.raises(InputError, match='ahead of the clock'):
        st.offer_torque(T * 2, 'base_link', (2**31 - 1) * S, 10 * S)
    assert st.torque.stamp_ns == 2 * S
    assert st.offer_torque(T * 3, 'base_link', 11 * S, 10 * S)  # within the 2 s tolerance
    with pytest.raises(InputError, match='older'):
        st.offer_torque(T * 4, 'base_link', 5 * S, 10 * S)


def test_after_the_clock_jumps_back_older_stamps_are_accepted_again():
    st = ready_state()
    st.offer_torque(T * 2, 'base_link', 9 * S, 10 * S)
    # /clock restarts at 1 s (a bag loop): the last stamp, 9 s, now lies in the future
    assert st.offer_torque(T * 3, 'base_link', 1 * S, 1 * S)
    assert st.torque.stamp_ns == 1 * S and st.time_jumps == 1


def test_inputs_whose_derived_quantities_overflow_are_rejected_at_the_door():
    st = ready_state()
    with pytest.raises(InvalidInertia, match='range'):
        st.offer_inertia(np.diag([9e307, 1.0e308, 5e307]), 'base_link', 3 * S, 10 * S)
    with pytest.raises(InputError, match='overflows'):
        st.offer_torque([1e306, 0, 0], 'base_link', 3 * S, 10 * S)
    with pytest.raises(InputError, match='out of range'):
        st.offer_rotor_momentum([1e308, 0, 0], 'base_link', 3 * S, 10 * S)
    np.testing.assert_array_equal(st.torque.value, T)
    assert st.rotor.value is None and st.inertia.stamp_ns == 1 * S


def _fail_on_positive_torque(st, monkeypatch):
    real = st.engine.advise

    def advise(spacecraft, torque, attitude, rotor=None):
        if torque[0] > 0:
            raise SolverError('injected')
        return real(spacecraft, torque, attitude, rotor)

    monkeypatch.setattr(st.engine, 'advise', advise)


def test_a_solver_failure_drops_only_the_input_that_makes_it_fail(monkeypatch):
    st = ready_state()
    assert st.advise().target_index is not None
    J2 = J + np.diag([0.3, -0.2, 0.05])
    st.offer_inertia(J2, 'base_link', 3 * S, 10 * S)  # good, in the same rate period as ...
    st.offer_torque(-T, 'base_link', 4 * S, 10 * S)  # ... the torque the solver fails on
    _fail_on_positive_torque(st, monkeypatch)
    with pytest.raises(SolverError) as err:
        st.advise()
    assert st.isolate_failure(err.value) == ['disturbance_torque']
    np.testing.assert_array_equal(st.torque.value, T)  # the failing torque is gone ...
    np.testing.assert_array_equal(
        st.inertia.value.inertia, 0.5 * J2 + 0.5 * J2.T
    )  # ... the good inertia stays
    assert st.advise().target_index is not None
    assert [n for n, _ in st.take_dropped()] == ['disturbance_torque']


def test_a_failure_on_the_very_first_solve_keeps_the_good_inertia(monkeypatch):
    st = state()
    st.offer_inertia(J, 'base_link', 1 * S, 10 * S)
    st.offer_torque(-T, 'base_link', 2 * S, 10 * S)
    _fail_on_positive_torque(st, monkeypatch)
    with pytest.raises(SolverError) as err:
        st.advise()
    assert st.isolate_failure(err.value) == ['disturbance_torque']
    assert (
        st.inertia.value is not None
        and st.torque.value is None
        and st.stale(10 * S, 5 * S) == ['disturbance_torque']
    )


def test_whichever_arrives_first_an_unusable_torque_or_rotor_never_locks_out_good_inputs():
    # rotor momentum 1e308 with an inertia in force: rejected at once
    st = state()
    st.offer_inertia(J, 'base_link', 1 * S, 10 * S)
    with pytest.raises(InputError):
        st.offer_rotor_momentum([1e308, 0, 0], 'base_link', 2 * S, 10 * S)
    assert st.offer_torque(T, 'base_link', 3 * S, 10 * S)
    # before any inertia: stored unchecked, dropped (and reported) when the inertia comes
    for kind, bad in (('rotor_momentum', [1e308, 0, 0]), ('disturbance_torque', [1e306, 0, 0])):
        st = state()
        (st.offer_rotor_momentum if kind == 'rotor_momentum' else st.offer_torque)(
            bad, 'base_link', 1 * S, 10 * S
        )
        st.offer_inertia(J, 'base_link', 2 * S, 10 * S)
        assert [n for n, _ in st.take_dropped()] == [kind]
        assert st.inertia.value is not None
        assert st.offer_torque(T, 'base_link', 3 * S, 10 * S) and st.rotor.value is None
        assert st.advise().target_index is not None


def test_an_inertia_that_breaks_checked_inputs_is_the_one_rejected():
    st = ready_state()
    st.offer_rotor_momentum(
        [0.0, 1.0, 0.0], 'base_link', 2 * S, 10 * S
    )  # checked with J: |κ| ≈ 1e2
    with pytest.raises(InputError, match='out of range'):  # with this inertia |κ| ≈ 1e101
        st.offer_inertia(np.diag([1e-99, 1.5e-99, 2e-99]), 'base_link', 3 * S, 10 * S)
    np.testing.assert_array_equal(st.rotor.value, [0.0, 1.0, 0.0])
    np.testing.assert_array_equal(st.inertia.value.inertia, 0.5 * J + 0.5 * J.T)
    assert st.take_dropped() == []


def test_a_repeated_message_neither_re_advises_nor_keeps_the_input_fresh():
    st = ready_state()
    assert not st.offer_torque(T, 'base_link', 2 * S, 20 * S)  # the same message again, later
    assert st.stale(20 * S, 5 * S) == ['disturbance_torque', 'inertia']
    assert st.offer_torque(
        T, 'base_link', 3 * S, 20 * S
    )  # the same value with a newer stamp: re-advise
    assert st.stale(20 * S, 5 * S) == ['inertia']


def test_a_clock_jump_back_re_bases_the_ages():
    st = ready_state()  # received at 10 s
    st.clock_jumped_back(3 * S)
    assert st.torque.received_ns == 3 * S and st.time_jumps == 1
    assert st.stale(7 * S, 5 * S) == [] and st.stale(9 * S, 5 * S) == [
        'disturbance_torque',
        'inertia',
    ]
    assert st.offer_torque(T * 1.1, 'base_link', 3 * S, 3 * S)  # stamps re-based as well


def test_renaming_the_body_frame_drops_the_inputs_given_in_it():
    st = ready_state()
    st.offer_attitude(np.eye(3), 'orbital', 2 * S, 10 * S)
    assert sorted(st.drop_body_frame_inputs('renamed')) == ['disturbance_torque', 'inertia']
    assert not st.ready and st.attitude.value is not None


def test_stale_lists_missing_and_old_required_inputs():
    st = state()
    assert st.stale(0, 5 * S) == ['disturbance_torque', 'inertia']
    st.offer_inertia(J, 'base_link', 1 * S, 1 * S)
    st.offer_torque(T, 'base_link', 2 * S, 8 * S)
    assert st.stale(8 * S, 5 * S) == ['inertia']
    assert st.stale(8 * S, 0) == []  # 0: nothing is ever stale


def test_beyond_existence_is_an_error_without_target_not_a_failure():
    st = ready_state()
    st.offer_torque([-1e-3, 0, 0], 'base_link', 3 * S, 10 * S)
    advice = st.advise()
    assert (
        advice.level is Level.ERROR and advice.target_index is None and advice.solution.count == 0
    )
