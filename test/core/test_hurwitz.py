# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The certified Routh–Hurwitz verdicts (core/hurwitz.py) against independent oracles.

numpy.poly and numpy.linalg.det for the algebra; mpmath at 60 digits for the error bound (the
exact coefficients and determinants of every matrix within the entries' bound F must lie inside
the radii); the eigenvalue bounds (``verdicts``, the other proof) for the verdicts — on random
attitudes (unstable), damped and undamped axis-aligned equilibria (stable, marginal), and knife
edges where rounding decides (undecided); under- and overflowing scales (undecided, never wrong);
the compiled kernels against numpy bit for bit (state matrices, bounds, codes), and a stale
numba cache after an edit of the sources.
"""

from __future__ import annotations

from fractions import Fraction
import os
from pathlib import Path
import shutil
import subprocess
import sys

import mpmath
import numpy as np
import pytest
from sat_equilibria_ros.core import hurwitz as hz
from sat_equilibria_ros.core import kernels
from sat_equilibria_ros.core import linearization_rows as lr
from sat_equilibria_ros.core import stability_many as sm
from sat_equilibria_ros.core.verdicts import (
    CODE_MARGINAL,
    CODE_STABLE,
    CODE_UNDECIDED,
    CODE_UNSTABLE,
)
from scipy.spatial.transform import Rotation

from .test_oracles import proper_signed_permutations

TOL = 1e-9
PACKAGE = Path(sm.__file__).resolve().parents[1]


def structured(n: int, seed: int) -> np.ndarray:
    """Random (n, 6, 6) with the upper right block exactly I."""
    A = np.random.default_rng(seed).normal(size=(n, 6, 6))
    A[:, :3, 3:] = np.eye(3)
    return A


def columns(values: tuple) -> np.ndarray:
    return np.array(np.broadcast_arrays(*values))


def state(J, w0, R, D) -> tuple[np.ndarray, np.ndarray]:
    """(A/ω0, F) (n, 6, 6) as ``stability_many.hurwitz_codes`` forms them (numpy path)."""
    E, F = lr.state_columns(*sm.hurwitz_inputs(J, w0, R, D))
    return E.transpose(2, 0, 1), F.transpose(2, 0, 1)


def test_charpoly_and_shift_equal_numpy_poly():
    A = structured(500, 1)
    p = columns(hz.charpoly(A.transpose(1, 2, 0), -1.0))  # (7, n) ascending
    ref = np.array([np.poly(a)[::-1] for a in A]).T
    np.testing.assert_allclose(p, ref, rtol=0, atol=1e-12 * (1 + np.abs(ref).max()))
    assert (p[6] == 1.0).all()
    q = columns(hz.shifted(tuple(p), 0.3))
    ref_q = np.array([np.poly(a - 0.3 * np.eye(6)) for a in A]).T  # roots λ − 0.3
    np.testing.assert_allclose(q, ref_q, rtol=0, atol=1e-11 * (1 + np.abs(ref_q).max()))


def test_hurwitz_determinants_equal_the_hurwitz_matrix_minors():
    a = np.random.default_rng(2).normal(size=(200, 7))
    a[:, 0] = 1.0
    d = columns(hz.hurwitz(tuple(a.T), -1.0))
    for row, dets in zip(a, d.T):
        H = np.zeros((6, 6))
        for i in range(6):
            for j in range(6):
                k = 2 * (j + 1) - (i + 1)
                H[i, j] = row[k] if 0 <= k <= 6 else 0.0
        ref = [np.linalg.det(H[:k, :k]) for k in range(1, 6)]
        np.testing.assert_allclose(dets, ref, rtol=1e-9, atol=1e-10)


def _exact(A: np.ndarray, sigma: float) -> list:
    """Coefficients (descending) and Δ1..Δ5 of det(μI − (A − σI)), at 60 digits."""
    with mpmath.workdps(60):
        B = mpmath.matrix(A.tolist()) - mpmath.mpf(sigma) * mpmath.eye(6)
        c = [mpmath.mpf(1)]
        Mk = mpmath.zeros(6, 6)
        for k in range(1, 7):  # Faddeev–LeVerrier, exact enough at 60 digits
            Mk = B * Mk + c[-1] * mpmath.eye(6)
            c.append(-sum((B * Mk)[i, i] for i in range(6)) / k)
        dets = []
        for k in range(1, 6):
            H = mpmath.zeros(k, k)
            for i in range(k):
                for j in range(k):
                    m = 2 * (j + 1) - (i + 1)
                    H[i, j] = c[m] if 0 <= m <= 6 else 0
            dets.append(mpmath.det(H))
        return c + dets


@pytest.mark.parametrize('sigma', [-TOL, TOL, -0.2])
def test_exact_values_of_every_matrix_within_f_lie_inside_the_radii(sigma):
    """The bound holds for A + δ, |δ| ≤ F (corners and inside), computed by ``intervals``."""
    rng = np.random.default_rng(4)
    A = structured(12, 3)
    A[:, 3:] *= rng.uniform(0.1, 30, (12, 1, 1))  # varied scales
    F = np.zeros_like(A)
    scale = rng.permutation(np.repeat([0.0, 1e-12, 1e-8], 4))[:, None, None]
    F[:, 3:] = np.abs(A[:, 3:]) * scale
    F[:, :3, :3] = np.where(scale > 0, 1e-10, 0.0)  # F = 0 rows: the rounding radius alone
    E, Fc = A.transpose(1, 2, 0), F.transpose(1, 2, 0)
    E2, Ea, Eh, ok = hz.entry(E, Fc)
    assert ok.all()
    p = hz.charpoly(E2, -1.0)
    q, rq, d, rd, in_range = hz.intervals(p, hz.charpoly(Ea, 1.0), hz.charpoly(Eh, 1.0), sigma)
    assert np.all(in_range)
    mids = np.concatenate((columns(q), columns(d)))
    radii = np.concatenate((columns(rq), columns(rd)))
    loosest = 0.0
    for i in range(len(A)):
        for trial in range(3):
            sign = rng.choice([-1.0, 1.0], (6, 6)) if trial < 2 else rng.uniform(-1, 1, (6, 6))
            perturbed = A[i] + sign * F[i]
            exact = _exact(perturbed, sigma)
            for k in range(12):
                err = abs(exact[k] - mpmath.mpf(float(mids[k, i])))
                assert err <= radii[k, i], (i, trial, k, float(err), radii[k, i])
                if F[i].max() == 0:
                    loosest = max(loosest, float(err / radii[k, i]))
    assert loosest > 1e-6  # the rounding radii are bounds, not vastly loose ones


@pytest.mark.parametrize('kind', ['entry', 'coefficient'])
def test_bringing_an_input_into_range_only_widens_its_interval(kind):
    """
    Exactly (rationals): every value within x ± |r| stays within the new x' ± r'.

    For ``entry`` the radius is what its upper absolute run sees, h − |x'| (h = |x'| + f', up
    to the one rounding of that sum, ≤ 2^−53 h, which the bound's γ term covers); inputs at every
    scale, tiny, subnormal, at the thresholds, negative bounds.
    """
    rng = np.random.default_rng(9)
    x = np.concatenate(
        [
            rng.choice([-1.0, 1.0], 400) * 2.0 ** rng.uniform(-1074, 200, 400),
            [0.0, -0.0, 5e-324, 2.0**-150, 2.0**-151, 2.0**-200, 2.0**-201, 3e-46, 1e-60],
        ]
    )
    r = rng.choice([0.0, 1.0], len(x)) * np.abs(x) * 2.0 ** rng.uniform(-60, 0, len(x))
    r = np.where(rng.random(len(x)) < 0.1, -r, r)  # a negative bound counts by its size
    # just below the threshold, with bounds of the same size: the widening and its rounding count
    low = hz.ENTRY_LO if kind == 'entry' else hz.COEF_LO
    near = low * rng.uniform(0.01, 0.999, 300) * rng.choice([-1.0, 1.0], 300)
    x = np.concatenate([x, near])
    r = np.concatenate([r, low * rng.uniform(0.5, 4.0, 300)])
    if kind == 'entry':
        x2, a, h, ok = hz.entry(x, r)
        radius = [Fraction(hi) - Fraction(ai) + Fraction(hi) / 2**53 for hi, ai in zip(h, a)]
    else:
        x2, r2, ok = hz._coef(x, r)
        radius = [Fraction(ri) for ri in r2]
    for i in range(len(x)):
        reach = abs(Fraction(x[i]) - Fraction(x2[i])) + abs(Fraction(r[i]))
        assert reach <= radius[i], (i, x[i], r[i], x2[i])
        assert x2[i] == 0.0 or abs(x2[i]) >= low
        if kind == 'coefficient':
            assert radius[i] >= Fraction(low)
    high = hz.ENTRY_HI if kind == 'entry' else hz.COEF_HI
    size = np.abs(x) + np.abs(r)
    assert ok[size < 0.5 * high].all() and not ok[size > 2.0 * high].any()


def _cases(damping: float | None, m: int = 150) -> tuple:
    """Diagonal inertias × the 24 axis-aligned attitudes: all equilibria (no torque)."""
    rng = np.random.default_rng(7)
    J = np.repeat(np.array([np.diag(rng.uniform(1, 20, 3)) for _ in range(m)]), 24, axis=0)
    R = np.tile(proper_signed_permutations(), (m, 1, 1))
    n = len(R)
    return J, np.full(n, 1e-3), R, None if damping is None else np.full(n, damping)


def _random_attitudes(n: int = 3000) -> tuple:
    rng = np.random.default_rng(11)
    Q = Rotation.random(n, random_state=3).as_matrix()
    J = Q @ (rng.uniform(1, 20, (n, 3))[:, :, None] * np.eye(3)) @ Q.transpose(0, 2, 1)
    R = Rotation.random(n, random_state=4).as_matrix()
    return J, rng.uniform(5e-4, 2e-3, n), R, rng.uniform(0, 0.05, n)


CASES = {
    'undamped equilibria (marginal and unstable)': lambda: _cases(None),
    'damped equilibria (stable and unstable)': lambda: _cases(1e-4),
    'weakly damped equilibria (max Re λ ≈ −1e-6)': lambda: _cases(1e-8),
    'random attitudes and inertias': _random_attitudes,
}
#: the share of rows the Hurwitz test decides alone, at least (measured: 0.57, 1, 0.97, 1)
DECIDES = dict(zip(CASES, (0.5, 1.0, 0.95, 1.0)))


@pytest.mark.parametrize('name', list(CASES))
def test_verdicts_never_contradict_the_eigenvalue_bounds(name):
    J, w0, R, D = CASES[name]()
    eig = sm.assess_many(J, w0, R, D).code
    A, F = state(J, w0, R, D)
    alone = hz.certified_codes(A, F, TOL)
    both = sm.assess_many(J, w0, R, D, real_part=False).code
    decided = (alone != CODE_UNDECIDED) & (eig != CODE_UNDECIDED)
    assert (alone[decided] == eig[decided]).all()
    # the combination (Hurwitz, then the eigenvalue bounds) is never weaker than either
    assert ((both == eig) | (eig == CODE_UNDECIDED)).all()
    assert ((both == alone) | (alone == CODE_UNDECIDED)).all()
    assert (alone != CODE_UNDECIDED).mean() >= DECIDES[name]
    assert (both != CODE_UNDECIDED).all()


def test_every_verdict_occurs_and_is_right_on_axis_aligned_equilibria():
    """Diagonal J at rest in the orbital frame: the Lagrange ordering's stability is known."""
    J = np.diag([4.0, 5.0, 3.0])[None]  # B > A > C about orbital X, Y, Z: the stable one
    R = np.eye(3)[None]
    w0 = np.array([1e-3])
    assert hz.certified_codes(*state(J, w0, R, None), TOL).tolist() == [CODE_MARGINAL]
    assert hz.certified_codes(*state(J, w0, R, 1e-3), TOL).tolist() == [CODE_STABLE]
    J2 = np.diag([5.0, 4.0, 3.0])[None]  # the pitch axis not the largest: unstable
    assert hz.certified_codes(*state(J2, w0, R, 1e-3), TOL).tolist() == [CODE_UNSTABLE]


