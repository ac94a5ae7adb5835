# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``solve --abc-csv`` through ``solve_batch`` (issue 22).

The output is byte for byte that of the scalar solver row by row, JSON lines and table alike, on
random rows and edge rows (zero torque, the axes and their fold values, the bound 13/3 and just
inside/outside it, tiny and huge torques, signed zeros), whether the kernel was loaded before or
only after the scalar budget (``csv_rows.SCALAR_BUDGET_S``: a short input never loads it); the
compiled solver equals ``solve()`` bit for bit.
"""

from __future__ import annotations

import functools
import io
import json
import math

import numpy as np
import pytest
from sat_equilibria_ros.cli import csv_rows, jsonl_text
from sat_equilibria_ros.cli.records import equilibrium_record
from sat_equilibria_ros.core import kernels
from sat_equilibria_ros.core.attitude import pitch_yaw_roll, quaternions_xyzw
from sat_equilibria_ros.core.solve import solve
from sat_equilibria_ros.core.solve.batch import solve_batch

needs_numba = pytest.mark.skipif(kernels.load('solve') is None, reason='numba not installed')


def edge_rows() -> list[tuple[float, float, float]]:
    rows = [
        (0.0, 0.0, 0.0),
        (-0.0, 0.0, -0.0),
        (1e-300, 0.0, 0.0),
        (1e-12, -1e-12, 1e-12),
        (1e300, 0.0, 0.0),
        (2.1, 0.0, 0.0),
        (1.0, 1.0, -1.0),
        (-1.0, -1.0, -1.0),
        (2 / 3, 2 / 3, -2 / 3),
    ]
    for f in (0.5, 1.5, 2.0, math.sqrt(13 / 3)):
        for e in (0.0, 1e-15, -1e-15, 1e-9, -1e-9):
            for k in range(3):
                v = [0.0, 0.0, 0.0]
                v[k] = f * (1 + e)
                rows.append((v[0], v[1], v[2]))
                rows.append((-v[0], -v[1], -v[2]))
    base = (math.sqrt(7) / 3, math.sqrt(7) / 3, -5 / 3)
    for e in (
        0.0,
        1e-15,
        -1e-15,
        -1e-12,
        1e-12,
        -1e-7,
        -1e-8,
        -1e-9,
        -1e-10,
        -1e-11,
        -3e-13,
    ):  # near ρ = 0: the
        # compiled solver hands these to the scalar one (companion eigenvalues)
        rows.append(tuple(x * (1 + e) for x in base))  # type: ignore[misc]
    return rows


def rows_csv(rows) -> bytes:
    return ('a,b,c\n' + ''.join(f'{a!r},{b!r},{c!r}\n' for a, b, c in rows)).encode()


def run(rows, jsonl: bool, scalar: bool) -> str:
    out = io.StringIO()
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv('SAT_EQUILIBRIA_CSV_WORKER', '0')  # this process's path (csv_worker: its tests)
        if scalar:  # the previous implementation: solve() per row
            mp.setattr(
                csv_rows._ChunkSolver, '__call__', lambda self, chunk: [solve(*r) for r in chunk]
            )
        mp.setattr('sys.stdin', io.TextIOWrapper(io.BytesIO(rows_csv(rows))))
        assert csv_rows.solve_csv('-', out, jsonl) == 0
    return out.getvalue()


def random_rows(seed: int, n: int) -> list[tuple[float, float, float]]:
    rng = np.random.default_rng(seed)
    return (
        edge_rows()
        + [tuple(p) for p in rng.uniform(-1.5, 1.5, (n, 3)).tolist()]
        + [tuple(p) for p in rng.normal(scale=1e-4, size=(30, 3)).tolist()]
    )


@pytest.fixture(params=['orjson', 'repr'])
def spelling(request, monkeypatch) -> str:
    """Spell the JSON lines' numbers by orjson, then by float.__repr__ alone."""
    if request.param == 'repr':
        monkeypatch.setattr(jsonl_text, '_orjson', lambda: None)
    elif jsonl_text._orjson() is None:
        pytest.skip('orjson not installed')
    return request.param


class _BatchCalls:
    """Count the calls of ``solve_batch`` from ``csv_rows`` (the compiled path's runs)."""

    def __init__(self, monkeypatch) -> None:
        self.sizes: list[int] = []
        monkeypatch.setattr(csv_rows, 'solve_batch', self)

    def __call__(self, a, b, c):
        self.sizes.append(len(a))
        return solve_batch(a, b, c)


