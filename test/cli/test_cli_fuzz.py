# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 17 item 5.

Every subcommand with random and boundary arguments, run as a user runs it (a subprocess, memory
bounded by RLIMIT_AS): it exits 0, 1, 2 or 3 with at most one line on stderr, never a traceback,
within the time limit. (The log commands and ``solve --abc-csv`` are documented to say one line per
problem: there every line is one of ours, "sat-equilibria: …", at most one of them an error, and no
Python warning leaks.)

Each case starts from a small valid command and replaces one to three of its options with
boundary values (0, −1, NaN, ±inf, 1e308, a denormal, huge and fractional counts, text, empty,
non-ASCII digits) or random numbers over 600 decades, drops a required option or adds one
that does not belong.  Sizes are drawn from small valid values or from values beyond every
limit, so that an accepted run finishes in seconds and a refused one is refused before any
work; a run that is neither (minutes of work, memory without end) fails on the timeout or the
memory limit.  Deterministic: a seeded generator, the same cases every run (``CASES`` per
command, ≈ 70 in all, two at a time; ≈ 1 minute on two cores).
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
import os
from pathlib import Path
import random
import shutil

import pytest

from .process import run_cli

#: the cases' seed (``SAT_EQUILIBRIA_FUZZ_SEED`` explores others; the suite runs this one)
SEED = int(os.environ.get('SAT_EQUILIBRIA_FUZZ_SEED', '1717'))
#: commands documented to say one line per problem (a log's warnings; ``solve --abc-csv``:
#: one per bad row)
PER_PROBLEM = ('replay', 'report', 'recover')
TIMEOUT_S = 90.0
CASES = {
    'solve': 14,
    'libration': 4,
    'map': 4,
    'torque-map': 4,
    'gyrostat-map': 8,
    'uncertainty': 14,
    'atlas': 10,
    'replay': 3,
    'report': 3,
    'recover': 3,
    'demo': 3,
    'forecast': 4,
    'foxglove-layout': 3,
}

#: numbers at and beyond every boundary
BOUNDARY = [
    '0',
    '-0',
    '1',
    '-1',
    '2',
    '0.5',
    '1e-320',
    '-1e-300',
    '1e-12',
    '1e12',
    '1e300',
    '-1e300',
    '1e308',
    '1.8e308',
    'nan',
    'inf',
    '-inf',
    '-nan',
    '1e99999',
    '١٢',
    '1_0',
]
#: things that are not numbers
TEXT = ['abc', '', ' ', '0x10', '1e', '−1', '1,5', '--', '1\u200b']
#: counts: small valid ones, and ones beyond every limit (never a valid count worth minutes of
#: work)
COUNTS = ['0', '-1', '1', '2', '3', '1.5', '1e15', str(2**70), 'x', '', '9' * 5000]


def _number(rng: random.Random) -> str:
    u = rng.random()
    if u < 0.08:
        return rng.choice(TEXT)
    if u < 0.5:
        return rng.choice(BOUNDARY)
    return f'{rng.choice(["", "-"])}{10 ** rng.uniform(-320, 308):.4g}'


def _numbers(rng: random.Random, n: int) -> list[str]:
    return [_number(rng) for _ in range(n)]


class Case:
    """One command line under construction: options (name → values) in order, and files."""

    def __init__(
        self, command: str, base: dict[str, list[str]], positional: list[str] | None = None
    ) -> None:
        self.command, self.options, self.positional = command, dict(base), list(positional or [])

    def argv(self) -> list[str]:
        out = [self.command, *self.positional]
        for name, values in self.options.items():
            out += [name, *values]
        return out


Mutation = Callable[[random.Random], list[str]]


def mutate(
    rng: random.Random,
    case: Case,
    options: dict[str, Mutation],
    extras: dict[str, Mutation],
    keep: tuple[str, ...] = (),
) -> Case:
    """
    Replace 1–3 options with hostile values, sometimes drop one, sometimes add one.

    An option in ``keep`` is never dropped: its default is minutes of work.
    """
    for name in rng.sample(sorted(options), k=min(len(options), rng.randint(1, 3))):
        case.options[name] = options[name](rng)
    droppable = sorted(set(case.options) - set(keep))
    if droppable and rng.random() < 0.15:
        del case.options[rng.choice(droppable)]
    if extras and rng.random() < 0.4:
        name = rng.choice(sorted(extras))
        case.options[name] = extras[name](rng)
    return case


def n(k: int) -> Mutation:
    return lambda rng: _numbers(rng, k)


def pick(*values: str) -> Mutation:
    return lambda rng: [rng.choice(values)]


def flag() -> Mutation:
    return lambda rng: []


