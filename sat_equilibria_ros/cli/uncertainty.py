# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``sat-equilibria uncertainty``.

How sure is the advice, by Monte Carlo over the uncertainty of the torque, the inertia, the orbital
rate and the damping; in this process, on a local Dask cluster (``--workers K``) or on a cluster
(``--scheduler tcp://host:8786``).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
import sys
import time
from typing import TextIO

import numpy as np

from .common import (
    add_inertia_arguments,
    check_writable,
    count,
    finite,
    orbit_of,
    seed,
    spacecraft_of,
)
from ..core.environment import MU_EARTH
from ..errors import InputError, UsageError


def add_arguments(sub) -> None:
    u = sub.add_parser(
        'uncertainty',
        help='Monte Carlo: P(region), P(target stays stable), fold margin in sigma',
        description='Samples the uncertain torque, inertia, orbital rate and damping (Gaussian,'
        ' body axes), '
        'solves every sample and prints a JSON summary: P(count = k), P(the nominal target '
        'continues and stays asymptotically stable), its angle quantiles, each with a 95%% Wilson '
        'interval, and the Mahalanobis distance from the nominal torque to the nearest fold.',
    )
    src = u.add_mutually_exclusive_group(required=True)
    add_inertia_arguments(src, tensor='nominal inertia tensor entries')
    u.add_argument(
        '--torque',
        nargs=3,
        type=finite,
        required=True,
        metavar=('TX', 'TY', 'TZ'),
        help='nominal body-frame torque, N·m',
    )
    tq = u.add_mutually_exclusive_group()
    tq.add_argument(
        '--torque-sigma',
        nargs=3,
        type=finite,
        metavar=('SX', 'SY', 'SZ'),
        help='standard deviations of the torque components (independent), N·m',
    )
    tq.add_argument(
        '--torque-cov',
        nargs=9,
        type=finite,
        metavar='C',
        help='torque covariance, 9 entries row by row, N²·m²',
    )
    u.add_argument(
        '--moment-sigma',
        nargs='+',
        type=finite,
        metavar='REL',
        help='relative standard deviation of the principal moments (one value, or three)',
    )
    u.add_argument(
        '--misalignment-deg',
        type=finite,
        default=0.0,
        metavar='DEG',
        help='standard deviation of each component of the principal-axis misalignment, deg',
    )
    u.add_argument(
        '--inertia-cov',
        type=Path,
        metavar='FILE',
        help='6×6 covariance of (ixx, iyy, izz, ixy, ixz, iyz), kg²·m⁴: JSON list of rows or 36'
        ' numbers (instead of --moment-sigma/--misalignment-deg)',
    )
    rate = u.add_mutually_exclusive_group(required=True)
    rate.add_argument('--mean-motion', type=finite, metavar='W0', help='orbital rate ω0, rad/s')
    rate.add_argument('--altitude', type=finite, metavar='H', help='circular orbit altitude, m')
    u.add_argument(
        '--mu',
        type=finite,
        default=MU_EARTH,
        help='gravitational parameter, m³/s² (default: Earth)',
    )
    u.add_argument(
        '--mean-motion-sigma', type=finite, default=0.0, metavar='S', help='σ of ω0, rad/s'
    )
    u.add_argument(
        '--damping', type=finite, default=0.0, metavar='D', help='damping D (D·I), N·m·s'
    )
    u.add_argument('--damping-sigma', type=finite, default=0.0, metavar='S', help='σ of D, N·m·s')
    u.add_argument(
        '--attitude',
        nargs=4,
        type=finite,
        metavar=('QX', 'QY', 'QZ', 'QW'),
        help='current attitude (Hamilton x y z w, body → orbital): the nominal target is the'
        ' stable equilibrium nearest it (default: nearest the identity)',
    )
    u.add_argument(
        '--samples',
        type=count,
        default=100_000,
        metavar='N',
        help='number of samples (default 100000; 1e6 is fine); a run that would need more than'
        " half of this machine's memory is refused",
    )
    u.add_argument(
        '--seed',
        type=seed,
        default=0,
        help='random seed, 0 … 2^128 − 1 (default 0): same seed, same answer, anywhere',
    )
    u.add_argument(
        '--chunk', type=count, default=None, metavar='N', help='samples per task (default 65536)'
    )
    u.add_argument(
        '--regions-only', action='store_true', help='the region probabilities alone (faster)'
    )
    where = u.add_mutually_exclusive_group()
    where.add_argument(
        '--workers',
        type=int,
        default=0,
        metavar='K',
        help='run on a local Dask cluster of K worker processes (default: this process)',
    )
    where.add_argument(
        '--scheduler',
        metavar='ADDRESS',
        help='run on the Dask cluster at ADDRESS (tcp://host:8786)',
    )
    u.add_argument(
        '--out',
        type=Path,
        metavar='DIR',
        help='write the samples (Parquet, DIR/samples/), summary.json and uncertainty.png: DIR new'
        " or empty, or (with --overwrite) an earlier run's, never a directory of other things",
    )
    u.add_argument(
        '--overwrite', action='store_true', help="replace an earlier run's files in --out DIR"
    )
    u.add_argument(
        '--progress',
        action=argparse.BooleanOptionalAction,
        default=None,
        help='progress bar on stderr (default: on a terminal)',
    )


#: an --inertia-cov file longer than this is not 36 numbers
COV_FILE_MAX = 1 << 16


def _inertia_cov(path: Path) -> np.ndarray:
    with path.open('rb') as f:
        data = f.read(COV_FILE_MAX + 1)
    if len(data) > COV_FILE_MAX:
        raise UsageError(f'{path}: longer than {COV_FILE_MAX} bytes: not a 6×6 covariance')
    try:
        text = data.decode('utf-8-sig')
    except UnicodeDecodeError:
        raise UsageError(f'{path}: not a text file (UTF-8)') from None
    try:
        values = np.asarray(json.loads(text), dtype=float)
    except (json.JSONDecodeError, ValueError, TypeError):
        try:
            values = np.asarray(text.replace(',', ' ').split(), dtype=float)
        except ValueError:
            raise UsageError(
                f'{path}: not 36 numbers (a JSON list of rows or numbers separated by spaces)'
            ) from None
    if not np.all(np.isfinite(values)):
        raise UsageError(f'{path}: the covariance has a value that is not a finite number')
    if values.size != 36:
        raise UsageError(f'{path}: a 6×6 covariance needs 36 numbers, found {values.size}')
    return values.reshape(6, 6)


def model_of(args: argparse.Namespace):
    from ..core.uncertainty.model import UncertaintyModel

    sc = spacecraft_of(args)
    w0 = orbit_of(args).mean_motion
    cov = np.zeros((3, 3))
    if args.torque_sigma is not None:
        if min(args.torque_sigma) < 0:
            raise UsageError('--torque-sigma must be ≥ 0 N·m')
        cov = np.diag(np.square(args.torque_sigma))
    elif args.torque_cov is not None:
        cov = np.asarray(args.torque_cov).reshape(3, 3)
    rel = [0.0] if args.moment_sigma is None else args.moment_sigma
    if len(rel) not in (1, 3):
        raise UsageError('--moment-sigma takes one value or three')
    if args.inertia_cov is not None and (args.moment_sigma is not None or args.misalignment_deg):
        raise UsageError('--inertia-cov replaces --moment-sigma and --misalignment-deg')
    try:
        return UncertaintyModel(
            sc.inertia,
            args.torque,
            w0,
            torque_cov_nm2=cov,
            moment_rel_sigma=np.asarray(rel, dtype=float),
            misalignment_sigma_rad=math.radians(args.misalignment_deg),
            inertia_cov=None if args.inertia_cov is None else _inertia_cov(args.inertia_cov),
            mean_motion_sigma=args.mean_motion_sigma,
            damping=args.damping,
            damping_sigma=args.damping_sigma,
        )
    except InputError as err:
        raise UsageError(str(err)) from None


class ProgressLine:
    """``done/total chunks, samples/s, ETA`` rewritten in place on stderr."""

    def __init__(self, samples: int, stream: TextIO = sys.stderr) -> None:
        self.samples, self.stream, self.t0 = samples, stream, time.perf_counter()

    def __call__(self, done: int, total: int) -> None:
        dt = time.perf_counter() - self.t0
        frac = done / total
        rate = frac * self.samples / dt if dt > 0 else 0.0
        eta = dt * (1 - frac) / frac if frac > 0 else math.inf
        bar = '#' * int(30 * frac)
        self.stream.write(
            f'\r[{bar:<30}] {100 * frac:5.1f}%  {rate:,.0f} samples/s  ETA {eta:5.0f} s'
        )
        if done == total:
            self.stream.write('\n')
        self.stream.flush()


def run(args: argparse.Namespace, out: TextIO) -> int:
    from ..core.attitude import dcm_from_quaternion_xyzw
    from ..core.uncertainty.run import CHUNK, make_job
    from ..scale.cluster import check_scheduler_address, Where
    from ..scale.montecarlo import check_output_dir, check_run_size, run_monte_carlo

    if args.samples < 1:
        raise UsageError('--samples must be ≥ 1')
    if args.workers < 0:
        raise UsageError('--workers must be ≥ 0')
    if args.chunk is not None and args.chunk < 1:
        raise UsageError('--chunk must be ≥ 1')
    if args.overwrite and args.out is None:
        raise UsageError('--overwrite goes with --out DIR')
    if args.attitude is not None and not math.isclose(
        float(np.linalg.norm(args.attitude)), 1.0, abs_tol=1e-3
    ):
        raise UsageError('--attitude must be a unit quaternion (x y z w)')
    # everything checked before any work: the address, the memory, the output directory
    where = Where(
        args.workers, None if args.scheduler is None else check_scheduler_address(args.scheduler)
    )
    chunk = args.chunk or CHUNK
    check_run_size(args.samples, chunk, where)
    if args.out is not None:
        check_writable(args.out, '--out')
        check_output_dir(args.out, args.overwrite)
    model = model_of(args)
    attitude = None if args.attitude is None else dcm_from_quaternion_xyzw(np.array(args.attitude))
    job = make_job(
        model,
        args.samples,
        args.seed,
        attitude_dcm=attitude,
        regions_only=args.regions_only,
        chunk=chunk,
    )
    show = sys.stderr.isatty() if args.progress is None else args.progress
    summary = run_monte_carlo(
        job,
        where,
        args.out,
        progress=ProgressLine(args.samples) if show else None,
        overwrite=args.overwrite,
    )
    out.write(json.dumps(summary, indent=2) + '\n')
    return 0