@needs_numba
@pytest.mark.parametrize('jsonl', [True, False])
def test_abc_csv_output_is_the_scalar_solvers_byte_for_byte(jsonl, monkeypatch):
    rows = random_rows(22, 500)
    assert len(rows) >= kernels.MIN_POINTS  # the compiled path runs (the kernel loaded above)
    calls = _BatchCalls(monkeypatch)
    new = run(rows, jsonl, scalar=False)
    assert calls.sizes == [len(rows)]
    old = run(rows, jsonl, scalar=True)
    assert new == old
    assert new.count('\n') == len(rows) + (0 if jsonl else 1)


@needs_numba
@pytest.mark.parametrize('jsonl', [True, False])
def test_a_long_input_loads_the_kernel_after_the_scalar_budget_with_the_same_bytes(
    jsonl, monkeypatch
):
    rows = random_rows(23, 1700)  # 1,870 rows: three chunks of 600, then 70 (scalar: < MIN_POINTS)
    monkeypatch.setattr(csv_rows, 'CSV_CHUNK', 600)
    monkeypatch.setattr(csv_rows, 'SCALAR_BUDGET_S', 1e-9)  # spent by the first chunk
    monkeypatch.setattr(kernels, '_state', {})  # nothing loaded yet in this run
    monkeypatch.setattr(kernels, 'cold', lambda name: False)  # in numba's cache (next test)
    calls = _BatchCalls(monkeypatch)
    new = run(rows, jsonl, scalar=False)
    assert calls.sizes == [600, 600]  # the first chunk scalar, then the kernel
    assert kernels._state.get('solve') is not None
    assert new == run(rows, jsonl, scalar=True)


@pytest.mark.parametrize('cold', [True, False])
def test_with_numbas_cache_cold_the_kernel_waits_for_the_compile_budget(cold, monkeypatch):
    # a compile costs more than reading the cache: the scalar solver rents on until it has
    # spent SCALAR_COMPILE_S (a clock of its own: 1 s a chunk), then the kernel is loaded
    from types import SimpleNamespace

    ticks = iter(range(10**6))
    monkeypatch.setattr(csv_rows, 'time', SimpleNamespace(perf_counter=lambda: float(next(ticks))))
    monkeypatch.setattr(csv_rows, 'SCALAR_BUDGET_S', 1.0)
    monkeypatch.setattr(csv_rows, 'SCALAR_COMPILE_S', 3.0)
    monkeypatch.setattr(kernels, '_state', {})
    monkeypatch.setattr(kernels, 'cold', lambda name: cold)
    loads: list[str] = []
    monkeypatch.setattr(kernels, 'load', lambda name='regions': loads.append(name))
    solver = csv_rows._ChunkSolver()
    seen = []
    for rows in [random_rows(26 + k, kernels.MIN_POINTS)[: kernels.MIN_POINTS] for k in range(5)]:
        solver(rows)
        seen.append(len(loads))
    # (load returns None here: the scalar solver goes on, and asks again at each chunk)
    assert seen == ([0, 0, 0, 1, 2] if cold else [0, 1, 2, 3, 4]), seen


def test_a_short_input_never_loads_the_kernel(monkeypatch):
    rows = random_rows(24, 1700)  # three chunks of 600: ~0.1 s of scalar time, below the budget
    monkeypatch.setattr(csv_rows, 'CSV_CHUNK', 600)
    monkeypatch.setattr(kernels, '_state', {})
    loads: list[str] = []
    monkeypatch.setattr(kernels, 'load', lambda name='regions': loads.append(name))
    calls = _BatchCalls(monkeypatch)
    out = run(rows, False, scalar=False)
    assert loads == [] and calls.sizes == []
    assert out.count('\n') == len(rows) + 1


@needs_numba
def test_compiled_solve_batch_is_the_scalar_solver_bit_for_bit():
    rng = np.random.default_rng(9)
    P = np.concatenate(
        [
            rng.uniform(-2.2, 2.2, (3000, 3)),
            rng.normal(scale=1e-5, size=(200, 3)),
            np.array(edge_rows()),
        ]
    )
    batch = solve_batch(*P.T)
    dcm = batch.dcm()
    for i, p in enumerate(P.tolist()):
        e = solve(*p)
        k = e.count
        assert batch.count[i] == k
        assert np.array_equal(dcm[i, :k], e.dcm) and np.array_equal(
            np.repeat(batch.residual[i], 4)[:k], e.residual
        )
        assert np.array_equal(batch.degenerate[i, :k], e.degenerate)