def inertia(rng: random.Random) -> list[str]:
    return rng.choice(
        [
            ['10', '12', '3'],
            ['10', '10', '3'],
            ['1', '1', '1'],
            ['1', '2', '4'],
            ['0', '1', '1'],
            _numbers(rng, 3),
        ]
    )


def count(rng: random.Random) -> list[str]:
    return [rng.choice(COUNTS)]


def quaternion(rng: random.Random) -> list[str]:
    return rng.choice(
        [['0', '0', '0', '1'], ['0', '0', '0', '2'], ['0.6', '0', '0', '0.8'], _numbers(rng, 4)]
    )


def out_picture(rng: random.Random) -> list[str]:
    return [
        rng.choice(
            [
                'o.png',
                'o.xyz',
                'o',
                'nodir/o.png',
                '.',
                'o.PNG',
                'o.svg',
                'o.pgf',
                'file.txt/o.png',
            ]
        )
    ]


# ----------------------------------------------------------------------------- the cases


def solve_case(rng: random.Random) -> Case:
    kind = rng.choice(['abc', 'dimensional', 'gyrostat', 'csv'])
    if kind == 'abc':
        return mutate(
            rng,
            Case('solve', {'--abc': ['0.1', '-0.2', '0.3']}),
            {'--abc': n(3)},
            {'--json': flag(), '--jsonl': flag(), '--torque': n(3), '--damping': n(1)},
        )
    if kind == 'csv':
        return Case(
            'solve', {'--abc-csv': ['rows.csv'], **({'--jsonl': []} if rng.random() < 0.5 else {})}
        )
    base = {
        '--inertia': ['10', '12', '3'],
        '--torque': ['1e-7', '0', '0'],
        '--mean-motion': ['0.0011'],
    }
    options: dict[str, Mutation] = {'--inertia': inertia, '--torque': n(3), '--mean-motion': n(1)}
    extras: dict[str, Mutation] = {
        '--damping': n(1),
        '--attitude': quaternion,
        '--altitude': n(1),
        '--mu': n(1),
        '--json': flag(),
        '--inertia-tensor': n(6),
    }
    if kind == 'gyrostat':
        base['--rotor-momentum'] = ['0', '0.02', '0']
        options |= {'--rotor-momentum': n(3), '--libration-point': pick('L1', 'L4', 'L6', '')}
        extras |= {'--mass-ratio': n(1)}
        if rng.random() < 0.5:
            del base['--torque']
    return mutate(rng, Case('solve', base), options, extras)


def libration_case(rng: random.Random) -> Case:
    return mutate(
        rng,
        Case(
            'libration',
            {
                '--inertia': ['10', '12', '3'],
                '--direction': ['1', '0', '0'],
                '--nu0': ['5'],
                '--point': ['L2'],
            },
        ),
        {
            '--inertia': inertia,
            '--direction': n(3),
            '--nu0': n(1),
            '--point': pick('L1', 'L4', 'L9'),
        },
        {'--mass-ratio': n(1), '--mean-motion': n(1), '--circular': flag(), '--json': flag()},
    )


def map_case(rng: random.Random) -> Case:
    return mutate(
        rng,
        Case('map', {'--a': ['0.1'], '--resolution': ['11'], '--out': ['o.png']}),
        {
            '--a': n(1),
            '--extent': n(1),
            '--resolution': pick('11', '12', '10', '5002', '-1', 'x', '1e3'),
            '--out': out_picture,
        },
        {},
    )


def torque_map_case(rng: random.Random) -> Case:
    return mutate(
        rng,
        Case(
            'torque-map',
            {
                '--inertia': ['10', '12', '3'],
                '--mean-motion': ['1.1e-3'],
                '--extent-nm': ['1e-6'],
                '--resolution': ['11'],
                '--out': ['o.png'],
            },
        ),
        {
            '--inertia': inertia,
            '--mean-motion': n(1),
            '--extent-nm': n(1),
            '--torque': n(3),
            '--axes': pick('x', 'q'),
            '--out': out_picture,
            '--resolution': pick('11', '5002', '0'),
        },
        {'--altitude': n(1), '--mu': n(1)},
    )