def _diagonal_roots(r1: float, r2: float) -> np.ndarray:
    """Return A = [[0, I], [P, Q]], each axis λ² − q λ − p = (λ − r1)(λ − r2)."""
    A = np.zeros((1, 6, 6))
    A[0, :3, 3:] = np.eye(3)
    A[0, 3:, :3] = np.diag([-r1 * r2, -2.0, -3.0])
    A[0, 3:, 3:] = np.diag([r1 + r2, -3.0, -4.0])
    return A


def test_rounding_never_decides_a_knife_edge():
    """Max Re λ within rounding of −tol or +tol: undecided, never a verdict either way."""
    for edge in (-TOL, TOL):
        A = _diagonal_roots(edge, -1.0)
        assert hz.certified_codes(A, None, TOL).tolist() == [CODE_UNDECIDED]
    # clear of the edges by 0.1 %: decided, each the right way
    assert hz.certified_codes(_diagonal_roots(-1.001 * TOL, -1.0), None, TOL).tolist() == [
        CODE_STABLE
    ]
    assert hz.certified_codes(_diagonal_roots(-0.999 * TOL, -1.0), None, TOL).tolist() == [
        CODE_MARGINAL
    ]
    assert hz.certified_codes(_diagonal_roots(1.001 * TOL, -1.0), None, TOL).tolist() == [
        CODE_UNSTABLE
    ]
    # an entry error as large as the margin: undecided again
    A = _diagonal_roots(-1.001 * TOL, -1.0)
    F = np.zeros_like(A)
    F[:, 3:, :] = 1e-11
    assert hz.certified_codes(A, F, TOL).tolist() == [CODE_UNDECIDED]


