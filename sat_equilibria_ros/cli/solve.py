# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``sat-equilibria solve``.

Every equilibrium for one torque (dimensionless or of a spacecraft), a CSV sweep, or a gyrostat at
a libration point (seed 001).
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import cast, TextIO

import numpy as np

from .common import add_inertia_arguments, finite, gyrostat_environment, orbit_of, spacecraft_of
from .records import (
    add_stability,
    dimensional_header,
    dimensional_record,
    emit,
    equilibrium_record,
)
from ..core.attitude import dcm_from_quaternion_xyzw
from ..core.environment import MU_EARTH
from ..core.solve import solve, solve_dimensional, Status
from ..errors import UsageError


def add_arguments(sub) -> None:
    s = sub.add_parser(
        'solve',
        help='all equilibria for one torque, or a CSV sweep',
        description='All equilibria. Give --abc, or --abc-csv, or an inertia, a torque and an'
        ' orbit.',
    )
    src = s.add_mutually_exclusive_group(required=True)
    src.add_argument(
        '--abc',
        nargs=3,
        type=finite,
        metavar=('A', 'B', 'C'),
        help='dimensionless torque of seed 000 §2 (principal axes)',
    )
    src.add_argument(
        '--abc-csv',
        metavar='FILE',
        help="CSV with columns a,b,c ('-' = stdin); one result per row",
    )
    add_inertia_arguments(src)
    s.add_argument(
        '--torque', nargs=3, type=finite, metavar=('TX', 'TY', 'TZ'), help='body-frame torque, N·m'
    )
    rate = s.add_mutually_exclusive_group()
    rate.add_argument('--mean-motion', type=finite, metavar='W0', help='orbital rate ω0, rad/s')
    rate.add_argument(
        '--altitude',
        type=finite,
        metavar='H',
        help='circular orbit altitude above the equator radius, m',
    )
    s.add_argument(
        '--mu',
        type=finite,
        default=MU_EARTH,
        help='gravitational parameter, m³/s² (default: Earth)',
    )
    s.add_argument(
        '--rotor-momentum',
        nargs=3,
        type=finite,
        metavar=('HX', 'HY', 'HZ'),
        help='gyrostat: constant rotor momentum, N·m·s, body axes (seed 001; certified homotopy)',
    )
    s.add_argument(
        '--libration-point',
        choices=['L1', 'L2', 'L3', 'L4', 'L5'],
        help='centre of mass at this libration point of two primaries (seed 001) instead of a '
        "circular orbit about one body; --mean-motion is the primaries' orbital rate",
    )
    s.add_argument(
        '--mass-ratio',
        type=finite,
        default=None,
        metavar='MU',
        help="primaries' mass ratio μ = m2/(m1+m2) (default Earth–Moon 0.012150584)",
    )
    s.add_argument(
        '--damping',
        type=finite,
        metavar='D',
        help='scalar damper on the rate relative to the orbital frame, N·m·s (≥ 0): adds the '
        'stability of every equilibrium and the nearest stable target (dimensional entry)',
    )
    s.add_argument(
        '--attitude',
        nargs=4,
        type=finite,
        metavar=('QX', 'QY', 'QZ', 'QW'),
        help='current attitude, Hamilton x y z w, body → orbital (default: identity); with'
        ' --damping',
    )
    out = s.add_mutually_exclusive_group()
    out.add_argument('--json', action='store_true', help='one JSON object')
    out.add_argument(
        '--jsonl', action='store_true', help='one JSON object per line (with --abc-csv)'
    )