def gyrostat_map_case(rng: random.Random) -> Case:
    return mutate(
        rng,
        Case(
            'gyrostat-map',
            {
                '--inertia': ['10', '12', '3'],
                '--mean-motion': ['1.1e-3'],
                '--resolution': ['2'],
                '--fold-iterations': ['0'],
                '--out': ['o.png'],
            },
        ),
        {
            '--inertia': inertia,
            '--mean-motion': n(1),
            '--extent-nms': n(1),
            '--range': n(4),
            '--base': n(3),
            '--torque': n(3),
            '--resolution': pick('1', '2', '3', '1002', '-1', 'x'),
            '--fold-iterations': pick('0', '1', '61', '-1'),
            '--out': out_picture,
        },
        {
            '--libration-point': pick('L1', 'L4', 'L7'),
            '--mass-ratio': n(1),
            '--altitude': n(1),
            '--axes': pick('x', 'z'),
        },
        keep=('--resolution',),
    )


def uncertainty_case(rng: random.Random) -> Case:
    base = {
        '--inertia': ['12', '10', '6'],
        '--torque': ['1e-7', '0', '0'],
        '--mean-motion': ['0.0011'],
        '--torque-sigma': ['1e-8', '1e-8', '1e-8'],
        '--samples': ['20'],
        '--regions-only': [],
    }
    return mutate(
        rng,
        Case('uncertainty', base),
        {
            '--inertia': inertia,
            '--torque': n(3),
            '--mean-motion': n(1),
            '--torque-sigma': n(3),
            '--samples': pick('1', '2', '20', '0', '-1', '1e12', '1e15', 'x', '1.5', str(2**70)),
            '--chunk': pick('1', '7', '0', '-1', '1e9', '1e15'),
            '--seed': pick('0', '1', '-1', '1.5', str(2**128), str(2**128 - 1), 'x'),
        },
        {
            '--moment-sigma': lambda r: _numbers(r, r.choice([1, 2, 3])),
            '--misalignment-deg': n(1),
            '--mean-motion-sigma': n(1),
            '--damping': n(1),
            '--damping-sigma': n(1),
            '--attitude': quaternion,
            '--torque-cov': n(9),
            '--inertia-cov': pick('cov.txt', 'garbage.bin', 'missing.txt', '.'),
            '--scheduler': pick('notanaddress', 'tcp://[::1', 'tcp://h:0', 'foo://h:1', 'tcp://h'),
            '--workers': pick('-1', '100000'),
            '--out': pick('u', 'u', 'file.txt', 'foreign', 'file.txt/u'),
            '--overwrite': flag(),
            '--altitude': n(1),
        },
    )


def atlas_case(rng: random.Random) -> Case:
    base = {'--resolution': ['3'], '--out': ['a.zarr']}
    torque = rng.random() < 0.4
    if torque:
        base |= {
            '--inertia': ['10', '12', '3'],
            '--torque-extent': ['1e-6'],
            '--mean-motion': ['1.1e-3'],
        }
    return mutate(
        rng,
        Case('atlas', base),
        {
            '--resolution': pick('1', '2', '3', '0', '-1', '10001', 'x'),
            '--chunk': pick('1', '2', '0', '257', '-1'),
            '--out': pick('a.zarr', 'file.txt', 'foreign', 'group.zarr', 'nodir/sub/a.zarr'),
            **(
                {'--inertia': inertia, '--torque-extent': n(1), '--mean-motion': n(1)}
                if torque
                else {'--extent': n(1)}
            ),
        },
        {
            '--overwrite': flag(),
            '--scheduler': pick('notanaddress', 'tcp://[::1', 'tcp://h:99999'),
            '--workers': pick('0', '-1', '100000'),
            '--altitude': n(1),
            '--inertia-tensor': n(6),
            '--torque-extent': n(1),
        },
    )


LOG_FILES = ['missing.mcap', 'empty.mcap', 'garbage.bin', 'file.txt', '.', 'foreign']


def replay_case(rng: random.Random) -> Case:
    return mutate(
        rng,
        Case('replay', {}, [rng.choice(LOG_FILES)]),
        {},
        {'--out': pick('r', 'file.txt', 'foreign'), '--rate': n(1)},
    )


def report_case(rng: random.Random) -> Case:
    return Case('report', {'--out': out_picture(rng)}, [rng.choice(LOG_FILES)])


def recover_case(rng: random.Random) -> Case:
    return Case(
        'recover', {}, [rng.choice(LOG_FILES), *rng.choice([[], ['fixed.mcap'], ['file.txt']])]
    )


def demo_case(
    rng: random.Random,
) -> Case:  # never a valid demo: that starts a ROS graph for minutes
    return rng.choice(
        [
            Case(
                'demo', {'--orbits': [rng.choice(['nan', 'inf', '-1', '0', '1e308', 'x', '1001'])]}
            ),
            Case('demo', {'--config': ['missing.yaml'], '--orbits': ['1']}),
            Case('demo', {'--out': ['file.txt'], '--orbits': ['-inf']}),
        ]
    )


