# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
What ``solve`` prints.

The JSON records and the readable table (frames and units in ``cli/__init__.py``).
"""

from __future__ import annotations

import json
import math
from typing import TextIO

import numpy as np

from ..core.solve import EquilibriumSet
from ..core.solve.dimensional import DimensionalSolution


def emit(
    record: dict,
    out: TextIO,
    as_json: bool,
    eq: EquilibriumSet,
    header: str,
    verdicts: list[str] | None = None,
    empty: str = 'no equilibria',
) -> None:
    """Write the record as JSON, or the header and the table (``empty``: an empty table's text)."""
    if as_json:
        json.dump(record, out)
        out.write('\n')
    else:
        out.write(header + '\n')
        out.write((format_table(eq, verdicts) if eq.count else empty) + '\n')


def equilibrium_record(
    eq: EquilibriumSet, quaternions: np.ndarray | None = None, angles: np.ndarray | None = None
) -> dict:
    """
    Return the JSON object of one solve.

    It holds a, b, c, the count and the equilibria with their attitudes.
    """
    q = eq.quaternions_xyzw if quaternions is None else quaternions
    pyr = eq.pitch_yaw_roll if angles is None else angles
    deg = np.degrees(pyr)
    return {
        'a': eq.a,
        'b': eq.b,
        'c': eq.c,
        'count': eq.count,
        'frame': eq.frame,
        'equilibria': [
            {
                'dcm': eq.dcm[i].tolist(),
                'quaternion_xyzw': q[i].tolist(),
                'pitch_yaw_roll_deg': deg[i].tolist(),
                'residual': float(eq.residual[i]),
                'degenerate': bool(eq.degenerate[i]),
            }
            for i in range(eq.count)
        ],
    }


def dimensional_record(sol: DimensionalSolution) -> dict:
    eq = sol.equilibria
    record = equilibrium_record(eq)
    a, b, c = sol.abc if sol.abc is not None else (None, None, None)
    record.update(
        {
            'a': a,
            'b': b,
            'c': c,
            'count': sol.count,
            'status': sol.status.value,
            'message': sol.message,
            'principal_moments': sol.spacecraft.principal_moments.tolist(),
            'body_from_principal': sol.spacecraft.body_from_principal.tolist(),
            'torque_body_nm': sol.torque_body.tolist(),
            'mean_motion': sol.mean_motion,
        }
    )
    for item, res in zip(record['equilibria'], sol.torque_residual):
        item['torque_residual_nm'] = float(res)
    return record


def dimensional_header(sol: DimensionalSolution) -> str:
    A, B, C = sol.spacecraft.principal_moments
    lines = [
        f'principal moments A, B, C = {A:.6g}, {B:.6g}, {C:.6g} kg·m²;'
        f'  ω0 = {sol.mean_motion:.6g} rad/s'
    ]
    if sol.abc is not None:
        lines.append('a = {:.6g}, b = {:.6g}, c = {:.6g}'.format(*sol.abc))
    lines.append(f'{sol.status.value}: {sol.message}  (attitudes of the body frame)')
    return '\n'.join(lines)


def format_table(eq: EquilibriumSet, verdicts: list[str] | None = None) -> str:
    """
    Format the equilibria as a readable table.

    Columns: quaternion, pitch/yaw/roll in degrees, residual, flags (degenerate, verdict).
    """
    if eq.count == 0:
        return 'no equilibria'
    q, deg = eq.quaternions_xyzw, np.degrees(eq.pitch_yaw_roll)
    rows = [
        f'{"#":>3}  {"qx":>9} {"qy":>9} {"qz":>9} {"qw":>9}   '
        f'{"pitch":>8} {"yaw":>8} {"roll":>8}   '
        f'{"residual":>9}  flag'
    ]
    for i in range(eq.count):
        flag = ' '.join(
            f
            for f in (
                'degenerate' if eq.degenerate[i] else '',
                verdicts[i] if verdicts and i < len(verdicts) else '',
            )
            if f
        )
        rows.append(
            f'{i:>3}  {q[i, 0]:9.5f} {q[i, 1]:9.5f} {q[i, 2]:9.5f} {q[i, 3]:9.5f}   '
            f'{deg[i, 0]:8.3f} {deg[i, 1]:8.3f} {deg[i, 2]:8.3f}   {eq.residual[i]:9.2e}  {flag}'
        )
    return '\n'.join(rows)


def add_stability(
    record: dict, sol: DimensionalSolution, damping: float, attitude: np.ndarray | None
) -> tuple[list[str], str]:
    """
    Add to ``record`` the stability of each isolated equilibrium and the target.

    The target is the one a node would advise (the engine's ``first_target``).
    """
    from ..advisor.engine import AdvisorEngine, EngineConfig
    from ..core.margins import equilibrium_margin

    engine = AdvisorEngine(EngineConfig(mean_motion=sol.mean_motion, damping=damping))
    _, batch, index, angle = engine.first_target(sol, attitude)
    for i, (item, res) in enumerate(zip(record['equilibria'], batch.results())):
        item['margin'] = equilibrium_margin(sol, i, damping, res.max_real_part).as_dict()
        item['stability'] = res.to_dict()
    record.update(
        {
            'damping_nms': damping,
            'stable_count': int(batch.stable_mask.sum()),
            'target_index': index,
            'target_angle_deg': None if index is None else math.degrees(angle),
            'target_reference': 'attitude' if attitude is not None else 'identity',
        }
    )
    if index is None:
        line = f'damping {damping:g} N·m·s: no asymptotically stable equilibrium — no target'
    else:
        line = (
            f'damping {damping:g} N·m·s: {record["stable_count"]} asymptotically stable;'
            f' target #{index}, '
            f'{math.degrees(angle):.3f}° from the {record["target_reference"]}'
        )
    return [v.value for v in batch.verdicts], line
