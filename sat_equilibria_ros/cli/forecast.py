# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``sat-equilibria forecast``: lead times from the torque's trend (issue 21), as JSON.

The torques come from a CSV (header ``t,tx,ty,tz``: seconds and N·m, body frame) or from a
recorded run (``--bag DIR``: the ``disturbance_torque`` messages, geometry_msgs/Vector3Stamped,
by header stamp; as the node would take them: finite, in the recorded body frame, stamps not
going back).  Times in the output are seconds from the last sample; null = none within the
horizon (docs/forecast.md).
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import os
from pathlib import Path
import re
import sys
from typing import TextIO

import numpy as np

from .common import add_inertia_arguments, finite, orbit_of, spacecraft_of, warn
from ..core.environment import MU_EARTH
from ..errors import LogError, UsageError

#: the most rows (or bag messages) taken, and the largest CSV file read
MAX_ROWS = 1_000_000
MAX_CSV_BYTES = 128 * 1024 * 1024
_NUMBER = re.compile(r'^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$')
_COLUMNS = ('t', 'tx', 'ty', 'tz')


def add_arguments(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    f = sub.add_parser(
        'forecast',
        help="when the target will vanish or the region change, from the torque's trend",
        description="Lead times along the torque's extrapolated trend (JSON on stdout; times in s "
        'from the last sample, null = none within the horizon).',
    )
    body = f.add_mutually_exclusive_group(required=True)
    add_inertia_arguments(body)
    rate = f.add_mutually_exclusive_group(required=True)
    rate.add_argument('--mean-motion', type=finite, metavar='W0', help='orbital rate ω0, rad/s')
    rate.add_argument('--altitude', type=finite, metavar='H', help='circular orbit altitude, m')
    f.add_argument(
        '--mu',
        type=finite,
        default=MU_EARTH,
        help='gravitational parameter, m³/s² (default: Earth)',
    )
    f.add_argument(
        '--damping', type=finite, metavar='D', help='scalar damper, N·m·s (≥ 0; default none)'
    )
    f.add_argument(
        '--attitude',
        nargs=4,
        type=finite,
        metavar=('QX', 'QY', 'QZ', 'QW'),
        help='current attitude, Hamilton x y z w (picks the nearest stable target; default'
        ' identity)',
    )
    src = f.add_mutually_exclusive_group(required=True)
    src.add_argument(
        '--torque-csv',
        metavar='FILE',
        help="CSV with header t,tx,ty,tz (s, N·m, body frame); '-' = stdin",
    )
    src.add_argument(
        '--bag',
        type=Path,
        metavar='DIR',
        help='a recorded bag directory or MCAP file: its disturbance_torque messages',
    )
    f.add_argument(
        '--window',
        type=finite,
        metavar='S',
        help='fit the last S seconds of samples (default: all)',
    )
    f.add_argument(
        '--horizon',
        type=finite,
        default=86_400.0,
        metavar='S',
        help='look this far ahead, s (default 1 day)',
    )
    f.add_argument(
        '--budget', type=finite, default=2.0, metavar='S', help='wall-time budget, s (default 2)'
    )


def run(args: argparse.Namespace, out: TextIO) -> int:
    from ..core.attitude import dcm_from_quaternion_xyzw
    from ..core.forecast import forecast, trend_from_samples

    if args.damping is not None and args.damping < 0:
        raise UsageError('--damping must be ≥ 0 N·m·s')
    if args.attitude is not None and not math.isclose(
        float(np.linalg.norm(args.attitude)), 1.0, abs_tol=1e-3
    ):
        raise UsageError('--attitude must be a unit quaternion (x y z w)')
    for name in ('window', 'horizon', 'budget'):
        value = getattr(args, name)
        if value is not None and not value > 0.0:
            raise UsageError(f'--{name} must be a positive number of seconds')
    sc = spacecraft_of(args)
    orbit = orbit_of(args)
    if sc.equal_moments():
        raise UsageError('two principal moments are equal: no isolated equilibria to forecast')
    undecodable = False
    if args.torque_csv is not None:
        t, X = read_torque_csv(args.torque_csv)
    else:
        t, X, undecodable = read_torque_bag(args.bag)
    attitude = None if args.attitude is None else dcm_from_quaternion_xyzw(np.array(args.attitude))
    est, trend = trend_from_samples(t, X, args.window)
    result = forecast(
        sc,
        orbit.mean_motion,
        est,
        damping=args.damping,
        horizon_s=args.horizon,
        attitude_dcm=attitude,
        budget_s=args.budget,
    )
    record = result.as_dict()
    record['trend'].update(restarts=trend.restarts, outliers=trend.outliers, rows=int(t.shape[0]))
    json.dump(record, out, indent=2, allow_nan=False)
    out.write('\n')
    if not result.complete:
        warn(
            'the time budget ran out: a time is the early end of its bracket, or was not searched'
            ' for (null)'
        )
    return 1 if undecodable else 0


def read_torque_csv(path: str) -> tuple[np.ndarray, np.ndarray]:
    """
    (t (n,), torques (n, 3)) of a ``t,tx,ty,tz`` CSV.

    ``UsageError`` naming the line of the first bad row (not UTF-8, not 4 numbers, not finite, a
    time going back), a missing header, more than ``MAX_ROWS`` rows or a file over
    ``MAX_CSV_BYTES``.
    """
    if path == '-':
        data = sys.stdin.buffer.read(MAX_CSV_BYTES + 1)
    else:
        if not os.path.isfile(path):  # (a FIFO or a device would block or never end)
            raise UsageError(f'--torque-csv {path}: no such regular file')
        try:
            with open(path, 'rb') as fh:
                size = os.fstat(fh.fileno()).st_size
                if size > MAX_CSV_BYTES:
                    raise UsageError(
                        f'--torque-csv {path}: {size} bytes; at most {MAX_CSV_BYTES} are read'
                    )
                data = fh.read(MAX_CSV_BYTES + 1)
        except OSError as err:
            raise UsageError(f'cannot read --torque-csv {path}: {err.strerror}') from None
    if len(data) > MAX_CSV_BYTES:
        raise UsageError(f'--torque-csv: more than {MAX_CSV_BYTES} bytes')
    try:
        text = data.decode('utf-8').removeprefix('\ufeff')
    except UnicodeDecodeError as err:
        line = data[: err.start].count(b'\n') + 1
        raise UsageError(f'--torque-csv line {line}: not UTF-8 text') from None
    header: list[str] | None = None
    times: list[float] = []
    rows: list[tuple[float, float, float]] = []
    for line_no, fields in enumerate(csv.reader(io.StringIO(text)), start=1):
        if not fields or all(not f.strip() for f in fields):
            continue
        if header is None:
            header = [f.strip().lower() for f in fields]
            if sorted(header) != sorted(_COLUMNS):
                raise UsageError(
                    f'--torque-csv line {line_no}: the header must be t,tx,ty,tz'
                    f' (got {",".join(fields)})'
                )
            continue
        if len(fields) != 4:
            raise UsageError(
                f'--torque-csv line {line_no}: {len(fields)} values for the 4 columns t,tx,ty,tz'
            )
        if not all(_NUMBER.match(f) for f in fields):
            raise UsageError(
                f'--torque-csv line {line_no}: t,tx,ty,tz must be finite numbers, got {fields}'
            )
        row = dict(zip(header, (float(f) for f in fields)))
        values = [row[k] for k in _COLUMNS]
        if not all(math.isfinite(v) for v in values):
            raise UsageError(
                f'--torque-csv line {line_no}: t,tx,ty,tz must be finite, got {values}'
            )
        if times and values[0] < times[-1]:
            raise UsageError(
                f'--torque-csv line {line_no}: t = {values[0]:g} s goes back from {times[-1]:g} s '
                '(the times must be non-decreasing)'
            )
        if len(times) >= MAX_ROWS:
            raise UsageError(f'--torque-csv: more than {MAX_ROWS} rows')
        times.append(values[0])
        rows.append((values[1], values[2], values[3]))
    if header is None:
        raise UsageError('--torque-csv: no header line t,tx,ty,tz')
    return np.array(times, dtype=float), np.array(rows, dtype=float).reshape(-1, 3)


def read_torque_bag(path: Path) -> tuple[np.ndarray, np.ndarray, bool]:
    """
    Read the ``disturbance_torque`` messages of a recorded run, by header stamp.

    Returns (t, torques, some messages undecodable).  The messages are taken as the node takes
    them: finite, in the recorded ``body_frame_id``, stamps not going back (the others are
    skipped with a warning).
    """
    from ..logs.bagdir import log_files
    from ..review.reading import advisor_kind, read_logs, ReadProblems, recorded_parameters

    try:
        files = log_files([path])
        if not files:
            raise UsageError(f'--bag {path}: no MCAP file')
        frame = recorded_parameters(files).get('body_frame_id')
        problems = ReadProblems()
        times: list[float] = []
        rows: list[tuple[float, float, float]] = []
        skipped: dict[str, int] = {}
        for m in read_logs(files, problems):
            if advisor_kind(m, ('disturbance_torque',), problems) is None:
                continue
            stamp = m.msg.header.stamp.sec + m.msg.header.stamp.nanosec * 1e-9
            v = (float(m.msg.vector.x), float(m.msg.vector.y), float(m.msg.vector.z))
            reason = (
                'not finite'
                if not all(math.isfinite(x) for x in v)
                else 'another frame'
                if frame and m.msg.header.frame_id != frame
                else 'stamp going back'
                if times and stamp < times[-1]
                else None
            )
            if reason:
                skipped[reason] = skipped.get(reason, 0) + 1
                continue
            if len(times) >= MAX_ROWS:
                raise UsageError(f'--bag {path}: more than {MAX_ROWS} disturbance_torque messages')
            times.append(stamp)
            rows.append(v)
    except LogError as err:
        raise UsageError(str(err)) from None
    for text in problems.warnings():
        warn(text)
    if skipped:
        warn(
            'disturbance_torque messages skipped as the node rejects them: '
            + ', '.join(f'{n} {why}' for why, n in sorted(skipped.items()))
        )
    if not times:
        raise UsageError(
            f'--bag {path}: no disturbance_torque (geometry_msgs/Vector3Stamped) messages'
        )
    return (
        np.array(times, dtype=float),
        np.array(rows, dtype=float).reshape(-1, 3),
        bool(problems.undecodable),
    )