def run(args: argparse.Namespace, out: TextIO) -> int:
    dimensional = args.inertia is not None or args.inertia_tensor is not None
    gyrostat = args.rotor_momentum is not None or args.libration_point is not None
    if gyrostat:
        return _solve_gyrostat(args, out)
    if args.mass_ratio is not None:
        raise UsageError('--mass-ratio goes with --libration-point')
    if dimensional:
        if args.torque is None:
            raise UsageError('--inertia/--inertia-tensor needs --torque TX TY TZ')
        if args.mean_motion is None and args.altitude is None:
            raise UsageError('--inertia/--inertia-tensor needs --mean-motion W0 or --altitude H')
    elif args.torque is not None or args.mean_motion is not None or args.altitude is not None:
        raise UsageError(
            '--torque, --mean-motion and --altitude go with --inertia or --inertia-tensor, '
            'not with --abc/--abc-csv'
        )
    if args.jsonl and args.abc_csv is None:
        raise UsageError('--jsonl goes with --abc-csv (use --json for one result)')
    if args.damping is not None and not dimensional:
        raise UsageError(
            '--damping needs the spacecraft: use --inertia/--inertia-tensor with --torque '
            '(stability depends on the moments, not only on a, b, c)'
        )
    if args.damping is not None and args.damping < 0:
        raise UsageError('--damping must be ≥ 0 N·m·s')
    if args.attitude is not None and args.damping is None:
        raise UsageError(
            '--attitude goes with --damping (it selects the nearest stable equilibrium)'
        )
    if args.attitude is not None and not math.isclose(
        float(np.linalg.norm(args.attitude)), 1.0, abs_tol=1e-3
    ):
        raise UsageError('--attitude must be a unit quaternion (x y z w)')

    if args.abc_csv is not None:
        from .csv_rows import solve_csv

        return solve_csv(args.abc_csv, out, jsonl=args.jsonl)
    if args.abc is not None:
        eq = solve(*args.abc)
        record = equilibrium_record(eq)
        emit(
            record,
            out,
            args.json,
            eq,
            header=f'a = {eq.a:.6g}, b = {eq.b:.6g}, c = {eq.c:.6g}  (principal axes)',
        )
        return 0
    sc = spacecraft_of(args)
    orbit = orbit_of(args)
    sol = solve_dimensional(sc, cast(list[float], args.torque), orbit)  # (checked above: given)
    record = dimensional_record(sol)
    header = dimensional_header(sol)
    verdicts = None
    if args.damping is not None:
        attitude = (
            None if args.attitude is None else dcm_from_quaternion_xyzw(np.array(args.attitude))
        )
        verdicts, target_line = add_stability(record, sol, args.damping, attitude)
        header += '\n' + target_line
    emit(record, out, args.json, sol.equilibria, header=header, verdicts=verdicts)
    return 0


def _solve_gyrostat(args: argparse.Namespace, out: TextIO) -> int:
    """``solve --rotor-momentum … [--libration-point Lk --mass-ratio MU]`` (seed 001)."""
    from ..core.gyrostat import assess_gyrostat, solve_gyrostat

    if args.inertia is None and args.inertia_tensor is None:
        raise UsageError('--rotor-momentum/--libration-point need --inertia or --inertia-tensor')
    if args.damping is not None and args.damping < 0:
        raise UsageError('--damping must be ≥ 0 N·m·s')
    if args.attitude is not None:
        raise UsageError('--attitude is not supported with --rotor-momentum yet')
    sc = spacecraft_of(args)
    env = gyrostat_environment(args)
    k = args.rotor_momentum if args.rotor_momentum is not None else (0.0, 0.0, 0.0)
    sol = solve_gyrostat(sc, k, env, args.torque)
    record = sol.to_dict()
    verdicts = None
    if args.damping is not None:
        batch = assess_gyrostat(sol, args.damping)
        for item, res in zip(record['equilibria'], gyrostat_stability_records(batch)):
            item['stability'] = res
        verdicts = [v.value for v in batch.verdicts]
        record['stable_count'] = int(batch.stable_mask.sum())
        record['undecided_count'] = int(batch.undecided_mask.sum())
    where = env.to_dict()
    where = (
        f'libration point {where.get("point")}'
        if where.get('kind') == 'libration'
        else 'circular orbit'
    )
    header = f'gyrostat, rotor momentum {list(k)} N·m·s, {where}: {sol.message}' + (
        '' if sol.report.certified or sol.report.real_complete else '  [NOT certified complete]'
    )
    incomplete = sol.status is Status.INCOMPLETE
    emit(
        record,
        out,
        args.json,
        sol.equilibria,
        header=header,
        verdicts=verdicts,
        empty='none found — and completeness NOT proved (a solver failure)'
        if incomplete
        else 'no equilibria',
    )
    if incomplete:  # a solver failure, not "no equilibria": say so in the exit code
        sys.stderr.write(f'sat-equilibria: error: {sol.message}\n')
        return 3
    return 0


def gyrostat_stability_records(batch) -> list[dict]:
    """Return the per-equilibrium ``stability`` objects of ``solve --rotor-momentum --damping``."""
    out = []
    for i, (ev, mr, verdict) in enumerate(
        zip(batch.eigenvalues_normalized, batch.max_real_part_normalized, batch.verdicts)
    ):
        item = {
            'index': i,
            'eigenvalues_normalized': [[float(e.real), float(e.imag)] for e in ev],
            'max_real_part_normalized': float(mr),
            'verdict': verdict.value,
        }
        if (
            batch.interval is not None
        ):  # the largest Re λ/ω0 lies in it, rounding included (core/verdicts.py)
            item['max_real_part_interval_per_w0'] = [float(v) for v in batch.interval[i]]
        if batch.lagrange_stable is not None:
            item['lagrange_stable'] = bool(batch.lagrange_stable[i])
        out.append(item)
    return out
