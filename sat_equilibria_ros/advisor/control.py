# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The decision loop's control events: parameter changes, clock jumps, the lifecycle, shutdown.

Each takes the loop (``AdvisorLoop``, whose state it changes) and returns its outputs; the loop's
``handle`` dispatches them here.  Parameters: the engine's configuration, the frames (inputs given
in a frame that was renamed are dropped), then a decision at once on what is in force.  A clock
that went back or changed kind: ages and the rate limit re-based.  Deactivate and shutdown: NO
TARGET while the publishers still publish.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .engine import Level
from .events import Lifecycle, Output, ParametersChanged, Shutdown
from .lead_time import ForecastConfig, LeadTime
from .parameters import engine_config

if TYPE_CHECKING:
    from .loop import AdvisorLoop


def parameters_changed(loop: AdvisorLoop, ev: ParametersChanged) -> list[Output]:
    """
    Apply accepted values.

    The engine's configuration, the frames (inputs given in a frame that was renamed are
    dropped), then re-decide at once what is in force.
    """
    ours = {k: v for k, v in ev.values.items() if k in loop.params}
    if not ours:
        return []
    trial = {**loop.params, **ours}
    loop.check(trial)
    loop.params = trial
    loop.engine.reconfigure(engine_config(trial))
    fc = loop.engine.config.forecast or ForecastConfig(enabled=False)
    if fc.window_s != loop.lead.config.window_s:
        loop.lead = LeadTime(fc)
    else:
        loop.lead.config = fc
    loop._last_margin_ns = None
    st = loop.state
    if str(trial['body_frame_id']) != st.body_frame_id:
        st.body_frame_id = str(trial['body_frame_id'])
        st.drop_body_frame_inputs(
            f'body_frame_id changed to {st.body_frame_id!r}: given in the old frame'
        )
        loop.lead.reset()
    if str(trial['orbital_frame_id']) != st.orbital_frame_id:
        st.orbital_frame_id = str(trial['orbital_frame_id'])
        st.drop_attitude(
            f'orbital_frame_id changed to {st.orbital_frame_id!r}: given in the old frame'
        )
    st.future_tolerance_ns = int(float(trial['future_stamp_tolerance_s']) * 1e9)
    dropped = st.take_dropped()
    out: list[Output] = []
    for name, reason in dropped:
        out += loop._reject(
            loop._topics.get(name, name),
            f'dropped from the inputs in force: {reason}',
            ev.now_ns,
        )
    if st.ready:
        loop._pending = True
        out += loop._maybe_decide(ev.now_ns, force=True)
    elif dropped and loop.target_valid and loop.active:
        names = ', '.join(n for n, _ in dropped)
        out.append(
            loop._withdraw(
                st.newest_stamp_ns,
                Level.ERROR,
                f'inputs dropped ({names}): no target',
                {'status': 'inputs_dropped', 'events': 'target_withdrawn'},
                'inputs_dropped',
            )
        )
    return out


def clock_jumped(loop: AdvisorLoop, now_ns: int) -> list[Output]:
    """
    Re-base on a clock that went back or changed kind.

    Ages and the rate limit re-based on the new clock (nothing waits for time to return); a
    deferred solve is decided at once.
    """
    if loop._shed_at_ns is not None:  # (health's "inputs shed … s ago" on the new clock)
        loop._shed_at_ns = min(loop._shed_at_ns, now_ns)
    loop.state.clock_jumped_back(now_ns)
    loop.lead.reset()
    loop._last_solve_ns = None
    loop._last_margin_ns = None
    loop._deferred_at_ns = None
    loop._last_rejection_report = {}
    return loop._maybe_decide(now_ns, force=True) if loop._pending else []


def lifecycle(loop: AdvisorLoop, ev: Lifecycle) -> list[Output]:
    if ev.transition == 'activate':
        loop.active = True
        if loop.state.ready:
            loop._pending = True
            return loop._maybe_decide(ev.now_ns, force=True)
        return []
    if ev.transition == 'deactivate':
        out: list[Output] = []
        if loop.state.ready and loop.active:  # withdraw while the publishers still publish
            out.append(
                loop._withdraw(
                    loop.state.newest_stamp_ns,
                    Level.WARN,
                    'advisor inactive (lifecycle): no target',
                    {'status': 'inactive', 'events': 'target_withdrawn'},
                    'inactive',
                )
            )
        loop.active = False
        loop._follow = None
        return out
    raise ValueError(f'unknown lifecycle transition {ev.transition!r}')


def shutdown(loop: AdvisorLoop, ev: Shutdown) -> list[Output]:
    if not loop.active or not loop.state.ready:
        return []
    out: list[Output] = [
        loop._withdraw(
            loop.state.newest_stamp_ns,
            Level.WARN,
            ev.reason,
            {'status': 'shutdown', 'events': 'target_withdrawn'},
            'shutdown',
        )
    ]
    loop.active = False
    return out


__all__ = ['clock_jumped', 'lifecycle', 'parameters_changed', 'shutdown']