def forecast_case(rng: random.Random) -> Case:
    base = {
        '--inertia': ['10', '12', '3'],
        '--mean-motion': ['1.1e-3'],
        '--torque-csv': ['torques.csv'],
        '--budget': ['1'],
    }
    return mutate(
        rng,
        Case('forecast', base),
        {
            '--inertia': inertia,
            '--mean-motion': n(1),
            '--torque-csv': pick('torques.csv', 'garbage.bin', 'missing.csv', 'rows.csv'),
            '--window': n(1),
            '--horizon': n(1),
            '--budget': pick('1', '0', '-1', 'nan', '1e-9'),
        },
        {'--damping': n(1), '--attitude': quaternion, '--bag': pick('missing', 'garbage.bin')},
    )


def foxglove_case(rng: random.Random) -> Case:
    return mutate(
        rng,
        Case('foxglove-layout', {'--namespace': ['/sat1']}),
        {
            '--namespace': pick('/sat1', 'sat1/', '/', '', '/a b', '//', '/1x', '/\u00fcn\u00ef'),
            '--hardware-id': pick('microsat-A', '', '\u00e9"\''),
            '--orbital-frame': pick('orbital', '', ' '),
        },
        {},
    )


MAKERS = {
    'solve': solve_case,
    'libration': libration_case,
    'map': map_case,
    'torque-map': torque_map_case,
    'gyrostat-map': gyrostat_map_case,
    'uncertainty': uncertainty_case,
    'atlas': atlas_case,
    'replay': replay_case,
    'report': report_case,
    'recover': recover_case,
    'demo': demo_case,
    'forecast': forecast_case,
    'foxglove-layout': foxglove_case,
}


def _cases() -> dict[str, list[list[str]]]:
    rng = random.Random(SEED)
    return {
        command: [MAKERS[command](rng).argv() for _ in range(CASES[command])] for command in MAKERS
    }


ALL = _cases()


def _files(here: Path, rng: random.Random) -> None:
    """Write the files the cases name into the case's own directory: hostile ones among them."""
    (here / 'file.txt').write_text('not a directory\n')
    (here / 'foreign').mkdir()
    (here / 'foreign' / 'notes.txt').write_text('keep me')
    (here / 'empty.mcap').write_bytes(b'')
    (here / 'garbage.bin').write_bytes(bytes(rng.randrange(256) for _ in range(4096)))
    (here / 'cov.txt').write_text(
        ' '.join(rng.choice(BOUNDARY[:16] + ['0'] * 10) for _ in range(36))
    )
    rows = ['a,b,c'] + [','.join(_numbers(rng, rng.choice([3, 3, 3, 2, 4]))) for _ in range(6)]
    (here / 'rows.csv').write_text('\n'.join(rows) + '\n')
    (here / 'torques.csv').write_text(
        't,tx,ty,tz\n' + ''.join(f'{60 * i},{1e-7 + 1e-10 * i},0,0\n' for i in range(8))
    )
    import zarr

    zarr.open_group(str(here / 'group.zarr'), mode='w')


def _run(argv: list[str], here: Path) -> tuple[list[str], int, str]:
    p = run_cli(*argv, cwd=here, timeout=TIMEOUT_S)
    return argv, p.returncode, p.stderr


@pytest.mark.parametrize('command', sorted(ALL))
def test_cli_fuzz(command, tmp_path):
    rng = random.Random(f'{SEED}:{command}')
    dirs = []
    for i in range(len(ALL[command])):
        here = tmp_path / f'case{i}'
        here.mkdir()
        _files(here, rng)
        dirs.append(here)
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(_run, ALL[command], dirs))
    for argv, code, stderr in results:
        lines = [line for line in stderr.splitlines() if line.strip()]
        assert code in (0, 1, 2, 3) and 'Traceback' not in stderr, (argv, code, stderr[-2000:])
        if command in PER_PROBLEM or '--abc-csv' in argv:  # one line per problem, each one of ours
            assert all(line.startswith('sat-equilibria') for line in lines), (argv, stderr[-2000:])
            assert sum(': error:' in line for line in lines) <= 1, (argv, stderr[-2000:])
        else:
            assert len(lines) <= 1, (argv, code, stderr[-2000:])
        if code == 1:  # exit 1 is only "a log with undecodable messages" (and demo: not settled)
            assert command in ('replay', 'report', 'demo'), (argv, stderr)
    for here in dirs:
        shutil.rmtree(here, ignore_errors=True)


def test_the_cases_cover_every_subcommand():
    from sat_equilibria_ros.cli import COMMANDS

    assert set(ALL) == set(COMMANDS)
    assert sum(len(v) for v in ALL.values()) == sum(CASES.values())