def test_non_finite_or_unstructured_rows_are_never_decided():
    A = np.repeat(_diagonal_roots(-0.5, -1.0), 4, axis=0)
    A[1, 4, 4] = np.nan
    A[2, 3, 3] = np.inf
    A[3, 0, 3] = 1.0 + 2.0**-52  # upper right not exactly I
    assert hz.certified_codes(A, None, TOL).tolist() == [CODE_STABLE] + [CODE_UNDECIDED] * 3


def test_scales_that_would_underflow_or_overflow_are_undecided_never_wrong():
    """Entries 2^±500 (a product would underflow, then be multiplied by large numbers)."""
    # the review's counterexample: exact max Re λ = −3.97e-163, far below −tol = −1.06e-168
    A = np.zeros((1, 6, 6))
    A[0, :3, 3:] = np.eye(3)
    A[0, 0, 0], A[0, 1, 1], A[0, 2, 2] = (
        -3.968187663707209e-163,
        -2.1136917256862282e30,
        (-1.6243613269542543e30),
    )
    A[0, 3, 3], A[0, 4, 4], A[0, 5, 5] = (
        -4.044216152042182e-163,
        -2.3946773553055267e30,
        (-1.277980918625868e30),
    )
    A[0, 4, 1], A[0, 5, 2] = -7.3113918505531275e59, -2.1692266778785323e60
    code = hz.certified_codes(A, None, 1.0598939654755962e-168)
    assert code.tolist() in ([CODE_STABLE], [CODE_UNDECIDED])
    # entries beyond 2^150 or a tiny nonzero one next to huge ones: undecided
    B = _diagonal_roots(-0.5, -1.0)
    B[0, 4, 4] = -(2.0**160)
    assert hz.certified_codes(B, None, TOL).tolist() == [CODE_UNDECIDED]
    C = _diagonal_roots(-0.5, -1.0) * 2.0**-500
    C[0, :3, 3:] = np.eye(3)
    assert hz.certified_codes(C, None, TOL).tolist() != [CODE_STABLE]  # eigenvalues ~ 0 ± tiny
    with pytest.raises(ValueError, match='tol'):
        hz.certified_codes(B, None, 2.0)


