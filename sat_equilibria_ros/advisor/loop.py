# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The advisor's one decision loop: events in, decisions out, deterministic (no ROS).

The node (``ros/wiring.py``), the offline replay (``review/replay.py``) and the command line
drive this same loop, so that a replay of a recorded run makes the node's decisions again,
one by one.  It owns every rule that decides (``events`` for the types):

* the input gate (``state.AdvisorState``: frames, stamps, values, derived quantities) and
  failure isolation (a failing input dropped, the others kept; the target withdrawn);
* the rate limit, on the clock it is given: at most one solve per 1/``max_rate_hz``; an input
  inside that window is deferred to the next ``Tick`` that finds the period over — or that
  finds the clock where it stood when the solve was deferred (a paused or stepped ``/clock``:
  a decision never waits for a clock that does not move) —, except an input that
  invalidates the latched target (a cheap count check: its region's number of equilibria is
  not the latched one's, e.g. beyond the existence bound), which is decided at once;
* the target and its classification are one ``Decision``; the slower parts follow as
  ``ClassificationUpdate`` s of the same decision (``Continue``: boundary distance and
  margins, then the Monte Carlo confidence step by step) and never delay or contradict it;
  a newer decision makes an unfinished follow-up moot;
* staleness (torque or inertia not renewed for ``stale_timeout_s``: NO TARGET once),
  parameter changes (frames renamed: inputs in the old frame dropped; re-decided at once),
  clock jumps (ages and the rate limit re-based), the lifecycle and shutdown (NO TARGET);
* the counts and the health the node reports (received, rejected, superseded, solve
  failures, the age of the inputs behind the latest decision).

The control events' rules live in ``control``, the follow-ups' stages in ``follow_up`` and the
health status in ``health``; this module keeps the inputs and the decisions.
"""

from __future__ import annotations

from collections import Counter
import math
from typing import Any

import numpy as np

from . import control, follow_up
from .engine import Advice, AdvisorEngine, BOUNDARY_SEARCH, Level
from .events import (
    ClockJump,
    Continue,
    Decision,
    Event,
    Input,
    Inputs,
    Lifecycle,
    Output,
    ParametersChanged,
    Rejection,
    Shutdown,
    SolverFailure,
    Tick,
)
from .follow_up import FollowUp, MARKER_STILL_RAD
from .health import health_status, SHED_WARN_NS
from .lead_time import ForecastConfig, LeadTime
from .parameters import check_parameters, defaults, engine_config, NODE_NAME
from .state import AdvisorState
from ..core.regions import classify_batch
from ..errors import InputError

#: A rejected input is reported on /diagnostics at once, at most this often per topic (the
#: counts add up).
REJECTION_REPORT_PERIOD_NS = 100_000_000
#: Longest rejection reason kept (characters).
REASON_MAX = 300


class AdvisorLoop:
    """
    The decision loop (module docstring).

    ``params``: every parameter of ``advisor.parameters.PARAMETERS`` (defaults for the missing
    ones); ``InputError`` if they are not usable.  ``active``: a plain node is active from the
    start, a managed one on activate.
    """

    def __init__(
        self, params: dict[str, Any] | None = None, active: bool = True, node_name: str = NODE_NAME
    ) -> None:
        p: dict[str, Any] = dict(defaults())
        p.update(params or {})
        check_parameters(p)
        self.params = p
        self.node_name = node_name
        self.engine = AdvisorEngine(engine_config(p))
        self.lead = LeadTime(self.engine.config.forecast or ForecastConfig(enabled=False))
        self.state = AdvisorState(
            self.engine,
            str(p['body_frame_id']),
            str(p['orbital_frame_id']),
            future_tolerance_ns=int(float(p['future_stamp_tolerance_s']) * 1e9),
        )
        self.active = active
        self.received: Counter[str] = Counter()
        self.rejected: Counter[str] = Counter()
        self.superseded: Counter[str] = Counter()
        self.shed: Counter[str] = (
            Counter()
        )  # inputs a turn behind its inputs left out (events.TURN_MAX)
        self._shed_at_ns: int | None = None  # the clock when inputs were last shed
        self.solve_failures = 0
        self.last_rejection = ''
        self.decisions = 0
        self.last_advice: Advice | None = None  # the latest completed advice
        self.target_valid = False  # the latched target_attitude is a target (not NO TARGET)
        self.decision_age_ns: int | None = (
            None  # age of the oldest input behind the latest decision
        )
        self._latched_count: int | None = None
        self._latched_abc: np.ndarray | None = None  # the latched decision's a, b, c …
        self._latched_reach = 0.0  # … and how far they may move before a fold can be crossed
        self._pending = False
        self._deferred_at_ns: int | None = None  # clock reading when a solve was deferred
        self._last_solve_ns: int | None = None
        self._last_margin_ns: int | None = None
        self._stale_reported = False
        self._follow: FollowUp | None = None
        self._markers_shown: tuple[Any, np.ndarray] | None = None
        self._markers_ns: int | None = None
        self._last_rejection_report: dict[str, int] = {}
        self._topics: dict[str, str] = {}  # input kind → the topic it came on (names the reports)
        self._reuse_confidence = False
        self._label_shown = ''  # the lead time on the latched target marker

    # ------------------------------------------------------------------ queries
    def param(self, name: str) -> Any:
        return self.params[name]

    @property
    def period_ns(self) -> float:
        return 1e9 / float(self.params['max_rate_hz'])

    @property
    def wants_tick(self) -> bool:
        """
        Check whether a solve is deferred by the rate limit.

        If so, send a ``Tick`` one period from now.
        """
        return self._pending and self.active

    @property
    def wants_continue(self) -> bool:
        """Follow-up work of the latest decision remains (send ``Continue``)."""
        return self._follow is not None

    @property
    def idle(self) -> bool:
        return not (self._pending and self.active) and self._follow is None

    def stale_inputs(self, now_ns: int) -> list[str]:
        if not self.params['withdraw_when_stale']:
            return []
        return self.state.stale(now_ns, int(float(self.params['stale_timeout_s']) * 1e9))

    # ------------------------------------------------------------------ the loop
    def handle(self, event: Event) -> list[Output]:
        """Return the decisions that ``event`` makes, in the order they are to be published."""
        if isinstance(event, Input):
            return self._input(event)
        if isinstance(event, Inputs):
            return self._inputs(event)
        if isinstance(event, Tick):
            return self._tick(event.now_ns)
        if isinstance(event, Continue):
            return follow_up.advance(self, event)
        if isinstance(event, ParametersChanged):  # (the control events: advisor/control.py)
            return control.parameters_changed(self, event)
        if isinstance(event, ClockJump):
            return control.clock_jumped(self, event.now_ns)
        if isinstance(event, Lifecycle):
            return control.lifecycle(self, event)
        if isinstance(event, Shutdown):
            return control.shutdown(self, event)
        raise TypeError(f'not an advisor event: {event!r}')

    @staticmethod
    def check(proposed: dict[str, Any]) -> None:
        """``InputError`` unless the parameters ``proposed`` (all of them) are usable together."""
        check_parameters(proposed)
        engine_config(proposed)

    # ------------------------------------------------------------------ inputs
    def _input(self, ev: Input) -> list[Output]:
        out, changed = self._offer(ev)
        if changed:
            invalidates = (
                ev.kind != 'attitude' and self._invalidates_latched()
            )  # (an attitude changes no region)
            out += self._maybe_decide(ev.arrival_ns, force=invalidates)
        return out

    def _inputs(self, batch: Inputs) -> list[Output]:
        """Every input of the batch through the gate, in order; then one decision (``Inputs``)."""
        out: list[Output] = []
        changed, last = False, None
        if batch.shed:
            topic = batch.topic or (
                batch.inputs[0].topic or batch.inputs[0].kind if batch.inputs else ''
            )
            self.received[topic] += batch.shed
            self.shed[topic] += batch.shed
            self._shed_at_ns = batch.inputs[-1].arrival_ns if batch.inputs else self._shed_at_ns
        for ev in batch.inputs:
            o, c = self._offer(ev)
            out += o
            changed |= c
            last = ev
        if last is None:
            return out
        if len(batch.inputs) > 1:
            self.superseded[last.topic or last.kind] += len(batch.inputs) - 1
        if changed:
            invalidates = last.kind != 'attitude' and self._invalidates_latched()
            out += self._maybe_decide(last.arrival_ns, force=invalidates)
        return out

    def _offer(self, ev: Input) -> tuple[list[Output], bool]:
        """
        Pass one input through the gate.

        Returns (rejections and drops, whether the advice must be redone).
        """
        topic = ev.topic or ev.kind
        self._topics[ev.kind] = topic
        self.received[topic] += 1
        if ev.superseded:
            self.superseded[topic] += ev.superseded
        out: list[Output] = []
        if ev.invalid is not None:
            return self._reject(topic, ev.invalid, ev.arrival_ns), False
        changed = False
        try:
            changed = self.state.offer(ev.kind, ev.value, ev.frame_id, ev.stamp_ns, ev.arrival_ns)
            if (
                ev.kind == 'disturbance_torque'
            ):  # accepted: the trend takes it (rejected ones never)
                self.lead.add(ev.stamp_ns / 1e9, self.state.torque.value)
        except (InputError, ValueError) as err:
            out += self._reject(topic, str(err), ev.arrival_ns)
        except Exception as err:  # never let one message take the loop down
            out += self._reject(topic, f'internal error: {err!r}', ev.arrival_ns)
        out += self._dropped(ev.arrival_ns)
        if changed:
            self._pending = True
        return out, changed

    def _invalidates_latched(self) -> bool:
        """
        Return a cheap check that the inputs in force no longer have the latched target's region.

        Its number of equilibria differs (e.g. the torque went beyond the existence bound).
        """
        if not self.target_valid or self._latched_count is None or not self.state.ready:
            return False
        if self.engine.config.environment is not None or self.state.rotor.value is not None:
            return False  # the gyrostat path has no cheap count: the rate limit holds
        sc = self.state.inertia.value
        try:
            if sc.equal_moments():
                return False
            abc = np.array(
                sc.dimensionless_torque(self.state.torque.value, self.engine.config.mean_motion)
            )
            if (
                self._latched_abc is not None
                and float(np.linalg.norm(abc - self._latched_abc)) < self._latched_reach
            ):
                # closer than the nearest fold was: the count cannot have changed (1-Lipschitz)
                return False
            count = int(classify_batch(abc[:1], abc[1:2], abc[2:])[0])
        except (ArithmeticError, ValueError):
            return True
        return count != self._latched_count

    def _dropped(self, now_ns: int) -> list[Output]:
        """
        Reject the inputs the state dropped, too.

        Those are the inputs never usable, failing the solver, or with renamed frames.
        """
        out: list[Output] = []
        for name, reason in self.state.take_dropped():
            out += self._reject(
                self._topics.get(name, name), f'dropped from the inputs in force: {reason}', now_ns
            )
        return out

    def _reject(self, topic: str, reason: str, now_ns: int) -> list[Output]:
        if len(reason) > REASON_MAX:  # (a hostile message must not fill /diagnostics and the log)
            reason = reason[:REASON_MAX] + f'… ({len(reason)} characters)'
        self.rejected[topic] += 1
        self.last_rejection = f'{topic}: {reason}'
        last = self._last_rejection_report.get(topic)
        report = last is None or not 0 <= now_ns - last < REJECTION_REPORT_PERIOD_NS
        if report:
            self._last_rejection_report[topic] = now_ns
        return [Rejection(topic, reason, sum(self.rejected.values()), report)]

    # ------------------------------------------------------------------ deciding
    def _maybe_decide(
        self, now_ns: int, force: bool = False, at_tick: bool = False
    ) -> list[Output]:
        if not self.active or not self._pending:
            return []  # (inactive: on activation)
        if self.stale_inputs(
            now_ns
        ):  # the next fresh torque or inertia decides; the tick withdraws
            self._pending = False
            self._deferred_at_ns = None
            return []
        last = self._last_solve_ns
        due = force or last is None or now_ns - last >= self.period_ns or now_ns < last
        if (
            not due
            and at_tick
            and self._deferred_at_ns is not None
            and now_ns == self._deferred_at_ns
        ):
            due = (
                True  # the clock has not moved since the last look: never wait for a paused clock
            )
        if not due:
            if self._deferred_at_ns is None or at_tick:
                self._deferred_at_ns = (
                    now_ns  # (a tick that finds the clock moved looks again at the next)
                )
            return []
        self._pending = False
        self._deferred_at_ns = None
        self._last_solve_ns = now_ns
        # the age of the freshest input behind the decision (its arrival to now): small while the
        # node keeps up, growing when it falls behind its inputs
        arrivals = [s.received_ns for s in self.state.slots.values() if s.received_ns is not None]
        self.decision_age_ns = now_ns - max(arrivals) if arrivals else None
        stamp = self.state.newest_stamp_ns
        try:
            advice = self.state.advise()
        except Exception as err:
            return self._solve_failed(err, stamp, now_ns)
        # the distance to the nearest fold is part of the verdict (WARN near one): with the
        # target
        try:
            advice = self.engine.complete(advice, margin=False, confidence=False)
        except (ArithmeticError, ValueError):
            pass  # (the follow-up tries again)
        self._stale_reported = False
        return [self._decide(advice, stamp)]

    def _decide(self, advice: Advice, stamp_ns: int) -> Decision:
        self.decisions += 1
        self.target_valid = advice.target_index is not None
        self._latched_count = advice.solution.count if self.target_valid else None
        abc = getattr(advice.solution, 'abc', None)
        # how far a, b, c may move before the count check is worth its cost: a quarter of the
        # distance to the nearest fold (regions.boundary_distance: first-order fold projection and
        # shells of doubling radius — so d/2 had no count change in 512 directions; a quarter
        # leaves a margin); the rate limit decides within one period in any case
        d = advice.boundary_distance
        self._latched_abc = None if abc is None or math.isnan(d) else np.array(abc)
        self._latched_reach = 0.25 * min(d, BOUNDARY_SEARCH) if not math.isnan(d) else 0.0
        self._follow = FollowUp(self.decisions, stamp_ns, advice)
        values = {
            **advice.values(),
            'stamp_ns': str(int(stamp_ns)),
            'decision': str(self.decisions),
        }
        return Decision(self.decisions, stamp_ns, advice, advice.level, advice.message, values)

    def _withdraw(
        self, stamp_ns: int, level: Level, message: str, values: dict[str, str], why: str
    ) -> Decision:
        """NO TARGET and a classification saying why."""
        self.decisions += 1
        self._follow = None
        self.target_valid = False
        self._latched_count = None
        self._latched_abc = None
        self._markers_shown = None
        values = {**values, 'stamp_ns': str(int(stamp_ns)), 'decision': str(self.decisions)}
        return Decision(self.decisions, stamp_ns, None, level, message, values, why)

    def _solve_failed(self, err: Exception, stamp_ns: int, now_ns: int) -> list[Output]:
        """
        Handle a solver failure.

        ERROR in the classification and as a ``solver`` status, the target withdrawn, and the
        inputs of the last successful solve restored (the failing input never becomes the
        state); the inputs left are decided one rate period later.
        """
        self.solve_failures += 1
        what = f'solver failed ({type(err).__name__}: {str(err)[:REASON_MAX]})'
        dropped = self.state.isolate_failure(err)
        decision = self._withdraw(
            stamp_ns,
            Level.ERROR,
            f'{what}; target withdrawn; {", ".join(dropped) or "nothing"} dropped',
            {
                'status': 'solver_failed',
                'events': 'target_withdrawn',
                'error': str(err)[:REASON_MAX],
                'dropped_inputs': ','.join(dropped),
            },
            'solver_failed',
        )
        out: list[Output] = [decision, SolverFailure(f'{what}; target withdrawn', tuple(dropped))]
        out += self._dropped(now_ns)
        if self.state.ready:
            self._pending = True
            self._deferred_at_ns = None
        return out

    # ------------------------------------------------------------------ ticks and follow-ups
    def _tick(self, now_ns: int) -> list[Output]:
        out = self._withdraw_if_stale(now_ns)
        return out + self._maybe_decide(now_ns, at_tick=True)

    def _withdraw_if_stale(self, now_ns: int) -> list[Output]:
        """
        Withdraw the target while the torque or the inertia is stale.

        NO TARGET (once) and a STALE classification.
        """
        if not self.active or not self.state.ready or self._stale_reported:
            return []
        stale = self.stale_inputs(now_ns)
        if not stale:
            return []
        self._stale_reported = True
        timeout = float(self.params['stale_timeout_s'])
        message = (
            f'inputs stale ({", ".join(stale)} older than stale_timeout_s = {timeout:g} s):'
            ' target withdrawn'
        )
        values = dict(self.last_advice.values()) if self.last_advice is not None else {}
        values.update(
            {
                'status': 'stale',
                'events': 'target_withdrawn',
                'target_index': '',
                'target_angle_deg': '',
                'stale_inputs': ','.join(stale),
            }
        )
        return [self._withdraw(self.state.newest_stamp_ns, Level.STALE, message, values, 'stale')]

    # ------------------------------------------------------------------ health
    def health(
        self, now_ns: int, lost: dict[str, int] | None = None, clock_problem: str = ''
    ) -> tuple[int, str, dict[str, str]]:
        """
        (level 0 OK / 1 WARN, message, key/values) of the node's ``health`` status.

        ``advisor.health.health_status``: input ages, the counts, the age of the inputs behind
        the latest decision.
        """
        return health_status(self, now_ns, lost, clock_problem)


__all__ = [
    'MARKER_STILL_RAD',
    'REASON_MAX',
    'REJECTION_REPORT_PERIOD_NS',
    'SHED_WARN_NS',
    'AdvisorLoop',
]
