# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``sat-equilibria`` run as a user runs it.

A subprocess of the package in this tree (not whatever else is installed), with its memory bounded
(RLIMIT_AS), so that a run that would allocate without end fails here instead of taking the machine
down.
"""

from __future__ import annotations

import os
from pathlib import Path
import resource
import subprocess
import sys

#: the tree these tests belong to: its package is the one run
ROOT = Path(__file__).resolve().parents[2]
#: address space of one run: enough for numpy, dask, pyarrow, matplotlib and a small run
MEMORY_LIMIT = 3 * 2**30


def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def run_cli(
    *args: str,
    cwd: Path | None = None,
    timeout: float = 120.0,
    stdin: str | None = None,
    env: dict[str, str] | None = None,
) -> subprocess.CompletedProcess:
    path = os.pathsep.join(p for p in (str(ROOT), os.environ.get('PYTHONPATH', '')) if p)
    environ = dict(
        os.environ,
        PYTHONPATH=path,
        MPLBACKEND='Agg',
        OMP_NUM_THREADS='1',
        OPENBLAS_NUM_THREADS='1',
        **(env or {}),
    )
    return subprocess.run(
        [sys.executable, '-m', 'sat_equilibria_ros', *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=cwd,
        env=environ,
        stdin=subprocess.DEVNULL if stdin is None else None,
        input=stdin,
        preexec_fn=_limit_memory,
    )


def stderr_lines(p: subprocess.CompletedProcess) -> list[str]:
    return [line for line in p.stderr.splitlines() if line.strip()]


def assert_one_line_error(p: subprocess.CompletedProcess, code: int, *words: str) -> str:
    """Exit ``code``, one line on stderr containing every word (case-insensitive), no traceback."""
    lines = stderr_lines(p)
    assert p.returncode == code and len(lines) == 1 and 'Traceback' not in p.stderr, (
        p.returncode,
        p.stderr[-3000:],
    )
    for w in words:
        assert w.lower() in lines[0].lower(), (w, lines[0])
    return lines[0]
