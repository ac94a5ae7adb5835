# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The node's ``health`` status, from the decision loop's counts and clock (``AdvisorLoop.health``).

Input ages, received / rejected / superseded / lost / shed counts, solve failures, clock jumps,
and the age of the inputs behind the latest decision; WARN when that age exceeds three rate
periods, for ``SHED_WARN_NS`` after inputs were shed, for stale or lost inputs and for a clock
problem the caller names.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .events import TURN_MAX

if TYPE_CHECKING:
    from .loop import AdvisorLoop

#: Health WARNs for this long (ns of the loop's clock) after inputs were shed
#: (``events.TURN_MAX``).
SHED_WARN_NS = 10_000_000_000


def health_status(
    loop: AdvisorLoop, now_ns: int, lost: dict[str, int] | None = None, clock_problem: str = ''
) -> tuple[int, str, dict[str, str]]:
    """
    (level 0 OK / 1 WARN, message, key/values) of the node's ``health`` status.

    Input ages, received / rejected / superseded / lost / shed counts, solve failures, clock
    jumps, and the age of the inputs behind the latest decision (WARN when it exceeds three
    rate periods, and for ``SHED_WARN_NS`` after inputs were shed).
    """
    st = loop.state
    lost = lost or {}
    stale = st.stale(now_ns, int(float(loop.params['stale_timeout_s']) * 1e9))
    values = {
        f'{name}_age_s': 'never'
        if slot.received_ns is None
        else f'{(now_ns - slot.received_ns) / 1e9:.3f}'
        for name, slot in st.slots.items()
    }
    values.update({f'rejected:{t}': str(n) for t, n in sorted(loop.rejected.items())})
    values['rejected_total'] = str(sum(loop.rejected.values()))
    values['last_rejection'] = loop.last_rejection
    values.update({f'received:{t}': str(n) for t, n in sorted(loop.received.items())})
    values.update({f'superseded:{t}': str(n) for t, n in sorted(loop.superseded.items())})
    values['superseded_total'] = str(sum(loop.superseded.values()))
    values.update({f'lost:{t}': str(n) for t, n in sorted(lost.items())})
    values['lost_total'] = str(sum(lost.values()))
    values.update({f'shed:{t}': str(n) for t, n in sorted(loop.shed.items())})
    values['shed_total'] = str(sum(loop.shed.values()))
    values['solve_failures'] = str(loop.solve_failures)
    values['clock_jumps_back'] = str(st.time_jumps)
    values['target_valid'] = str(loop.target_valid).lower()
    values['active'] = str(loop.active).lower()
    values['decisions'] = str(loop.decisions)
    age = loop.decision_age_ns
    values['decision_input_age_s'] = '' if age is None else f'{age / 1e9:.3f}'
    if loop.last_advice is not None:
        values['solve_time_us'] = f'{loop.last_advice.solve_time_us:.1f}'
    problems = []
    if stale:
        problems.append(f'stale or missing: {", ".join(stale)}')
    if sum(lost.values()):
        problems.append(f'{sum(lost.values())} inputs lost before reaching the node')
    shed_ago = None if loop._shed_at_ns is None else now_ns - loop._shed_at_ns
    if shed_ago is not None and shed_ago < SHED_WARN_NS:
        problems.append(
            f'inputs shed {max(0, shed_ago) / 1e9:.1f} s ago (the node fell behind its inputs'
            f' and took the newest {TURN_MAX} of a topic per turn;'
            f' {sum(loop.shed.values())} in all)'
        )
    limit = max(0.2e9, 3.0 * loop.period_ns)
    if age is not None and age > limit:
        problems.append(
            f'the latest decision used inputs {age / 1e9:.3f} s old'
            f' (more than {limit / 1e9:.3g} s: the node falls behind its inputs)'
        )
    if clock_problem:
        problems.append(clock_problem)
    return (
        (1 if problems else 0),
        ('; '.join(problems) if problems else 'inputs fresh'),
        values,
    )


__all__ = ['SHED_WARN_NS', 'health_status']