@needs_numba
def test_compiled_and_numpy_solve_batch_agree(monkeypatch):
    rng = np.random.default_rng(4)
    P = rng.uniform(-2.2, 2.2, (4000, 3))
    fast = solve_batch(*P.T)
    monkeypatch.setenv('SAT_EQUILIBRIA_NUMBA', '0')
    ref = solve_batch(*P.T)
    np.testing.assert_array_equal(fast.count, ref.count)
    np.testing.assert_array_equal(fast.root_degenerate, ref.root_degenerate)
    np.testing.assert_allclose(fast.dcm(), ref.dcm(), rtol=0, atol=1e-12)


def test_json_lines_are_json_dumps_of_the_records_character_for_character(spelling):
    # the reference: json.dumps of records.equilibrium_record, row by row (the previous writer);
    # rows with no equilibrium, degenerate ones, signed zeros and huge and tiny numbers included
    rows = random_rows(25, 300) + [(1e300, -0.0, 5e-324), (-2.5, 0.0, 0.0)]
    chunk = [solve(*r) for r in rows]
    dcm = np.concatenate([e.dcm for e in chunk])
    q, pyr = quaternions_xyzw(dcm), pitch_yaw_roll(dcm)
    got = jsonl_text.json_text(chunk, dcm, q, pyr)
    want, start = [], 0
    for e in chunk:
        stop = start + e.count
        want.append(json.dumps(equilibrium_record(e, q[start:stop], pyr[start:stop])) + '\n')
        start = stop
    assert any(e.count == 0 for e in chunk) and any(e.degenerate.any() for e in chunk)
    assert got == ''.join(want)
    # a number that is not finite: json.dumps' own spelling
    bad = [solve(0.1, 0.0, 0.0)]
    bad[0].residual[0] = np.nan
    d = bad[0].dcm
    q, pyr = quaternions_xyzw(d), pitch_yaw_roll(d)
    line = jsonl_text.json_text(bad, d, q, pyr)
    assert line == json.dumps(equilibrium_record(bad[0], q, pyr)) + '\n' and 'NaN' in line


@functools.cache
def _every_kind_of_float() -> np.ndarray:
    """Finite doubles of every kind for the spelling tests (about 1.2 million; read only)."""
    rng = np.random.default_rng(31)
    tiny = np.nextafter(0.0, 1.0)
    ends = []
    for x in (jsonl_text.POSITIONAL_LOW, jsonl_text.POSITIONAL_HIGH):
        up = down = x
        for _ in range(40):
            up, down = np.nextafter(up, np.inf), np.nextafter(down, 0.0)
            ends += [up, down]
        ends.append(x)
    powers = [2.0**k for k in range(-1074, 1024)] + [10.0**k for k in range(-323, 309)]
    near = [np.nextafter(p, d) for p in powers for d in (0.0, np.inf)]
    whole = np.concatenate(
        [np.arange(-5000.0, 5000.0), 2.0**53 + np.arange(-3000.0, 3000.0, 2.0), [2.0**63, 1e15]]
    )
    halves = np.arange(-2000, 2000) + 0.5
    short = rng.integers(-(10**6), 10**6, 100_000) / 10.0 ** rng.integers(0, 12, 100_000)
    digits17 = rng.integers(10**16, 10**17, 100_000) * 10.0 ** rng.integers(-22, 0, 100_000)
    log_uniform = 10.0 ** rng.uniform(-330.0, 308.0, 600_000)
    unit = rng.uniform(-1.0, 1.0, 400_000)
    values = np.concatenate(
        [
            [0.0, -0.0, tiny, np.finfo(float).max, np.finfo(float).tiny, 1.0, 0.1],
            ends,
            powers,
            near,
            whole,
            halves,
            short,
            digits17,
            log_uniform,
            unit,
        ]
    )
    values = values[np.isfinite(values)]
    values = values * np.where(rng.random(values.size) < 0.5, -1.0, 1.0)
    values.flags.writeable = False
    return values