mod = kernels.load('hurwitz')
needs_numba = pytest.mark.skipif(mod is None, reason='numba not installed (numpy runs alone)')


@needs_numba
@pytest.mark.parametrize('name', list(CASES))
def test_compiled_equals_numpy_bit_for_bit(name):
    """The state matrices, their bounds and the codes; and with a shifted band, near its edge."""
    assert mod is not None
    Js, Ji, w, R, Dm = sm.hurwitz_inputs(*CASES[name]())
    n = len(R)
    E, F = lr.state_columns(Js, Ji, w, R, Dm)
    A2, F2 = mod.state_rows(Js, Ji, w, R, Dm)
    assert np.array_equal(E.transpose(2, 0, 1), A2)
    assert np.array_equal(F.transpose(2, 0, 1), F2)
    for tol in (TOL, 1e-3, 0.05):  # wider bands: rows near an edge of the band
        ref = hz.column_codes(E, F, tol)
        out = np.empty(n, dtype=np.int8)
        mod.codes_rows(np.ascontiguousarray(A2), np.ascontiguousarray(F2), tol, out)
        assert np.array_equal(out, ref)
        mod.assess_rows(Js, Ji, w, R, Dm, tol, out)
        assert np.array_equal(out, ref)


@needs_numba
def test_compiled_equals_numpy_where_rounding_decides(monkeypatch):
    """Damping swept across a stability boundary: the rows where the verdict flips, both paths."""
    assert mod is not None
    J = np.diag([4.0, 5.0, 3.0])
    Q = Rotation.from_rotvec([0.3, -0.2, 0.5]).as_matrix()
    n = 4096
    Js = np.broadcast_to(Q @ J @ Q.T, (n, 3, 3)).copy()
    R = np.broadcast_to(Q.T, (n, 3, 3)).copy()  # body axes rotated: an equilibrium of Q J Qᵀ
    d = np.linspace(-2e-9, 2e-9, n) * 4e-3  # through max Re λ = −tol ... 0
    on = sm.hurwitz_codes(Js, np.full(n, 1e-3), R, d[:, None, None] * np.eye(3), TOL)
    monkeypatch.setenv('SAT_EQUILIBRIA_NUMBA', '0')
    off = sm.hurwitz_codes(Js, np.full(n, 1e-3), R, d[:, None, None] * np.eye(3), TOL)
    assert np.array_equal(on, off)
    assert len(set(off.tolist())) >= 2  # the sweep crosses a change of verdict


