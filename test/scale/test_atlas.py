# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The region atlas (scale/atlas.py, ``sat-equilibria atlas``).

Every stored voxel against computations that do not use the atlas code — ``classify_batch`` on
voxel centres built here with numpy, the scalar dimensional solver on torques built here — and a
real ``distributed.LocalCluster`` against the in-process run.
"""

from __future__ import annotations

import json
from pathlib import Path
import subprocess
import sys

import numpy as np
import pytest
import sat_equilibria_ros
from sat_equilibria_ros.core.environment import CircularOrbit
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.regions import classify_batch
from sat_equilibria_ros.core.solve import solve_dimensional
from sat_equilibria_ros.errors import InputError
from sat_equilibria_ros.scale import atlas as atlas_module
from sat_equilibria_ros.scale.atlas import AtlasCube, build_atlas
from sat_equilibria_ros.scale.cluster import Where
import zarr

ROOT = Path(__file__).resolve().parents[2]
W0 = CircularOrbit.from_altitude(500e3).mean_motion


def _rotation(rx: float, ry: float, rz: float) -> np.ndarray:
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    X = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    Y = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    Z = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return Z @ Y @ X


#: principal moments 5, 8, 11 kg·m² about axes turned away from the body axes: P is not a
#: permutation
SPACECRAFT = Spacecraft(
    _rotation(0.3, -0.5, 0.8) @ np.diag([5.0, 8.0, 11.0]) @ _rotation(0.3, -0.5, 0.8).T
)
TORQUE_EXTENT = 7e-6  # N·m: the cube in (a, b, c) reaches ≈ 1–2, across every region


def _centres(R: int, E: float) -> np.ndarray:
    """Voxel centres built independently: midpoints of R equal cells of [−E, E]."""
    edges = np.linspace(-E, E, R + 1)
    return 0.5 * (edges[:-1] + edges[1:])


def _stored(path: Path) -> np.ndarray:
    return zarr.open_array(str(path), mode='r')[...]


def test_abc_cube_equals_classify_batch_on_voxel_centres_built_with_numpy(tmp_path):
    for R, E, chunk in (
        (33, float(np.sqrt(13 / 3)), 10),
        (24, 1.3, 7),
    ):  # blocks that do not divide R
        summary = build_atlas(AtlasCube(R, E), tmp_path / f'abc{R}.zarr', chunk=chunk)
        x = _centres(R, E)
        expected = classify_batch(*np.meshgrid(x, x, x, indexing='ij'))
        stored = _stored(tmp_path / f'abc{R}.zarr')
        assert stored.shape == (R, R, R) and stored.dtype == np.int8
        np.testing.assert_array_equal(stored, expected)
        assert summary.points == R**3
        assert len(np.unique(stored)) >= 4  # 0, 8, 16, 24 all present: a meaningful comparison


def test_torque_cube_equals_the_scalar_dimensional_solver_at_random_voxels(tmp_path):
    R = 36
    summary = build_atlas(
        AtlasCube(R, TORQUE_EXTENT, SPACECRAFT, W0), tmp_path / 't.zarr', chunk=16
    )
    stored = _stored(tmp_path / 't.zarr')
    x = _centres(R, TORQUE_EXTENT)
    rng = np.random.default_rng(3)
    idx = rng.integers(0, R, size=(300, 3))
    got = stored[idx[:, 0], idx[:, 1], idx[:, 2]]
    expected = [solve_dimensional(SPACECRAFT, x[list(i)], W0).count for i in idx]
    np.testing.assert_array_equal(got, expected)
    assert len(set(expected)) >= 3
    assert summary.kind == 'torque' and summary.units == 'N·m'


def test_fractions_sum_to_one_and_match_bincount_of_the_stored_array(tmp_path):
    summary = build_atlas(
        AtlasCube(30, TORQUE_EXTENT, SPACECRAFT, W0), tmp_path / 'f.zarr', chunk=8
    )
    stored = _stored(tmp_path / 'f.zarr')
    assert stored.min() >= 0  # every voxel written (the fill value is −1)
    bins = np.bincount(stored.ravel(), minlength=25)
    assert sum(summary.fractions.values()) == pytest.approx(1.0, abs=1e-12)
    assert {n: v for n, v in summary.voxels.items() if v} == {
        n: int(bins[n]) for n in np.flatnonzero(bins)
    }
    for n, f in summary.fractions.items():
        assert f == bins[n] / stored.size
    attrs = zarr.open_array(str(tmp_path / 'f.zarr'), mode='r').attrs
    assert attrs['fractions'] == {str(n): f for n, f in summary.fractions.items()}


def test_each_voxel_is_classified_once_for_store_and_fractions(tmp_path, monkeypatch):
    seen = []

    def counting(a, b, c):
        seen.append(np.broadcast(a, b, c).size)
        return classify_batch(a, b, c)

    monkeypatch.setattr(atlas_module, 'classify_batch', counting)
    build_atlas(AtlasCube(20), tmp_path / 'once.zarr', chunk=6)
    assert sum(seen) == 20**3 and len(seen) == 4**3


def test_a_local_cluster_of_two_worker_processes_writes_the_same_atlas(tmp_path):
    cube = AtlasCube(30, TORQUE_EXTENT, SPACECRAFT, W0)
    here = build_atlas(cube, tmp_path / 'here.zarr', chunk=8)
    done = []
    there = build_atlas(
        cube,
        tmp_path / 'there.zarr',
        chunk=8,
        where=Where(workers=2),
        progress=lambda n, total: done.append((n, total)),
    )
    np.testing.assert_array_equal(
        _stored(tmp_path / 'there.zarr'), _stored(tmp_path / 'here.zarr')
    )
    assert there.fractions == here.fractions and there.voxels == here.voxels
    assert there.workers == 2 and '2 worker processes' in there.where
    assert done[-1] == (64, 64) and len(done) == 64


def test_attributes_say_how_to_read_the_atlas_back(tmp_path):
    R, E = 26, 9e-6
    build_atlas(AtlasCube(R, E, SPACECRAFT, W0), tmp_path / 'r.zarr', chunk=9)
    z = zarr.open(str(tmp_path / 'r.zarr'), mode='r')
    attrs = dict(z.attrs)
    assert (
        attrs['kind'] == 'torque'
        and attrs['axes'] == ['Tx', 'Ty', 'Tz']
        and attrs['units'] == ['N·m'] * 3
    )
    assert attrs['resolution'] == R and attrs['extent'] == E and attrs['complete'] is True
    assert attrs['package_version'] == sat_equilibria_ros.__version__
    assert z.metadata.dimension_names == ('Tx', 'Ty', 'Tz')
    np.testing.assert_array_equal(attrs['inertia_kg_m2'], SPACECRAFT.inertia)
    # from the attributes alone: the spacecraft, the orbit and the voxel centres reproduce
    # stored counts
    sc = Spacecraft(np.array(attrs['inertia_kg_m2']))
    w0 = attrs['mean_motion_rad_s']
    n = attrs['resolution']
    centres = [(2 * i + 1 - n) * attrs['extent'] / n for i in range(n)]
    rng = np.random.default_rng(5)
    for i, j, k in rng.integers(0, n, size=(40, 3)):
        torque = [centres[i], centres[j], centres[k]]
        assert z[i, j, k] == solve_dimensional(sc, torque, w0).count
    abc = build_atlas(AtlasCube(4), tmp_path / 'abc.zarr')
    a_attrs = zarr.open_array(abc.out, mode='r').attrs
    assert (
        a_attrs['kind'] == 'abc'
        and a_attrs['axes'] == ['a', 'b', 'c']
        and 'inertia_kg_m2' not in a_attrs
    )


def test_bad_cubes_raise_input_error(tmp_path):
    with pytest.raises(InputError, match='equal'):
        AtlasCube(10, 1e-6, Spacecraft.from_principal(5.0, 5.0, 3.0), W0)
    for bad in (1, 0, 2.5):
        with pytest.raises(InputError, match='resolution'):
            AtlasCube(bad)  # type: ignore[arg-type]
    for bad in (0.0, -1.0, float('nan'), float('inf')):
        with pytest.raises(InputError):
            AtlasCube(10, bad)
    with pytest.raises(InputError, match='mean motion'):
        AtlasCube(10, 1e-6, SPACECRAFT)
    (tmp_path / 'other').mkdir()
    (tmp_path / 'other' / 'notes.txt').write_text('keep me')
    with pytest.raises(InputError, match='not a Zarr store'):
        build_atlas(AtlasCube(4), tmp_path / 'other', overwrite=True)
    assert (tmp_path / 'other' / 'notes.txt').read_text() == 'keep me'


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, '-m', 'sat_equilibria_ros', 'atlas', *args],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
    )


def test_cli_writes_an_atlas_and_prints_a_json_summary(tmp_path):
    out = tmp_path / 'cli.zarr'
    p = _cli('--resolution', '20', '--chunk', '8', '--out', str(out), '--progress')
    assert p.returncode == 0, p.stderr
    rec = json.loads(p.stdout)
    stored = _stored(out)
    x = _centres(20, float(np.sqrt(13 / 3)))
    np.testing.assert_array_equal(stored, classify_batch(*np.meshgrid(x, x, x, indexing='ij')))
    assert rec['points'] == 8000 and rec['kind'] == 'abc' and rec['out'] == str(out)
    assert {int(k): v for k, v in rec['voxels'].items() if v} == {
        int(n): int(v) for n, v in zip(*np.unique(stored, return_counts=True))
    }
    assert '27/27 blocks' in p.stderr
    p = _cli(
        '--resolution',
        '12',
        '--inertia-tensor',
        *map(str, SPACECRAFT.inertia[[0, 1, 2, 0, 0, 1], [0, 1, 2, 1, 2, 2]]),
        '--torque-extent',
        str(TORQUE_EXTENT),
        '--altitude',
        '500e3',
        '--out',
        str(out),
        '--overwrite',
    )
    assert p.returncode == 0, p.stderr
    rec = json.loads(p.stdout)
    assert rec['kind'] == 'torque' and rec['points'] == 12**3 and p.stderr == ''
    x = _centres(12, TORQUE_EXTENT)
    stored = _stored(out)
    for i, j, k in ((0, 0, 0), (3, 7, 11), (6, 5, 6), (11, 2, 4)):
        assert stored[i, j, k] == solve_dimensional(SPACECRAFT, [x[i], x[j], x[k]], W0).count


def test_cli_bad_input_exits_2_with_one_line(tmp_path):
    full = tmp_path / 'full.zarr'
    full.mkdir()
    (full / 'x').write_text('')
    out = str(tmp_path / 'new.zarr')
    cases = {
        '--resolution': ['--resolution', '1', '--out', out],
        '--extent': ['--resolution', '8', '--extent', '0', '--out', out],
        'positive': ['--resolution', '8', '--extent', '-2', '--out', out],
        '--torque-extent': [
            '--resolution',
            '8',
            '--inertia',
            '4',
            '7',
            '12',
            '--torque-extent',
            '-1e-6',
            '--mean-motion',
            '1e-3',
            '--out',
            out,
        ],
        'orbit': [
            '--resolution',
            '8',
            '--inertia',
            '4',
            '7',
            '12',
            '--torque-extent',
            '1e-6',
            '--out',
            out,
        ],
        'not empty': ['--resolution', '8', '--out', str(full)],
        'not a Zarr store': ['--resolution', '8', '--out', str(full), '--overwrite'],
        'equal': [
            '--resolution',
            '8',
            '--inertia',
            '5',
            '5',
            '3',
            '--torque-extent',
            '1e-6',
            '--altitude',
            '5e5',
            '--out',
            out,
        ],
    }
    for needle, args in cases.items():
        p = _cli(*args)
        assert p.returncode == 2, (args, p.stderr)
        assert p.stdout == '' and len(p.stderr.strip().splitlines()) == 1, (args, p.stderr)
        assert p.stderr.startswith('sat-equilibria: error:') and needle in p.stderr, (
            args,
            p.stderr,
        )
    assert not Path(out).exists() and [f.name for f in full.iterdir()] == ['x']


def test_the_cli_loads_dask_only_for_the_atlas_command():
    code = (
        'import sys\nfrom sat_equilibria_ros.cli import build_parser, main\nbuild_parser()\n'
        "main(['solve', '--abc', '0.1', '0.2', '0.3', '--json'])\n"
        "print(sorted({m.split('.')[0] for m in sys.modules} & {'dask', 'distributed', 'zarr'}), "
        'file=sys.stderr)'
    )
    p = subprocess.run(
        [sys.executable, '-c', code], capture_output=True, text=True, timeout=120, cwd=ROOT
    )
    assert p.returncode == 0 and json.loads(p.stdout)['count'] == 24
    assert p.stderr.strip() == '[]'