def test_finite_reprs_spell_every_kind_of_float_as_repr_does():
    # the reference is float.__repr__ itself (what json.dumps writes), value by value; the orjson
    # path is checked over its own domain (0 and [1e-4, 1e16): positional notation) and beyond
    # (the repr path, repr_texts, is the previous writer: the JSON lines test above runs it too)
    if jsonl_text._orjson() is None:
        pytest.skip('orjson not installed')
    values = _every_kind_of_float()
    magnitude = np.abs(values)
    inside = (magnitude == 0) | (
        (magnitude >= jsonl_text.POSITIONAL_LOW) & (magnitude < jsonl_text.POSITIONAL_HIGH)
    )
    assert inside.sum() > 600_000 and (~inside).sum() > 300_000
    want = list(map(float.__repr__, values.tolist()))
    got = jsonl_text.finite_reprs(values).tolist()
    assert got == want
    table = values[: 17 * 10_000].reshape(10_000, 17)  # a 2-d table, as json_text gives it
    assert jsonl_text.finite_reprs(table).tolist() == want[: 17 * 10_000]
    assert jsonl_text.finite_reprs(np.empty((0, 17))).tolist() == []


def test_inner_texts_are_json_dumps_of_each_row_inside_its_brackets(spelling):
    values = _every_kind_of_float()
    magnitude = np.abs(values)
    inside = values[
        (magnitude == 0)
        | ((magnitude >= jsonl_text.POSITIONAL_LOW) & (magnitude < jsonl_text.POSITIONAL_HIGH))
    ]
    for shape in ((3, 3), (4,), (3,), (2, 2, 2)):
        size, k = int(np.prod(shape)), len(shape)
        for pool in (inside, values):  # rows with no exponent at all, and rows of every kind
            rows = pool[: size * 20_000].reshape(-1, *shape)
            want = [json.dumps(r.tolist())[k:-k] for r in rows]
            assert jsonl_text.inner_texts(rows) == want
        assert jsonl_text.inner_texts(np.empty((0, *shape))) == []


def test_sat_equilibria_orjson_0_turns_orjson_off(monkeypatch):
    jsonl_text._orjson.cache_clear()
    try:
        monkeypatch.setenv('SAT_EQUILIBRIA_ORJSON', '0')
        assert jsonl_text._orjson() is None
        jsonl_text._orjson.cache_clear()
        monkeypatch.setenv('SAT_EQUILIBRIA_ORJSON', '1')
        try:
            import orjson
        except ImportError:
            orjson = None
        assert jsonl_text._orjson() is orjson
    finally:
        jsonl_text._orjson.cache_clear()


def test_an_orjson_that_spells_otherwise_is_not_used(monkeypatch):
    # the claim of finite_reprs is checked at first use: an orjson (another build or version)
    # that does not spell the self-check values as float.__repr__ does is not used
    import sys
    import types

    real = jsonl_text._orjson()
    if real is None:
        pytest.skip('orjson not installed')
    fake = types.ModuleType('orjson')
    fake.OPT_SERIALIZE_NUMPY = real.OPT_SERIALIZE_NUMPY

    def dumps(values, option=0):  # as a writer that gives 17 digits, not the shortest
        return ('[' + ','.join(f'{v:.17g}' for v in np.asarray(values).tolist()) + ']').encode()

    fake.dumps = dumps
    monkeypatch.setitem(sys.modules, 'orjson', fake)
    jsonl_text._orjson.cache_clear()
    try:
        assert jsonl_text._orjson() is None
        assert jsonl_text.finite_reprs(np.array([0.1, 1 / 3])).tolist() == ['0.1', repr(1 / 3)]
    finally:
        jsonl_text._orjson.cache_clear()


def test_float32_values_are_spelled_as_the_doubles_they_are():
    # json.dumps writes a float32 element as the double it converts to
    values = np.float32([1e-4, -1e-4, 0.1, 3.0e-5, 1.5, 0.0])
    want = [repr(float(v)) for v in values.tolist()]
    assert jsonl_text.finite_reprs(values).tolist() == want
    rows = np.float32(np.random.default_rng(3).normal(size=(50, 3, 3)) * 1e-4)
    assert jsonl_text.inner_texts(rows) == [json.dumps(r.tolist())[2:-2] for r in rows]
    with pytest.raises(ValueError):
        jsonl_text.inner_texts(np.zeros(3))
    with pytest.raises(TypeError):  # json.dumps spells an int 1, not 1.0: not this function's
        jsonl_text.finite_reprs(np.array([1, 2, 3]))