def test_the_switch_turns_the_kernel_off(monkeypatch):
    monkeypatch.setenv('SAT_EQUILIBRIA_NUMBA', '0')
    assert kernels.for_batch('hurwitz', 100_000) is None


@pytest.mark.parametrize('damping', [None, 1e-3, 'rows', 'matrix', 'matrices'])
def test_undecided_rows_go_to_the_eigenvalue_bounds_with_their_own_inputs(damping):
    """A spherical spacecraft (zero stiffness: undecided by Hurwitz) beside a Lagrange one."""
    Js = np.stack([np.eye(3) * 4.0, np.diag([4.0, 5.0, 3.0])])
    R = np.stack([np.eye(3)] * 2)
    D = {
        'rows': np.array([1e-3, 1e-3]),
        'matrix': 1e-3 * np.eye(3),
        'matrices': np.stack([1e-3 * np.eye(3)] * 2),
    }.get(damping, damping)
    A, F = state(Js, 1e-3, R, D)
    assert hz.certified_codes(A, F, TOL)[0] == CODE_UNDECIDED
    fast = sm.assess_many(Js, 1e-3, R, D, real_part=False)
    ref = sm.assess_many(Js, 1e-3, R, D)
    assert np.array_equal(fast.code, ref.code)
    assert fast.max_real_part_normalized[0] == ref.max_real_part_normalized[0]
    assert np.isnan(fast.max_real_part_normalized[1])


