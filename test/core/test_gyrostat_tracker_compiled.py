# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 22: the compiled lockstep tracker (``core/kernels/_track_nb.py``) against its numpy twin.

Point for point on random families (rotor momenta and torques over four decades, warm segments
between two targets), at targets within ~1e-9 of a fold (the endgame), at a principal-axis
rotor momentum (a path constant in s) and at a singular start: the endpoints both reach equal
to far below the corrector's tolerance, and nearly every run the same step for step (see
``_same`` for the few that rounding decides).
Then the tracker module's own independent checks — the previous solver's answers and
certificates, mirror pairs, an exact fold said incomplete — run again with the compiled
tracker.  The kernel is loaded for this module only (``_state`` restored after it), so the other
tests keep testing the numpy path.
"""

from __future__ import annotations

import numpy as np
import pytest
from sat_equilibria_ros.core import kernels
from sat_equilibria_ros.core.gyrostat import reduced as R
from sat_equilibria_ros.core.gyrostat import solve_gyrostat
from sat_equilibria_ros.core.gyrostat import tracker as T

from . import test_gyrostat_tracker as numpy_tests


@pytest.fixture(scope='module', autouse=True)
def compiled():
    if not kernels.enabled():
        pytest.skip('SAT_EQUILIBRIA_NUMBA=0')
    pytest.importorskip('numba')
    before = kernels._state.get('track', 'absent')
    from sat_equilibria_ros.core.kernels import _track_nb

    _track_nb.warm()  # a kernel that does not compile fails here (load() would say None)
    mod = kernels.load('track')
    assert mod is not None
    yield mod
    if before == 'absent':
        kernels._state.pop('track', None)
    else:
        kernels._state['track'] = before


def _both(fam, w0, monkeypatch):
    assert kernels.loaded('track') is not None
    fast = T.track(fam, w0)
    with monkeypatch.context() as mp:
        mp.setenv('SAT_EQUILIBRIA_NUMBA', '0')
        assert kernels.loaded('track') is None
        ref = T.track(fam, w0)
    return fast, ref


def _same(fast, ref, tol: float = 1e-9) -> bool:
    """
    Check the endpoints both reached agree; return whether the runs are the same step for step.

    The inverses differ in the last bits (numpy's LAPACK, Gauss–Jordan here), so a step that
    lands exactly on an acceptance threshold could go either way; since the radius estimate no
    longer collapses where an odd coefficient vanishes (κ on or near an axis), 300 of 300 random
    families ran step for step alike (before: a few families' step sequences were decided by
    rounding).  The certificates afterwards judge every endpoint either way.
    """
    both = fast.reached & ref.reached
    if both.any():
        size = 1.0 + np.abs(ref.w[both]).max()
        assert np.abs(fast.w[both] - ref.w[both]).max() <= tol * size
        assert np.allclose(fast.Jinv[both], ref.Jinv[both], rtol=1e-6, atol=1e-8 * size)
    return bool(
        np.array_equal(fast.reached, ref.reached)
        and np.array_equal(fast.diverged, ref.diverged)
        and fast.steps == ref.steps
    )


def _family(rng):
    """Return a random target (``random_target``, |κ| up to 10^1.7) and a γ of the arc."""
    A, h, kap, tau = numpy_tests.random_target(rng, top=1.7)
    return A, h, kap, tau, T.GAMMAS[int(rng.integers(len(T.GAMMAS)))]


def test_random_families_track_alike(monkeypatch):
    rng = np.random.default_rng(22)
    alike = 0
    for _ in range(60):
        A, h, kap, tau, g = _family(rng)
        fam = T.LinearFamily.segment(T.hessian_matrix(A, h), np.zeros(3), np.zeros(3), kap, tau, g)
        alike += _same(*_both(fam, T.permutation_start()[::2], monkeypatch))
    assert alike >= 58  # step for step in nearly all (see _same); 60 of 60 measured


def test_warm_segments_track_alike(monkeypatch):
    # from a target's own certified solutions to a neighbour (a sweep's step)
    rng = np.random.default_rng(23)
    for _ in range(15):
        A, h, kap, tau, g = _family(rng)
        first = R._solve_reduced(A, h, kap, tau)
        if not first.report.certified or first.report.warm_start is None:
            continue
        ws = first.report.warm_start
        k1 = kap * (1.0 + 0.02 * rng.normal(size=3))
        fam = T.LinearFamily.segment(T.hessian_matrix(A, h), ws.kappa, ws.tau, k1, tau, g)
        fast, ref = _both(fam, ws.half, monkeypatch)
        _same(fast, ref)
        assert fast.reached.sum() == ref.reached.sum() == len(ws.half)


@pytest.mark.parametrize('case', range(len(numpy_tests.NEAR_FOLDS)))
def test_near_folds_track_alike_endgame_included(case, monkeypatch):
    A, h, kap, tau = (
        np.array(v) if isinstance(v, list) else v for v in numpy_tests.NEAR_FOLDS[case]
    )
    fam = T.LinearFamily.segment(
        T.hessian_matrix(A, h), np.zeros(3), np.zeros(3), kap, tau, T.GAMMAS[0]
    )
    # near a fold the endpoints are nearly singular: equal to the corrector's floor there; every
    # path reached on both (the endgame's job)
    fast, ref = _both(fam, T.permutation_start()[::2], monkeypatch)
    _same(fast, ref, tol=1e-6)
    assert fast.reached.all() and ref.reached.all()


def test_special_families_track_alike(monkeypatch):
    A = np.array([10.0, 12.0, 3.0]) / (25.0 / 3.0)
    G = T.hessian_matrix(A, 1.0)
    w0 = T.permutation_start()[::2]
    # κ along a principal axis: the paths with y ∥ κ are solutions for every s (w_k = 0)
    fam = T.LinearFamily.segment(
        G, np.zeros(3), np.zeros(3), [0.0, 0.7, 0.0], np.zeros(3), T.GAMMAS[1]
    )
    fast, ref = _both(fam, w0, monkeypatch)
    _same(fast, ref)
    assert fast.reached.all() and ref.reached.all()
    # a start with one singular point (an equal-moment pair: the permutation frames singular)
    Gs = T.hessian_matrix(np.array([1.0, 1.0, 1.0]), 1.0)
    fam = T.LinearFamily.segment(
        Gs, np.zeros(3), np.zeros(3), [0.3, 0.1, 0.2], np.zeros(3), T.GAMMAS[0]
    )
    fast, ref = _both(fam, w0, monkeypatch)
    assert _same(fast, ref)  # the same paths fail at the singular start
    assert not ref.reached.all()
    # a huge rotor momentum: large solutions, rounding floors of |κ|², some paths to infinity
    fam = T.LinearFamily.segment(
        G, np.zeros(3), np.zeros(3), [3e3, -2e3, 1e3], np.zeros(3), T.GAMMAS[0]
    )
    fast, ref = _both(fam, w0, monkeypatch)
    _same(fast, ref, tol=1e-7)
    assert fast.reached.sum() == ref.reached.sum() and fast.diverged.sum() == ref.diverged.sum()


def test_the_compiled_solver_gives_the_numpy_solvers_answers(monkeypatch):
    from sat_equilibria_ros.core.environment import TidalEnvironment
    from sat_equilibria_ros.core.model import Spacecraft

    sc = Spacecraft.from_principal(10.0, 12.0, 3.0)
    env = TidalEnvironment.circular(1.1e-3)
    rng = np.random.default_rng(24)
    for _ in range(12):
        k = rng.normal(size=3) * 1.1e-3 * 8.0 * 10 ** rng.uniform(-1, 1)
        fast = solve_gyrostat(sc, k, env)
        with monkeypatch.context() as mp:
            mp.setenv('SAT_EQUILIBRIA_NUMBA', '0')
            ref = solve_gyrostat(sc, k, env)
        assert fast.status is ref.status and fast.count == ref.count
        assert fast.report.certified == ref.report.certified
        assert fast.report.real_complete == ref.report.real_complete
        assert np.allclose(fast.equilibria.dcm, ref.equilibria.dcm, atol=1e-9)


# the tracker module's own checks, with the compiled tracker (the previous solver, an independent
# second method, and the α-certificates decide them)
test_endpoints_mirror_pairs_certified = numpy_tests.test_endpoints_are_mirror_pairs_and_certified
test_random_points_as_the_previous_solver = (
    numpy_tests.test_random_points_certified_and_equal_to_the_previous_solver
)
test_an_exact_fold_is_incomplete = numpy_tests.test_an_exact_fold_is_incomplete_not_a_wrong_count
test_every_path_reaches_a_nearly_singular_endpoint = (
    numpy_tests.test_every_path_reaches_a_nearly_singular_endpoint
)


@pytest.mark.parametrize('off', [0.0, 1e-300, 1e-17, 1e-6])
def test_kappa_near_an_axis_in_the_steps_of_the_axis(off):
    numpy_tests.test_kappa_on_or_near_a_principal_axis_takes_the_steps_of_the_axis(off)


@pytest.mark.parametrize('A,h,kap,tau', numpy_tests.NEAR_FOLDS)
def test_near_a_fold_as_the_previous_solver(A, h, kap, tau):
    numpy_tests.test_near_a_fold_certified_with_the_previous_solvers_answer(A, h, kap, tau)


@pytest.mark.parametrize('envname,K,torque', numpy_tests.CASES)
def test_same_answers_as_the_previous_solver(envname, K, torque):
    numpy_tests.test_same_answers_and_certificates_as_the_previous_solver(envname, K, torque)


def test_a_long_sweep_loads_the_compiled_tracker_with_the_same_answers(monkeypatch):
    # the ski rental of sweep.py: after TRACKER_BUDGET_S of numpy tracking it loads the kernel
    from sat_equilibria_ros.core.environment import TidalEnvironment
    from sat_equilibria_ros.core.gyrostat import sweep
    from sat_equilibria_ros.core.model import Spacecraft

    sc = Spacecraft.from_principal(10.0, 12.0, 3.0)
    env = TidalEnvironment.circular(1.1e-3)
    unit = 1.1e-3 * 25.0 / 3.0
    K = np.zeros((40, 3))
    K[:, 0] = np.linspace(-6.0, 6.0, 40) * unit
    K[:, 1] = 0.3 * unit
    with monkeypatch.context() as mp:
        mp.setenv('SAT_EQUILIBRIA_NUMBA', '0')
        ref = sweep.solve_gyrostat_many(sc, K, env)
    loads: list[str] = []
    load = kernels.load

    def counted(name='regions'):
        loads.append(name)
        return load(name)

    monkeypatch.setattr(
        kernels, '_state', {k: v for k, v in kernels._state.items() if k != 'track'}
    )
    monkeypatch.setattr(kernels, 'load', counted)
    monkeypatch.setattr(kernels, 'cold', lambda name: False)  # (numba's cache: the next test)
    monkeypatch.setattr(sweep, 'TRACKER_BUDGET_S', 1e-9)  # spent by the first point
    got = sweep.solve_gyrostat_many(sc, K, env)
    assert loads == ['track'] and kernels.loaded('track') is not None
    assert np.array_equal(got.count, ref.count)
    assert np.array_equal(got.certified, ref.certified) and got.certified.all()
    assert np.array_equal(got.complete, ref.complete)


def test_a_cold_cache_keeps_a_sweep_on_numpy_until_the_compile_would_pay(monkeypatch):
    # with numba's cache empty (kernels.cold), loading is a compile: the sweep rents on until
    # it has spent TRACKER_COMPILE_S on numpy, then loads; a warm cache loads at the budget.  A
    # clock of its own (1 s a point) makes the points at which it loads exact
    from types import SimpleNamespace

    from sat_equilibria_ros.core.environment import TidalEnvironment
    from sat_equilibria_ros.core.gyrostat import sweep
    from sat_equilibria_ros.core.model import Spacecraft

    sc = Spacecraft.from_principal(10.0, 12.0, 3.0)
    env = TidalEnvironment.circular(1.1e-3)
    K = np.zeros((6, 3))
    K[:, 0] = np.linspace(-1.0, 1.0, 6) * 1.1e-3 * 25.0 / 3.0
    loads: list[str] = []
    ticks = iter(range(10**6))
    monkeypatch.setattr(sweep, 'time', SimpleNamespace(perf_counter=lambda: float(next(ticks))))
    monkeypatch.setattr(
        kernels, '_state', {k: v for k, v in kernels._state.items() if k != 'track'}
    )
    monkeypatch.setattr(kernels, 'load', lambda name='regions': loads.append(name))
    monkeypatch.setattr(sweep, 'TRACKER_BUDGET_S', 1.0)
    monkeypatch.setattr(sweep, 'TRACKER_COMPILE_S', 3.0)
    for cold, want in (
        (True, [0, 0, 1, 1, 1, 1]),  # cold: loaded once 3 s of numpy have gone by
        (False, [1, 1, 1, 1, 1, 1]),  # warm: loaded at the budget, after the first point
        (None, [1, 1, 1, 1, 1, 1]),  # no kernels: load says so (None), numpy goes on
    ):
        loads.clear()
        seen: list[int] = []
        monkeypatch.setattr(kernels, 'cold', lambda name, cold=cold: cold)
        got = sweep.solve_gyrostat_many(sc, K, env, progress=lambda i, n: seen.append(len(loads)))
        assert seen == want and set(loads) == {'track'}, (cold, seen)
        assert got.certified.all()
    monkeypatch.setattr(sweep, 'TRACKER_COMPILE_S', float('inf'))  # never pays: numpy throughout
    loads.clear()
    monkeypatch.setattr(kernels, 'cold', lambda name: True)
    sweep.solve_gyrostat_many(sc, K, env)
    assert loads == []


def test_the_max_modulus_shortcut_is_the_exact_max():
    # _amax takes |·| only of the elements whose square is near the largest: the same number as
    # the max of every |·| (ties within rounding, NaN, inf, under- and overflow included)
    from sat_equilibria_ros.core.kernels import _track_steps_nb as S

    rng = np.random.default_rng(25)
    for n in range(4000):
        v = (rng.normal(size=6) + 1j * rng.normal(size=6)) * 10.0 ** rng.uniform(-300, 300)
        if n % 3 == 0:  # near-ties: one modulus at the rounding level of another's
            i, j = rng.integers(6, size=2)
            v[i] = v[j] * np.exp(1j * rng.uniform(0, 2 * np.pi)) * (1 + rng.normal() * 1e-16)
        elif n % 3 == 1:  # six equal moduli (up to rounding): squares and |·| order them apart
            v = abs(v[0]) * np.exp(1j * rng.uniform(0, 2 * np.pi, 6))
        if n % 50 == 0:
            v[rng.integers(6)] = complex(rng.choice([np.inf, np.nan]), rng.normal())
        if n % 7 == 0:
            v[rng.integers(6, size=3)] = 0.0
        got, want = S._amax(v), S._amax_exact(v)
        assert got == want or (np.isnan(got) and np.isnan(want)), (v, got, want)
