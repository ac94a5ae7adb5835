# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``solve --abc-csv`` through ``solve_batch`` (issue 22).

The output is byte for byte that of the scalar solver row by row, JSON lines and table alike, on
random rows and edge rows (zero torque, the axes and their fold values, the bound 13/3 and just
inside/outside it, tiny and huge torques, signed zeros); the compiled solver equals ``solve()`` bit
for bit.
"""

from __future__ import annotations

import io
import math

import numpy as np
import pytest
from sat_equilibria_ros.cli import csv_rows
from sat_equilibria_ros.core import kernels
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


def run(rows, jsonl: bool, monkeypatch, scalar: bool) -> str:
    out = io.StringIO()
    if scalar:  # the previous implementation: solve() per row
        monkeypatch.setattr(csv_rows, '_solve_chunk', lambda chunk: [solve(*abc) for abc in chunk])
    monkeypatch.setattr('sys.stdin', io.TextIOWrapper(io.BytesIO(rows_csv(rows))))
    assert csv_rows.solve_csv('-', out, jsonl) == 0
    monkeypatch.undo()
    return out.getvalue()


@needs_numba
@pytest.mark.parametrize('jsonl', [True, False])
def test_abc_csv_output_is_the_scalar_solvers_byte_for_byte(jsonl, monkeypatch):
    rng = np.random.default_rng(22)
    rows = (
        edge_rows()
        + [tuple(p) for p in rng.uniform(-1.5, 1.5, (500, 3)).tolist()]
        + [tuple(p) for p in rng.normal(scale=1e-4, size=(30, 3)).tolist()]
    )
    assert len(rows) >= kernels.MIN_POINTS  # the compiled path runs
    new = run(rows, jsonl, monkeypatch, scalar=False)
    old = run(rows, jsonl, monkeypatch, scalar=True)
    assert new == old
    assert new.count('\n') == len(rows) + (0 if jsonl else 1)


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