_PROBE = """
import sys
sys.path.insert(0, {where!r})
sys.meta_path[:] = [f for f in sys.meta_path if 'editable' not in repr(f).lower()]
import numpy as np
from sat_equilibria_ros.core import hurwitz as hz, kernels, linearization_rows as lr
assert hz.__file__.startswith({where!r})
if sys.argv[1:] == ['wait']:  # imported: wait for the edit
    print('imported', flush=True)
    sys.stdin.readline()
m = kernels.load('hurwitz')
J = np.array([np.diag([4.0, 5.0, 3.0])] * 2)  # the Lagrange attitude: stable with damping
Ji, w, R = np.linalg.inv(J), np.full(2, 1e-3), np.array([np.eye(3)] * 2)
D = 1e-3 * R
out = np.empty(2, dtype=np.int8)
m.assess_rows(J, Ji, w, R, D, 1e-9, out)
E, F = lr.state_columns(J, Ji, w, R, D)
print(out.tolist(), hz.column_codes(E, F, 1e-9).tolist())
"""
#: an edit of each source the kernel compiles from, and the codes it gives (both paths)
_EDITS = {
    'hurwitz.py': (
        '    return one * (marginal + 2 * unstable) + (1 - one) * 3\n',
        '    return 3 + 0 * one\n',
        '[3, 3] [3, 3]',
    ),
    'linearization_rows.py': (
        '            T2[j, k] = 3.0 * T2[j, k]\n',
        '            T2[j, k] = -3.0 * T2[j, k]\n',  # the gravity gradient reversed: unstable
        '[2, 2] [2, 2]',
    ),
}


@needs_numba
@pytest.mark.parametrize(
    'source, session',
    # (an edit of hurwitz.py then a new process is the second half of the session case)
    [('linearization_rows.py', False), ('hurwitz.py', True)],
)
def test_an_edited_source_never_runs_from_a_stale_numba_cache(source, session, tmp_path):
    """
    Edit a source after a compile: the compiled kernel follows the edit in a new process.

    ``session``: a process that imported before the edit compiles after it (with the code it
    has loaded, consistently) — and a new process after that still gets the edited code.
    """
    copy = tmp_path / 'sat_equilibria_ros'
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns('__pycache__', '*.nb[ic]'))
    env = {
        **os.environ,
        'NUMBA_CACHE_DIR': str(tmp_path / 'cache'),
        'PYTHONDONTWRITEBYTECODE': '1',
    }
    probe = tmp_path / 'probe.py'
    probe.write_text(_PROBE.format(where=str(tmp_path)))

    def run() -> str:
        done = subprocess.run(
            [sys.executable, str(probe)], env=env, capture_output=True, text=True, timeout=600
        )
        assert done.returncode == 0, done.stderr
        return done.stdout.strip()

    old, new, edited_codes = _EDITS[source]
    assert run() == '[0, 0] [0, 0]'  # compiled and cached
    path = copy / 'core' / source
    text = path.read_text()
    assert old in text

    def edit() -> None:
        path.write_text(text.replace(old, new))

    if not session:
        edit()
        assert run() == edited_codes
        return
    proc = subprocess.Popen(
        [sys.executable, str(probe), 'wait'],
        env=env,
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None and proc.stdout.readline().strip() == 'imported'
        edit()
        out, err = proc.communicate('go\n', timeout=600)
    finally:
        proc.kill()
    assert proc.returncode == 0, err
    assert out.strip() == '[0, 0] [0, 0]'  # the old code it imported, on both paths
    assert run() == edited_codes  # a new process: the edited code, not the session's cache


def test_a_negative_bound_counts_by_its_size_and_tol_is_checked_on_both_paths():
    A = _diagonal_roots(-0.5, -1.0)
    for size, code in ((-1e300, CODE_UNDECIDED), (-1e-300, CODE_STABLE)):
        F = np.full_like(A, size)
        F[:, :3, 3:] = 0.0  # the identity block is exact
        assert hz.certified_codes(A, F, TOL).tolist() == [code]
    J, w0, R, D = _cases(1e-4, m=1)
    for real_part in (True, False):
        for tol in (-1e-9, 1.5, float('nan'), float('inf')):
            with pytest.raises(ValueError, match='tol'):
                sm.assess_many(J, w0, R, D, tol=tol, real_part=real_part)
        with pytest.raises(ValueError, match='tol'):  # before the empty shortcut, too
            sm.assess_many(J[:0], w0[:0], R[:0], tol=-1.0, real_part=real_part)
