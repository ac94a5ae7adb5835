# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 17 item 4: hostile command-line arguments, each repro of the issue as a test.

Every one is refused (or answered) before any work, with one line on stderr and the documented exit
code, and what is on disk is never replaced or deleted unless it is this command's own.
"""

from __future__ import annotations

import json
import math
import time

import pytest
from sat_equilibria_ros.core.uncertainty.summary import wilson

from .process import assert_one_line_error, run_cli

UNC = [
    'uncertainty',
    '--inertia',
    '12',
    '10',
    '6',
    '--torque',
    '1e-7',
    '0',
    '0',
    '--mean-motion',
    '0.0011',
]


# ----------------------------------------------------------------------------- sizes and memory


@pytest.mark.parametrize(
    'sizes',
    [
        ['--samples', '1000000000000000'],
        ['--samples', '1e15'],
        ['--samples', '100000000', '--chunk', '1'],
        ['--samples', '1000000000', '--chunk', '1000000000'],
        ['--samples', '1e9', '--chunk', '1e9'],
        ['--samples', '10', '--workers', '100000'],
    ],
)
def test_a_run_beyond_the_memory_budget_is_refused_before_any_work(sizes):
    t0 = time.monotonic()
    p = run_cli(*UNC, '--torque-sigma', '1e-8', '1e-8', '1e-8', *sizes, timeout=60)
    line = assert_one_line_error(p, 2, 'memory', 'limit')
    assert 'GiB' in line and time.monotonic() - t0 < 30


def test_sample_counts_may_be_written_like_floats_but_are_whole_numbers():
    p = run_cli(*UNC, '--samples', '1.5', timeout=60)
    assert_one_line_error(p, 2, '--samples', 'whole number')
    p = run_cli(*UNC, '--samples', '2e1', '--regions-only', timeout=120)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)['samples'] == 20


def test_atlas_grid_beyond_the_memory_budget_or_the_block_limit_is_refused(tmp_path):
    p = run_cli(
        'atlas',
        '--resolution',
        '2560',
        '--chunk',
        '20',
        '--out',
        str(tmp_path / 'a.zarr'),
        timeout=60,
    )
    assert_one_line_error(p, 2, 'memory', 'limit')
    p = run_cli(
        'atlas',
        '--resolution',
        '5000',
        '--chunk',
        '2',
        '--out',
        str(tmp_path / 'a.zarr'),
        timeout=60,
    )
    assert_one_line_error(p, 2, 'blocks')
    assert not (tmp_path / 'a.zarr').exists()


# ----------------------------------------------------------------------------- seeds and addresses


@pytest.mark.parametrize('seed', ['-1', '1.5', str(2**128), 'x'])
def test_bad_seeds_are_one_line(seed):
    p = run_cli(*UNC, '--samples', '10', '--seed', seed, timeout=60)
    assert_one_line_error(p, 2, '--seed')


@pytest.mark.parametrize(
    'address',
    [
        'notanaddress',
        'tcp://[::1',
        'tcp://host',
        'tcp://host:99999',
        'tcp://:8786',
        'foo://host:1',
        'tcp://h:abc',
        'inproc://x',
        'tcp://::1:8786',
    ],
)
def test_bad_scheduler_addresses_are_one_line_before_any_connection(address, tmp_path):
    p = run_cli(*UNC, '--samples', '10', '--scheduler', address, timeout=60)
    assert_one_line_error(p, 2, 'scheduler address')
    p = run_cli(
        'atlas',
        '--resolution',
        '4',
        '--scheduler',
        address,
        '--out',
        str(tmp_path / 'x.zarr'),
        timeout=60,
    )
    assert_one_line_error(p, 2, 'scheduler address')
    assert not (tmp_path / 'x.zarr').exists()


def test_argparse_errors_are_one_line():
    p = run_cli(*UNC, '--samples', 'many', timeout=60)
    assert_one_line_error(p, 2, '--samples')
    p = run_cli('solve', '--abc', '1', timeout=60)
    assert_one_line_error(p, 2, '--abc')
    p = run_cli('no-such-command', timeout=60)
    assert_one_line_error(p, 2, 'invalid choice')


# ----------------------------------------------------------------------------- output directories

ALL_IN_ONE_REGION = [*UNC, '--torque-sigma', '1e-8', '1e-8', '1e-8', '--samples', '2000']


def test_every_sample_in_one_region_gives_a_summary_and_a_picture(tmp_path):
    """
    With p = 1, the Wilson upper bound rounded below p.

    Matplotlib then refused the negative error bar.
    """
    out = tmp_path / 'u'
    p = run_cli(*ALL_IN_ONE_REGION, '--out', str(out), timeout=180)
    assert p.returncode == 0 and 'Traceback' not in p.stderr, p.stderr
    s = json.loads(p.stdout)
    region = s['p_region']
    assert region['p'] == 1.0 and region['low'] <= region['p'] <= region['high'] == 1.0
    assert json.loads((out / 'summary.json').read_text())['p_region'] == region
    assert (out / 'uncertainty.png').read_bytes()[:4] == b'\x89PNG'


def test_wilson_bounds_bracket_the_estimate():
    for n in [*range(1, 400), 2000, 65_536, 10**6, 10**9]:
        for k in {0, 1, n // 3, n - 1, n}:
            if 0 <= k <= n:
                p, lo, hi = wilson(k, n)
                assert 0.0 <= lo <= p <= hi <= 1.0, (k, n, lo, p, hi)
    assert all(math.isnan(v) for v in wilson(0, 0))


def test_out_over_an_earlier_run_needs_overwrite_and_replaces_only_that_run(tmp_path):
    out = tmp_path / 'u'
    first = run_cli(*UNC, '--samples', '50', '--seed', '1', '--out', str(out), timeout=180)
    assert first.returncode == 0, first.stderr
    summary, part = (
        (out / 'summary.json').read_text(),
        (out / 'samples' / 'part-000000.parquet').read_bytes(),
    )
    again = run_cli(*UNC, '--samples', '60', '--seed', '2', '--out', str(out), timeout=60)
    assert_one_line_error(again, 2, 'earlier run', '--overwrite')
    assert (out / 'summary.json').read_text() == summary  # untouched
    assert (out / 'samples' / 'part-000000.parquet').read_bytes() == part
    replaced = run_cli(
        *UNC, '--samples', '60', '--seed', '2', '--out', str(out), '--overwrite', timeout=180
    )
    assert replaced.returncode == 0, replaced.stderr
    assert json.loads((out / 'summary.json').read_text())['samples'] == 60


def test_out_never_touches_what_it_did_not_write(tmp_path):
    out = tmp_path / 'u'
    out.mkdir()
    (out / 'notes.txt').write_text('keep me')
    (out / 'samples').mkdir()
    (out / 'samples' / 'part-000000.parquet').write_text('not a Parquet file of ours')
    for extra in ([], ['--overwrite']):
        p = run_cli(*UNC, '--samples', '10', '--out', str(out), *extra, timeout=60)
        assert_one_line_error(p, 2, 'does not write')
        assert (out / 'notes.txt').read_text() == 'keep me'
        assert (
            out / 'samples' / 'part-000000.parquet'
        ).read_text() == 'not a Parquet file of ours'
        assert not (out / 'summary.json').exists()
    (tmp_path / 'file').write_text('x')
    p = run_cli(*UNC, '--samples', '10', '--out', str(tmp_path / 'file'), timeout=60)
    assert_one_line_error(p, 2, 'not a directory')
    p = run_cli(*UNC, '--samples', '10', '--out', str(tmp_path / 'file' / 'below'), timeout=60)
    assert_one_line_error(p, 2, 'not a directory')


def test_atlas_overwrite_replaces_only_an_atlas(tmp_path):
    import zarr

    group = tmp_path / 'g.zarr'
    zarr.open_group(str(group), mode='w').create_array('x', shape=(2,), dtype='i1')
    before = sorted(p.relative_to(group) for p in group.rglob('*'))
    p = run_cli('atlas', '--resolution', '4', '--out', str(group), '--overwrite', timeout=60)
    assert_one_line_error(p, 2, 'not a Zarr store of an atlas')
    assert sorted(p.relative_to(group) for p in group.rglob('*')) == before
    assert zarr.open_group(str(group), mode='r')['x'].shape == (2,)
    # an array that is not an atlas either
    other = tmp_path / 'o.zarr'
    zarr.create_array(store=str(other), shape=(3,), dtype='i1')
    p = run_cli('atlas', '--resolution', '4', '--out', str(other), '--overwrite', timeout=60)
    assert_one_line_error(p, 2, 'not a Zarr store of an atlas')
    # an atlas is replaced
    atlas = tmp_path / 'a.zarr'
    assert run_cli('atlas', '--resolution', '4', '--out', str(atlas), timeout=120).returncode == 0
    p = run_cli('atlas', '--resolution', '6', '--out', str(atlas), '--overwrite', timeout=120)
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)['resolution'] == 6
    assert zarr.open_array(str(atlas), mode='r').shape == (6, 6, 6)


# -------------------------------------------------------------------------- pictures and gyrostats


def test_gyrostat_map_checks_its_output_suffix_before_the_map(tmp_path):
    t0 = time.monotonic()
    p = run_cli(
        'gyrostat-map',
        '--inertia',
        '10',
        '12',
        '3',
        '--mean-motion',
        '1.1e-3',
        '--out',
        str(tmp_path / 'a.xyz'),
        timeout=60,
    )  # the default 60 × 60 map would take minutes
    assert_one_line_error(p, 2, 'suffix')
    assert time.monotonic() - t0 < 30 and not (tmp_path / 'a.xyz').exists()


@pytest.mark.parametrize(
    'command',
    [
        ['map', '--a', '0.1', '--resolution', '11'],
        [
            'torque-map',
            '--inertia',
            '10',
            '12',
            '3',
            '--mean-motion',
            '1.1e-3',
            '--extent-nm',
            '1e-6',
            '--resolution',
            '11',
        ],
    ],
)
def test_maps_check_their_output_before_the_map(command, tmp_path):
    p = run_cli(*command, '--out', str(tmp_path / 'm.xyz'), timeout=60)
    assert_one_line_error(p, 2, 'suffix')
    p = run_cli(*command, '--out', str(tmp_path / 'no' / 'such' / 'm.png'), timeout=60)
    assert_one_line_error(p, 2, 'no directory')


def test_report_checks_its_output_before_reading(tmp_path):
    p = run_cli(
        'report', str(tmp_path / 'missing.mcap'), '--out', str(tmp_path / 'r.txt'), timeout=60
    )
    assert_one_line_error(p, 2, 'suffix')


def test_solve_gyrostat_with_equal_moments_is_a_solver_failure_exit_3():
    p = run_cli(
        'solve',
        '--inertia',
        '10',
        '10',
        '3',
        '--rotor-momentum',
        '0',
        '0',
        '0',
        '--mean-motion',
        '0.0011',
        timeout=120,
    )
    assert_one_line_error(p, 3, 'two principal moments are equal', 'completeness NOT proved')


def test_gyrostat_map_with_equal_moments_exits_3_before_the_map(tmp_path):
    t0 = time.monotonic()
    p = run_cli(
        'gyrostat-map',
        '--inertia',
        '10',
        '10',
        '3',
        '--mean-motion',
        '0.0011',
        '--out',
        str(tmp_path / 'g.png'),
        timeout=60,
    )
    assert_one_line_error(p, 3, 'two principal moments are equal', 'completeness NOT proved')
    assert time.monotonic() - t0 < 30 and not (tmp_path / 'g.png').exists()


@pytest.mark.parametrize('orbits', ['nan', 'inf', '-1', '0', '1e308'])
def test_demo_orbits_are_checked_before_ros_starts(orbits, tmp_path):
    p = run_cli('demo', '--orbits', orbits, '--out', str(tmp_path / 'd'), timeout=60)
    assert_one_line_error(p, 2, '--orbits')
    assert not (tmp_path / 'd').exists()


def test_ctrl_c_is_one_line_and_exit_130(monkeypatch, capsys):
    """A Ctrl-C (KeyboardInterrupt) in any command: 'interrupted', status 130 (128 + SIGINT)."""
    from sat_equilibria_ros import cli

    def interrupted(args, out):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli.COMMANDS['solve'], 'run', interrupted)
    with pytest.raises(SystemExit) as exit_info:
        cli.main(['solve', '--abc', '0.1', '0', '0'])
    assert exit_info.value.code == 130
    captured = capsys.readouterr()
    assert captured.err == 'sat-equilibria: interrupted\n'
    assert captured.out == ''
