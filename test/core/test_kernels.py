# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The compiled kernels (core/kernels) equal the numpy reference point for point.

Random points, the axes and their fold values, the bound 13/3, diagonals, tiny torques, and points
on and within 1e-15..1e-5 of fold surfaces; where the compiled fast path is unsure, the numpy exact
path decides (so both paths give that path's count).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
from sat_equilibria_ros.core import kernels, regions
from sat_equilibria_ros.core.solve import solve
from sat_equilibria_ros.core.solve.spectral import TrigPolynomial

mod = kernels.load()
needs_numba = pytest.mark.skipif(
    mod is None, reason='numba not installed (the numpy path alone runs)'
)


def numpy_count(P: np.ndarray) -> np.ndarray:
    """
    Return the reference counts: regions._count_fast in its own chunks.

    That is the numpy fast path + the exact path.
    """
    return np.concatenate(
        [regions._count_fast(*P[i:i + 16384].T) for i in range(0, len(P), 16384)]
    )


def compiled(P: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a, b, c = (np.ascontiguousarray(P[:, k]) for k in range(3))
    count, exact = np.empty(len(P), dtype=np.int64), np.empty(len(P), dtype=np.uint8)
    assert mod is not None
    mod.count_fast(a, b, c, count, exact)
    return regions._count_compiled(mod.count_fast, a, b, c), exact.view(bool)


def special_points() -> np.ndarray:
    t = np.concatenate(
        [np.linspace(-2.6, 2.6, 2081), [0.5, 1.5, 2.0, -0.5, -1.5, -2.0, math.sqrt(13 / 3)]]
    )
    t = np.concatenate(
        [
            t,
            [
                f * (1 + e)
                for f in (0.5, 1.5, 2.0, -0.5, -1.5, -2.0, math.sqrt(13 / 3))
                for e in (1e-15, -1e-15, 1e-12, -1e-12, 1e-9, -1e-9, 1e-6, -1e-6)
            ],
        ]
    )
    z = np.zeros_like(t)
    pts = [
        np.stack(v, axis=1)
        for v in (
            (t, z, z),
            (z, t, z),
            (z, z, t),
            (t, t, t),
            (t, t, z),
            (t, -t, z),
            (t, z, -t),
            (t, t, -t),
            (1e-9 * t, 1e-9 * t, 1e-9 * t),
        )
    ]
    # the bound a² + b² + c² = 13/3 on abc = −35/27 and around it
    base = np.array([math.sqrt(7) / 3, math.sqrt(7) / 3, -5 / 3])
    bound = [
        np.roll(base * s, k) * (1 + e)
        for s in ([1, 1, 1], [-1, -1, 1], [-1, 1, -1], [1, -1, -1])
        for k in range(3)
        for e in (0.0, 1e-15, -1e-15, -1e-14, -1e-12, 1e-14, -1e-7, 1e-7, -1e-6)
    ]
    pts.append(np.array(bound))
    pts.append(np.zeros((1, 3)))
    return np.concatenate(pts)


def fold_points(n: int = 120, seed: int = 5) -> np.ndarray:
    """
    Return points on fold surfaces and points near them.

    On the folds: regions.project_to_fold from random starts; near them: at distances
    1e-15..1e-5 from them along the fold's normal and along random directions.
    """
    rng = np.random.default_rng(seed)
    folds, normals = [], []
    while len(folds) < n:
        p = rng.uniform(-1.6, 1.6, 3)
        poly = TrigPolynomial.from_abc(*p)
        if poly.rho <= 0.0:
            continue
        crit = poly.critical_points()
        if not crit:
            continue
        found = regions.project_to_fold(p, crit[rng.integers(len(crit))], give_up_beyond=1.0)
        if found is None:
            continue
        q = np.array(found[0])
        t = list(TrigPolynomial.from_abc(*q).critical_points())
        g = min((abs(regions.f_gradient(*q, x)[0]), x) for x in t)[1]
        normals.append(np.array(regions.f_gradient(*q, g)[1]))
        folds.append(q)
    out = [np.array(folds)]
    for F, N in zip(folds, normals):
        N = N / np.linalg.norm(N)
        for d in (1e-15, 1e-13, 1e-11, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5):
            r = rng.normal(size=3)
            out.append(np.array([F + d * N, F - d * N, F + d * r / np.linalg.norm(r)]))
    return np.concatenate(out)


@needs_numba
def test_compiled_count_equals_numpy_on_random_points():
    rng = np.random.default_rng(11)
    P = np.concatenate(
        [
            rng.uniform(-2.2, 2.2, (400_000, 3)),
            rng.uniform(-0.3, 0.3, (100_000, 3)),
            rng.normal(scale=1e-4, size=(20_000, 3)),
        ]
    )
    n, _ = compiled(P)
    np.testing.assert_array_equal(n, numpy_count(P))


@needs_numba
def test_compiled_count_equals_numpy_and_the_scalar_solver_on_special_sets():
    P = special_points()
    n, _ = compiled(P)
    np.testing.assert_array_equal(n, numpy_count(P))
    np.testing.assert_array_equal(n, [solve(*p).count for p in P])


@needs_numba
def test_compiled_count_equals_numpy_on_and_near_folds_and_defers_to_the_exact_path():
    P = fold_points()
    n, unsure = compiled(P)
    np.testing.assert_array_equal(n, numpy_count(P))
    # within 1e-9 of a fold the fast path must not decide: the exact numpy path did
    near = np.zeros(len(P), dtype=bool)
    near[:120] = True
    assert unsure[near].all()
    np.testing.assert_array_equal(n[unsure], regions._count_chunk(*P[unsure].T))
    assert not unsure.all()  # and farther away it does decide


@needs_numba
def test_classify_batch_uses_the_compiled_kernel_and_the_switch_turns_it_off(monkeypatch):
    rng = np.random.default_rng(2)
    P = rng.uniform(-2.2, 2.2, (5000, 3))
    calls = []
    real = regions._count_compiled

    def spy(*args):
        calls.append(1)
        return real(*args)

    monkeypatch.setattr(regions, '_count_compiled', spy)
    on = regions.classify_batch(*P.T)
    assert calls
    monkeypatch.setenv('SAT_EQUILIBRIA_NUMBA', '0')
    calls.clear()
    off = regions.classify_batch(*P.T)
    assert not calls
    np.testing.assert_array_equal(on, off)


@pytest.mark.parametrize(
    'points, loads',
    [
        (10, False),
        (kernels.AUTOLOAD_POINTS - 1, False),
        (kernels.AUTOLOAD_POINTS, mod is not None),
    ],
)
def test_only_big_batches_load_numba_themselves(points, loads):
    """
    A node's small batches never pay numba's import; a batch tool's chunk does.

    The small batches: the boundary search's 4608 points, a Monte Carlo of 1000. The chunk pays
    it unless something loaded numba before.
    """
    code = (
        'import sys, numpy as np; from sat_equilibria_ros.core.regions import classify_batch; '
        'from sat_equilibria_ros.core.solve.batch import solve_batch; '
        f'classify_batch(np.zeros({points}), 0.1, 0.2); '
        f'solve_batch(np.zeros({points}), 0.1, 0.2); '
        "print('numba' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, '-c', code],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, 'SAT_EQUILIBRIA_NUMBA': '1'},
    )
    assert out.stdout.strip() == str(loads)


@needs_numba
def test_warm_in_background_loads_every_kernel(monkeypatch):
    # a state of its own: the kernels it loads (the gyrostat's tracker among them) are not left
    # loaded for the tests after it, which test the numpy paths
    monkeypatch.setattr(kernels, '_state', dict(kernels._state))
    thread = kernels.warm_in_background()
    thread.join(timeout=120)
    assert not thread.is_alive()
    assert kernels.load('regions') is not None and kernels.load('solve') is not None
    assert kernels.loaded('track') is not None and kernels.loaded('hurwitz') is not None


def test_the_cache_key_follows_a_kernels_compile_options():
    # an edit of a decorator's options only (fastmath, say) must not load the old binary
    numba = pytest.importorskip('numba')
    import types

    def kernel(x):
        return x + 1.0

    keys = []
    for options in ({}, {'fastmath': True}):
        mod = types.ModuleType('fake_kernels')
        fn = types.FunctionType(kernel.__code__, {}, 'kernel')
        fn.__module__ = 'fake_kernels'
        mod.kernel = numba.njit(**options)(fn)
        keys.append(kernels.code_fingerprint(mod))
    assert keys[0] != keys[1]


_KEYS = r"""
import importlib, json, sys
for name in sys.argv[1:]:
    importlib.import_module(name)  # another import history first
from sat_equilibria_ros.core import kernels
keys = {}
for n, leaf in kernels._MODULES.items():
    mod = importlib.import_module(f'sat_equilibria_ros.core.kernels.{leaf}')
    deps = [importlib.import_module(f'..{d}', kernels.__name__) for d in mod.DEPENDS]
    keys[n] = kernels.code_fingerprint(mod, *deps)
print(json.dumps(keys))
"""


@needs_numba
def test_the_cache_key_is_the_same_in_every_process():
    # a key that followed the string hash (a set's repr: fastmath={'nsz', ...}) or the import
    # history would make most processes miss numba's cache and compile again
    runs = []
    for seed, first in (('1', []), ('2', ['scipy.spatial.transform', 'json']), ('3', ['numba'])):
        out = subprocess.run(
            [sys.executable, '-c', _KEYS, *first],
            capture_output=True,
            text=True,
            check=True,
            env={**os.environ, 'PYTHONHASHSEED': seed},
        )
        runs.append(json.loads(out.stdout))
    assert runs[0] == runs[1] == runs[2] and set(runs[0]) == set(kernels._MODULES)


_COLD = r"""
import json
from sat_equilibria_ros.core import kernels
before = kernels.cold('regions')
mod = kernels.load('regions')
stats = [d.stats for d in kernels._dispatchers(mod)]
hits = sum(n for s in stats for n in s.cache_hits.values())
misses = sum(n for s in stats for n in s.cache_misses.values())
print(json.dumps([before, kernels.cold('regions'), hits, misses]))
"""


@needs_numba
def test_cold_says_whether_loading_would_compile(tmp_path):
    # a fresh cache: cold, a compile (misses); the next process (another string hash): not cold,
    # loaded from the cache (hits, no miss); the kernels switched off: None
    env = {**os.environ, 'NUMBA_CACHE_DIR': str(tmp_path), 'SAT_EQUILIBRIA_NUMBA': '1'}
    runs = []
    for seed in ('1', '2'):
        out = subprocess.run(
            [sys.executable, '-c', _COLD],
            capture_output=True,
            text=True,
            check=True,
            env={**env, 'PYTHONHASHSEED': seed},
        )
        runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
    (cold1, after1, hits1, misses1), (cold2, after2, hits2, misses2) = runs
    assert cold1 is True and after1 is False and misses1 > 0
    assert cold2 is False and after2 is False and hits2 > 0 and misses2 == 0
    code = 'from sat_equilibria_ros.core import kernels; print(kernels.cold("regions"))'
    off = subprocess.run(
        [sys.executable, '-c', code],
        capture_output=True,
        text=True,
        check=True,
        env={**env, 'SAT_EQUILIBRIA_NUMBA': '0'},
    )
    assert off.stdout.strip() == 'None'


def test_the_cache_key_follows_defaults_closures_and_numpy_scalars():
    # what numba compiles from besides the byte code: default arguments, closure cells (values
    # and functions), numpy scalar globals (their type too); the module's dunders do not count
    import types

    def make(k: float, cell: float, scalar, doc: str) -> types.ModuleType:
        def outer():
            c = cell

            def f(x, y=k):
                return x + y + c

            return f

        mod = types.ModuleType('fake_kernels', doc)
        fn = outer()
        fn.__module__ = 'fake_kernels'
        mod.f, mod.N = fn, scalar
        mod.__cached__ = f'/somewhere/{doc}.pyc'
        return mod

    base = kernels.code_fingerprint(make(3.0, 1.0, np.int64(1), 'a'))
    assert kernels.code_fingerprint(make(4.0, 1.0, np.int64(1), 'a')) != base  # a default
    assert kernels.code_fingerprint(make(3.0, 2.0, np.int64(1), 'a')) != base  # a closure cell
    assert kernels.code_fingerprint(make(3.0, 1.0, np.int64(2), 'a')) != base  # a scalar
    assert kernels.code_fingerprint(make(3.0, 1.0, np.float32(1), 'a')) != base  # its type
    assert kernels.code_fingerprint(make(3.0, 1.0, np.int64(1), 'b')) == base  # dunders only
