# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The advisor's own statuses on /diagnostics.

``<node>: health`` (inputs: ages, received / rejected / lost counts, solve failures, clock jumps;
the clock) and ``<node>: recording`` (on, disabled, off or suspended and why). The classification
goes there too (wiring.py).
"""

from __future__ import annotations

import errno

from diagnostic_msgs.msg import DiagnosticStatus, KeyValue


def health_values(node, clock_problem: str) -> tuple[int, str, list[KeyValue]]:
    """(level 0 OK / 1 WARN, message, key/values) of the ``health`` status of an advisor."""
    st = node.state
    now = node._now_ns()
    stale = st.stale(now, int(node._param('stale_timeout_s') * 1e9))
    values = [
        KeyValue(
            key=f'{name}_age_s',
            value='never' if slot.received_ns is None else f'{(now - slot.received_ns) / 1e9:.3f}',
        )
        for name, slot in st.slots.items()
    ]
    values += [
        KeyValue(key=f'rejected:{t}', value=str(n)) for t, n in sorted(node.rejected.items())
    ]
    values.append(KeyValue(key='rejected_total', value=str(sum(node.rejected.values()))))
    values.append(KeyValue(key='last_rejection', value=node.last_rejection))
    values += [
        KeyValue(key=f'received:{t}', value=str(n)) for t, n in sorted(node.received.items())
    ]
    values += [KeyValue(key=f'lost:{t}', value=str(n)) for t, n in sorted(node.lost.items())]
    values.append(KeyValue(key='lost_total', value=str(sum(node.lost.values()))))
    values.append(KeyValue(key='solve_failures', value=str(node.solve_failures)))
    values.append(KeyValue(key='clock_jumps_back', value=str(st.time_jumps)))
    values.append(KeyValue(key='target_valid', value=str(node.target_valid).lower()))
    values.append(KeyValue(key='active', value=str(node.active).lower()))
    if node.last_advice is not None:
        values.append(KeyValue(key='solve_time_us', value=f'{node.last_advice.solve_time_us:.1f}'))
    problems = []
    if stale:
        problems.append(f'stale or missing: {", ".join(stale)}')
    if sum(node.lost.values()):
        problems.append(f'{sum(node.lost.values())} inputs lost before reaching the node')
    if clock_problem:
        problems.append(clock_problem)
    return (1 if problems else 0), ('; '.join(problems) if problems else 'inputs fresh'), values


def recording_status(node) -> DiagnosticStatus:
    """``<node>: recording``; retries a suspended recorder (it is called once a second)."""
    node.retry_recorder()
    rec = node.recorder
    if rec is None:
        if node.recording_error:
            return node._status(2, 'recording', node.recording_error)
        return node._status(0, 'recording', 'recording disabled (mcap.enabled false)')
    if rec.error is not None and rec.retryable and rec.resume():
        node.get_logger().warn(
            f'MCAP recording resumed in {rec.files[-1]} ({rec.dropped} messages not recorded)'
        )
    values = [
        KeyValue(key='bag', value=str(rec.directory)),
        KeyValue(key='files', value=','.join(map(str, rec.files))),
        KeyValue(key='not_recorded', value=str(rec.dropped)),
    ]
    if rec.error is not None:
        retry = (
            'retrying every second'
            if rec.retryable
            else 'it will not retry (fix the path and restart)'
        )
        code = errno.errorcode.get(rec.error.errno or 0, '')
        return node._status(
            2,
            'recording',
            f'recording suspended: {rec.error} {code}; {retry}; the last file is '
            f'readable up to its last flush (sat-equilibria recover)',
            values,
        )
    return node._status(
        0, 'recording', f'recording to {rec.files[-1]}' if rec.files else 'recording', values
    )


__all__ = ['DiagnosticStatus', 'health_values', 'recording_status']
