# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
advisor/loop.py without ROS.

The decision rules, the three timing holes of issue 18, and determinism (the same events give the
same decisions).
"""

from __future__ import annotations

import numpy as np
from sat_equilibria_ros.advisor.engine import Level
from sat_equilibria_ros.advisor.events import (
    ClassificationUpdate,
    ClockJump,
    Continue,
    Decision,
    Input,
    Lifecycle,
    ParametersChanged,
    Rejection,
    Shutdown,
    Tick,
)
from sat_equilibria_ros.advisor.loop import AdvisorLoop

S = 1_000_000_000
W0 = 1.1e-3
J = np.diag([12.0, 10.0, 6.0])
T = np.array([1e-7, 0.0, 0.0])
BEYOND = np.array([1e-3, 1e-3, 1e-3])  # far beyond the existence bound: no equilibrium


def loop(**params) -> AdvisorLoop:
    return AdvisorLoop({'orbit.mean_motion': W0, 'damping': 0.01, 'max_rate_hz': 10.0, **params})


def torque(value, t: float, arrival: float | None = None, frame: str = 'base_link') -> Input:
    return Input(
        'disturbance_torque',
        np.asarray(value, float),
        frame,
        int(t * S),
        int((t if arrival is None else arrival) * S),
        '/disturbance_torque',
    )


def inertia(value, t: float) -> Input:
    return Input(
        'inertia', np.asarray(value, float), 'base_link', int(t * S), int(t * S), '/inertia'
    )


def decisions(outputs) -> list[Decision]:
    return [o for o in outputs if isinstance(o, Decision)]


def started(lp: AdvisorLoop, t: float = 1.0) -> Decision:
    lp.handle(inertia(J, t))
    (d,) = decisions(lp.handle(torque(T, t)))
    return d


def test_the_first_inputs_make_one_decision_with_its_classification():
    lp = loop()
    d = started(lp)
    assert d.has_target and d.level is Level.OK and d.values['equilibria_count'] == '24'
    assert d.values['decision'] == '1' and d.values['stamp_ns'] == str(S)
    (u,) = lp.handle(Continue(S))
    assert isinstance(u, ClassificationUpdate) and u.seq == d.seq and u.advice.margin is not None
    assert lp.handle(Continue(S)) == []  # the forecast: one torque is no trend — nothing to add
    assert lp.idle


def test_rate_limit_defers_and_a_tick_after_the_period_decides():
    lp = loop()
    started(lp)
    assert lp.handle(torque(T * 1.01, 1.02)) == [] and lp.wants_tick
    assert (
        decisions(lp.handle(Tick(int(1.05 * S)))) == []
    )  # the clock moved, the period is not over
    (d,) = decisions(lp.handle(Tick(int(1.11 * S))))
    assert d.stamp_ns == int(1.02 * S) and not lp.wants_tick


def test_hole_1_a_paused_clock_never_holds_a_deferred_decision():
    """
    use_sim_time with /clock paused.

    An input inside the rate window is decided at the next tick that finds the clock where it stood
    — not never (issue 18: 8 s with the old target).
    """
    lp2 = loop()
    started(lp2, 1.0)
    assert lp2.handle(torque(T * 1.01, 1.0)) == []  # same clock reading: deferred
    (d,) = decisions(lp2.handle(Tick(S)))  # the clock has not moved: decided now
    assert d.has_target


def test_hole_2_the_classification_is_the_targets_and_the_confidence_an_update():
    """
    With the Monte Carlo on, the target's own classification comes with it.

    The confidence follows as an update of the same decision and a newer decision makes it moot.
    """
    lp = loop(
        **{
            'uncertainty.torque_sigma_x_nm': 2e-8,
            'uncertainty.samples': 500,
            'uncertainty.budget_ms': 5000.0,
        }
    )
    d = started(lp)
    latched_target, latched_class = d.seq, d.seq
    (u1,) = lp.handle(Continue(S))  # margins
    assert u1.seq == d.seq and lp.wants_continue  # the confidence still to come
    d2 = decisions(lp.handle(torque(T * 1.2, 2.0)))[0]  # a newer decision before the confidence
    latched_target = latched_class = d2.seq
    for _ in range(200):
        outs = lp.handle(Continue(2 * S, steps=1))
        for o in outs:
            assert (
                isinstance(o, ClassificationUpdate) and o.seq == latched_target
            )  # never an older decision's
            latched_class = o.seq
        if not lp.wants_continue:
            break
    assert latched_class == latched_target and not lp.wants_continue
    assert o.values['p_target_stable'] != ''  # the confidence arrived, as an update


def test_hole_3_an_input_that_invalidates_the_target_is_decided_at_once():
    """Inside the rate window, a torque beyond the existence bound withdraws the target at once."""
    lp = loop()
    started(lp)
    (d,) = decisions(lp.handle(torque(BEYOND, 1.01)))
    assert not d.has_target and d.values['equilibria_count'] == '0'
    # an ordinary change inside the window is still rate limited
    lp2 = loop()
    started(lp2)
    assert decisions(lp2.handle(torque(T * 1.01, 1.01))) == []


def test_rejections_are_counted_and_keep_the_last_good_state():
    lp = loop()
    started(lp)
    outs = lp.handle(torque([np.nan, 0, 0], 2.0)) + lp.handle(torque(T, 2.05, frame='map'))
    outs += lp.handle(
        Input(
            'disturbance_torque', None, '', 0, 3 * S, '/disturbance_torque', invalid='undecodable'
        )
    )
    outs += lp.handle(
        torque(T, 1e6, arrival=3.0)
    )  # far in the future of the clock (2 s tolerance)
    assert [type(o) for o in outs] == [Rejection] * 4 and lp.rejected['/disturbance_torque'] == 4
    np.testing.assert_array_equal(lp.state.torque.value, T)
    assert outs[0].report and not outs[1].report  # throttled per topic (100 ms on the loop clock)


def test_staleness_withdraws_once_and_a_fresh_input_decides_again():
    lp = loop(stale_timeout_s=5.0)
    started(lp)
    lp.handle(Continue(S))
    (d,) = decisions(lp.handle(Tick(7 * S)))
    assert d.why == 'stale' and d.level is Level.STALE and not d.has_target
    assert lp.handle(Tick(8 * S)) == []  # once
    lp.handle(inertia(J, 9.0))
    (d2,) = decisions(lp.handle(torque(T, 9.0)))
    assert d2.has_target


def test_a_frame_rename_drops_the_inputs_in_the_old_frame_and_withdraws():
    lp = loop()
    started(lp)
    outs = lp.handle(ParametersChanged({'body_frame_id': 'body'}, 2 * S))
    rejected = [o.topic for o in outs if isinstance(o, Rejection)]
    assert sorted(rejected) == ['/disturbance_torque', '/inertia']
    (d,) = decisions(outs)
    assert d.why == 'inputs_dropped' and not d.has_target
    (r,) = lp.handle(torque(T, 3.0))  # still in the old frame: rejected
    assert isinstance(r, Rejection) and 'body_frame_id' in r.reason
    lp.handle(Input('inertia', J, 'body', 4 * S, 4 * S, '/inertia'))
    (d2,) = decisions(lp.handle(torque(T, 4.0, frame='body')))
    assert d2.has_target


def test_a_parameter_change_is_decided_at_once_inside_the_window():
    lp = loop()
    started(lp)
    (d,) = decisions(lp.handle(ParametersChanged({'damping': 0.0}, int(1.01 * S))))
    assert not d.has_target and 'no stable equilibrium' in d.message


def test_a_clock_jump_back_rebases_and_decides_a_deferred_input():
    lp = loop()
    started(lp, 100.0)
    assert lp.handle(torque(T * 1.01, 100.01)) == []
    (d,) = decisions(lp.handle(ClockJump(5 * S)))
    assert d.has_target and lp.state.time_jumps == 1


def test_lifecycle_and_shutdown_withdraw():
    lp = AdvisorLoop({'orbit.mean_motion': W0, 'damping': 0.01}, active=False)
    lp.handle(inertia(J, 1.0))
    assert lp.handle(torque(T, 1.0)) == []  # inactive: taken, not decided
    (d,) = decisions(lp.handle(Lifecycle('activate', S)))
    assert d.has_target
    (w,) = decisions(lp.handle(Lifecycle('deactivate', 2 * S)))
    assert w.why == 'inactive' and not w.has_target
    (d2,) = decisions(lp.handle(Lifecycle('activate', 3 * S)))
    (s,) = decisions(lp.handle(Shutdown(4 * S)))
    assert d2.has_target and s.why == 'shutdown' and not s.has_target and not lp.active


def test_health_reports_the_age_of_the_inputs_behind_the_decision():
    lp = loop()
    started(lp)
    lp.handle(torque(T * 1.01, 1.01))
    lp.handle(Tick(int(1.5 * S)))
    level, message, values = lp.health(int(1.5 * S))
    assert values['decision_input_age_s'] == '0.490' and level == 1 and 'falls behind' in message
    assert values['decisions'] == '2'


def test_the_same_events_give_the_same_decisions():
    rng = np.random.default_rng(4)
    events = [inertia(J, 1.0)]
    t = 1.0
    for _ in range(120):
        t += float(rng.uniform(0.001, 0.2))
        r = rng.random()
        if r < 0.6:
            events.append(
                torque(T * rng.uniform(0.5, 80.0) * np.array([1.0, rng.uniform(-1, 1), 0.3]), t)
            )
        elif r < 0.7:
            events.append(torque([np.nan, 0, 0], t))
        elif r < 0.8:
            events.append(Tick(int(t * S)))
        elif r < 0.9:
            events.append(Continue(int(t * S), steps=None))
        else:
            events.append(
                ParametersChanged({'damping': float(rng.choice([0.0, 0.01, 0.05]))}, int(t * S))
            )

    def run() -> list[tuple]:
        lp = loop()
        out = []
        for ev in events:
            for o in lp.handle(ev):
                if isinstance(o, Decision | ClassificationUpdate):
                    v = {
                        k: x
                        for k, x in o.values.items()
                        if k not in ('solve_time_us', 'uncertainty_ms')
                    }
                    out.append(
                        (
                            type(o).__name__,
                            o.seq,
                            o.stamp_ns,
                            int(o.level),
                            tuple(sorted(v.items())),
                        )
                    )
                else:
                    out.append((type(o).__name__, getattr(o, 'topic', ''), getattr(o, 'total', 0)))
        return out

    first, second = run(), run()
    assert first == second and sum(1 for o in first if o[0] == 'Decision') > 10


def test_the_lead_time_follows_the_target_and_warns_before_the_loss():
    """
    A torque ramp along body x towards the single-axis fold a = −3/2 (seed 000 §2).

    The decision's follow-up carries time_to_region_change_s, and the forecast made from the trend
    of the accepted torques matches the ramp's own crossing time; a rejected torque does not move
    it; within forecast.warn_s of losing the target the classification WARNs.
    """
    from sat_equilibria_ros.core.model import Spacecraft

    sc = Spacecraft(J)
    scale = (
        W0 * W0 * (sc.principal_moments[2] - sc.principal_moments[1])
    )  # a = T_x / (ω0² (C − B))
    rate = 1e-4 * scale  # da/dt = 1e-4 per s
    lp = loop(
        **{
            'forecast.warn_s': 1e9,
            'forecast.period_s': 0.0,
            'stale_timeout_s': 0.0,
            'forecast.budget_ms': 30_000.0,
        }
    )  # (a busy machine must not cut the search short)
    lp.handle(inertia(J, 0.0))
    last = None
    for k in range(30):
        t = 10.0 * k
        outs = lp.handle(torque([rate * t, 0.0, 0.0], t))
        if k == 15:
            outs += lp.handle(
                torque([np.nan, 0.0, 0.0], t + 1.0)
            )  # rejected: the trend never sees it
        outs += lp.handle(Tick(int((t + 5.0) * S)))
        while lp.wants_continue:
            outs += lp.handle(Continue(int((t + 5.0) * S), steps=None))
        last = [o for o in outs if isinstance(o, ClassificationUpdate)] or last
    v = last[-1].values
    a_now = rate * 290.0 / scale
    # the first region change along +a from a_now: a = 1/2 (24 → 16) if a_now < 1/2 (regions.py)
    expected = (0.5 - a_now) / 1e-4 if a_now < 0.5 else (1.5 - a_now) / 1e-4
    assert (
        v['time_to_region_change_s'] != ''
        and abs(float(v['time_to_region_change_s']) - expected) < 1e-6 * expected
    )
    assert last[-1].level is Level.WARN and 'forecast to' in last[-1].message


def test_a_rejected_newest_input_does_not_hide_a_valid_one_queued_before_it():
    """
    Review of issue 18.

    One turn brings a torque beyond the existence bound, then a NaN one; both go through the gate,
    the valid one is in force and decided at once.
    """
    from sat_equilibria_ros.advisor.events import Inputs

    lp = loop()
    started(lp)
    outs = lp.handle(Inputs((torque(BEYOND, 1.01), torque([np.nan, 0, 0], 1.01))))
    (d,) = decisions(outs)
    assert not d.has_target and [type(o) for o in outs].count(Rejection) == 1
    np.testing.assert_array_equal(lp.state.torque.value, BEYOND)
    assert lp.superseded['/disturbance_torque'] == 1 and lp.rejected['/disturbance_torque'] == 1


def test_a_clock_that_stepped_once_and_paused_does_not_hold_a_deferred_solve():
    lp = loop()
    started(lp, 1.0)
    assert lp.handle(torque(T * 1.01, 1.0)) == []  # deferred at 1.00 s
    assert decisions(lp.handle(Tick(int(1.01 * S)))) == []  # the clock moved: not yet due
    (d,) = decisions(lp.handle(Tick(int(1.01 * S))))  # paused at 1.01 s: decided
    assert d.has_target


def test_a_turn_behind_its_inputs_sheds_the_oldest_and_health_says_so_for_a_while():
    """
    A turn with more than ``TURN_MAX`` inputs of a topic (a node that fell behind).

    The newest ``TURN_MAX`` go through the gate, the older ones are shed — counted as received and
    shed, never gated (a NaN among them is no rejection) nor decided on; health WARNs for
    ``SHED_WARN_NS`` after, then is OK again; ``newest`` is the one rule for node and replay.
    """
    from sat_equilibria_ros.advisor.events import Inputs, newest, TURN_MAX
    from sat_equilibria_ros.advisor.loop import SHED_WARN_NS

    lp = loop()
    started(lp)
    turn = [
        torque([np.nan, 0, 0] if k < 5 else T * (1 + 1e-3 * k), 2.0 + 1e-4 * k, arrival=2.1)
        for k in range(TURN_MAX + 40)
    ]
    kept, shed = newest(turn)
    assert (
        shed == 40 and list(kept) == turn[40:] and newest(turn[:TURN_MAX]) == (turn[:TURN_MAX], 0)
    )
    outs = lp.handle(Inputs(tuple(kept), shed=shed, topic='/disturbance_torque'))
    (d,) = decisions(outs)
    np.testing.assert_array_equal(lp.state.torque.value, turn[-1].value)
    assert lp.rejected['/disturbance_torque'] == 0 and not [
        o for o in outs if isinstance(o, Rejection)
    ]
    assert (
        lp.shed['/disturbance_torque'] == 40
        and lp.received['/disturbance_torque'] == 1 + TURN_MAX + 40
    )
    assert lp.superseded['/disturbance_torque'] == TURN_MAX - 1
    level, message, values = lp.health(int(2.1 * S) + SHED_WARN_NS // 2)
    assert level == 1 and 'inputs shed' in message and values['shed_total'] == '40'
    assert values['shed:/disturbance_torque'] == '40'
    level, message, values = lp.health(int(2.1 * S) + SHED_WARN_NS + 1)
    assert 'shed' not in message and values['shed_total'] == '40'
    # a clock that jumps back: the WARN counts from the jump, not from a time not yet come
    lp2 = loop()
    started(lp2)
    lp2.handle(Inputs(tuple(kept), shed=shed, topic='/disturbance_torque'))
    lp2.handle(ClockJump(int(0.5 * S)))
    level, message, _ = lp2.health(int(0.5 * S) + SHED_WARN_NS // 2)
    assert 'inputs shed 5.0 s ago' in message
    level, message, _ = lp2.health(int(0.5 * S) + SHED_WARN_NS + 1)
    assert 'shed' not in message
