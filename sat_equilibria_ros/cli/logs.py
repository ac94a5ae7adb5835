# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""``sat-equilibria replay / report / recover``: offline work on the node's MCAP logs."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TextIO

from .common import check_picture, finite, warn
from ..errors import LogError, UsageError


def add_arguments(sub) -> None:
    r = sub.add_parser('replay', help='re-solve a recorded log offline, or republish its inputs')
    r.add_argument(
        'logs',
        nargs='+',
        type=Path,
        metavar='BAG_OR_FILE',
        help='bag directories (rosbag2 layout) or MCAP files',
    )
    r.add_argument(
        '--out',
        type=Path,
        metavar='OUT',
        help='write inputs and new outputs to the bag directory OUT',
    )
    r.add_argument(
        '--publish', action='store_true', help='republish the recorded inputs on their topics'
    )
    r.add_argument(
        '--rate', type=finite, default=1.0, help='with --publish: speed-up factor (default 1)'
    )
    r.add_argument(
        '--namespace', default='', help='with --publish: namespace of the republished topics'
    )

    rep = sub.add_parser('report', help='timeline picture and text summary of a recorded log')
    rep.add_argument('logs', nargs='+', type=Path, metavar='BAG_OR_FILE')
    rep.add_argument(
        '--out', type=Path, default=Path('report.png'), help='PNG path (summary beside it, .txt)'
    )

    rec = sub.add_parser(
        'recover',
        help='finish a log cut off by a crash (kill -9): a bag directory in place, '
        'or a file into OUT.mcap',
    )
    rec.add_argument('log', type=Path, metavar='BAG_OR_FILE')
    rec.add_argument(
        'out', type=Path, nargs='?', metavar='OUT.mcap', help='(for a file) the finished copy'
    )


def run(args: argparse.Namespace, out: TextIO) -> int:
    """
    Replay / report / recover.

    A file that is not a readable MCAP: one line and exit 2; undecodable messages (skipped): a
    warning and exit 1; a readable log with nothing to do (no advisor inputs), or one cut off: a
    warning.  A bag directory counts as its files.
    """
    from ..logs.bagdir import log_files

    paths = args.logs if hasattr(args, 'logs') else [args.log]
    if args.command == 'report':
        check_picture(args.out)  # before the logs are read (the summary goes beside it, .txt)
    try:
        if args.command == 'recover':
            return _recover(args, out)
        return _run_log_command(args, log_files(paths), out)
    except LogError as err:
        raise UsageError(str(err)) from None
    except FileExistsError as err:
        raise UsageError(f'{err.filename} exists: give a new output path') from None


def _recover(args: argparse.Namespace, out: TextIO) -> int:
    from ..logs.bag import recover, scan
    from ..logs.bagdir import recover_directory

    if args.log.is_dir():
        if args.out is not None:
            raise UsageError('a bag directory is repaired in place: give no OUT')
        repaired = recover_directory(args.log)
        for name, n in repaired.items():
            out.write(
                f'{args.log / name}: recovered {n} messages'
                f' (the damaged file is kept as {name}.damaged)\n'
            )
        out.write(
            f'{args.log}: {"repaired" if repaired else "every file complete"};'
            ' metadata.yaml rewritten\n'
        )
        return 0
    if not args.log.is_file():
        raise UsageError(f'no such log: {args.log}')
    if args.out is None:
        raise UsageError('recover FILE needs OUT.mcap (a bag directory is repaired in place)')
    before = scan(args.log)
    n = recover(args.log, args.out)
    out.write(
        f'{args.log}: {"complete" if before.complete else "incomplete (" + before.reason + ")"}; '
        f'recovered {n} messages into {args.out}\n'
    )
    if n == 0:
        warn(f'{args.log}: no message could be recovered')
    return 0


def _run_log_command(args: argparse.Namespace, paths: list[Path], out: TextIO) -> int:
    if args.command == 'report':
        from ..review.report import summary_text, timeline, write_report

        tl = timeline(paths)
        write_report(paths, args.out, tl)
        out.write(
            summary_text(tl) + f'\nreport: {args.out} (summary: {args.out.with_suffix(".txt")})\n'
        )
        return _log_verdict(tl.problems, sum(tl.inputs.values()), paths)
    from ..review.reading import ReadProblems
    from ..review.replay import replay_offline

    if args.publish:
        if args.out is not None:
            raise UsageError('--publish and --out do not go together')
        if not args.rate > 0:
            raise UsageError('--rate must be positive')
        from ..ros.player import publish

        problems = ReadProblems()
        sent = publish(
            paths,
            rate=args.rate,
            namespace=args.namespace,
            log=lambda s: out.write(s + '\n'),
            problems=problems,
        )
        return _log_verdict(problems, sent, paths)
    report = replay_offline(paths, args.out)
    out.write(report.text() + '\n')
    return _log_verdict(report.problems, report.inputs, paths)


def _log_verdict(problems, inputs: int, paths: list[Path]) -> int:
    for text in problems.warnings():
        warn(text)
    if inputs == 0:
        warn(
            'nothing to do: no advisor inputs (disturbance_torque, inertia, attitude,'
            f' rotor_momentum) in {", ".join(map(str, paths))}'
        )
    return 1 if problems.undecodable else 0
