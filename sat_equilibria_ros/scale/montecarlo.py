# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
A Monte Carlo run on Dask.

The chunks of ``core.uncertainty.run.Job`` as independent tasks (``scale.cluster.run_chunks``: this
process, a LocalCluster or a scheduler address), each returning its small ``Tally`` and, with an
output directory, writing its samples as one Parquet file ``samples/part-<chunk>.parquet`` itself
(on a cluster the directory must be on a file system the workers share). The merged tally, hence
the summary, does not depend on where the chunks ran.

Parquet columns (one row per sample): ``sample`` (global index), ``status`` (reason a sample
is not usable, ``ok`` otherwise), ``torque_{x,y,z}_nm`` (body), ``moment_{1,2,3}_kgm2``
(principal, in the sample's principal frame), ``mean_motion_rad_s``, ``damping_nms``,
``a, b, c`` (seed 000 §2, that frame), ``count`` (−1: not usable), ``target_continues``,
``target_stable``, ``target_angle_deg`` (NaN without a continuation).

Output directory: a run writes ``summary.json``, ``uncertainty.png`` and ``samples/`` and
nothing else; ``check_output_dir`` refuses a directory holding anything else, and an earlier
run's unless asked to replace it, and then deletes only that run's files.

Memory (``check_run_size``): a chunk in evaluation holds ≈ ``SAMPLE_BYTES`` per sample
(measured 2.7 kB with the target, chunks of 2^18 and 2^20), and the client ≈ ``CHUNK_BYTES``
per chunk (its task and its tally with the 2000-bin angle histogram; measured 22 kB).
"""

from __future__ import annotations

from collections.abc import Callable
import json
import math
from pathlib import Path
import re
import time

import numpy as np

from .cluster import check_run_memory, IN_PROCESS, run_chunks, Where
from .cluster import run_threads as cluster_threads
from ..core.uncertainty.evaluate import Evaluated
from ..core.uncertainty.model import Samples, STATUS
from ..core.uncertainty.run import Job, report, run_chunk
from ..core.uncertainty.summary import Tally
from ..errors import InputError

#: working memory of one sample while its chunk is evaluated, bytes (measured ≈ 2.7 kB)
SAMPLE_BYTES = 3_000
#: memory of one chunk in the client (its task, its tally), bytes (measured ≈ 22 kB)
CHUNK_BYTES = 24_000
SUMMARY, PICTURE, SAMPLES = 'summary.json', 'uncertainty.png', 'samples'
#: the names of a run's Parquet parts (``.tmp``: one being written when a run was cut off)
PART = re.compile(r'part-\d{6,}\.parquet(\.tmp)?')
#: the key of the Parquet metadata of a part (``samples_table``)
META_KEY = b'sat_equilibria_ros'


def run_threads(
    samples: int, chunk: int, where: Where = IN_PROCESS, budget: int | None = None
) -> int:
    """How many chunks this process evaluates at once (``cluster.run_threads``; 1 elsewhere)."""
    if where.scheduler or where.workers:
        return 1
    return cluster_threads(
        -(-samples // chunk), CHUNK_BYTES, min(chunk, samples) * SAMPLE_BYTES, budget
    )


def check_run_size(
    samples: int, chunk: int, where: Where = IN_PROCESS, budget: int | None = None
) -> None:
    """
    Raise ``InputError`` unless a run of ``samples`` in chunks of ``chunk`` fits the memory budget.

    The budget is ``cluster.check_run_memory``'s: every chunk's task and tally in this process,
    the chunks in evaluation where they run.  Refused before anything is allocated.
    """
    if samples < 1 or chunk < 1:
        raise InputError('samples and chunk must be ≥ 1')
    size, n_chunks = min(chunk, samples), -(-samples // chunk)
    check_run_memory(
        f'{samples} samples in chunks of {size} ({n_chunks} chunks)',
        n_chunks,
        CHUNK_BYTES,
        size * SAMPLE_BYTES,
        where,
        budget,
    )


def _is_summary(path: Path) -> bool:
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError):
        return False
    return isinstance(data, dict) and {'seed', 'chunk', 'nominal', 'samples'} <= data.keys()


def _is_png(path: Path) -> bool:
    try:
        with path.open('rb') as f:
            return f.read(8) == b'\x89PNG\r\n\x1a\n'
    except OSError:
        return False


def _is_part(path: Path) -> bool:
    if path.name.endswith('.tmp'):
        return True  # cut off while being written: the name is all there is
    import pyarrow.parquet as pq

    try:
        meta = pq.read_schema(path).metadata or {}
    except (OSError, ValueError):  # (pyarrow's ArrowInvalid is a ValueError)
        return False
    return META_KEY in meta


def check_output_dir(out_dir: Path, overwrite: bool = False) -> list[Path]:
    """
    Return the files of an earlier run in ``out_dir`` that a run there replaces.

    ``[]`` when it is absent or empty.  ``InputError`` if it is not a directory, if it holds
    anything an uncertainty run does not write (never touched, even with ``overwrite``), or if
    it holds an earlier run and ``overwrite`` is not given.  Follows no symbolic link inside it.
    """
    out_dir = Path(out_dir)
    if not out_dir.exists():
        if out_dir.is_symlink():
            raise InputError(f'output path {out_dir} is a broken symbolic link')
        return []
    if not out_dir.is_dir():
        raise InputError(f'output path {out_dir} exists and is not a directory')
    ours: list[Path] = []
    for entry in sorted(out_dir.iterdir()):
        plain = not entry.is_symlink()
        if entry.name == SAMPLES and plain and entry.is_dir():
            for part in sorted(entry.iterdir()):
                if not (
                    PART.fullmatch(part.name)
                    and not part.is_symlink()
                    and part.is_file()
                    and _is_part(part)
                ):
                    raise _foreign(out_dir, part)
                ours.append(part)
        elif entry.name == SUMMARY and plain and entry.is_file() and _is_summary(entry):
            ours.append(entry)
        elif entry.name == PICTURE and plain and entry.is_file() and _is_png(entry):
            ours.append(entry)
        else:
            raise _foreign(out_dir, entry)
    if ours and not overwrite:
        parts = sum(p.parent.name == SAMPLES for p in ours)
        raise InputError(
            f'output directory {out_dir} holds an earlier run ({parts} Parquet parts'
            f'{", summary.json" if out_dir / SUMMARY in ours else ""}): --overwrite replaces it'
        )
    return ours


def _foreign(out_dir: Path, entry: Path) -> InputError:
    return InputError(
        f'output directory {out_dir} holds {entry.relative_to(out_dir)}, which an uncertainty run '
        'does not write: give an empty or new directory (nothing there is replaced or deleted)'
    )


def samples_table(index: int, job: Job, samples: Samples, ev: Evaluated):
    """Return a pyarrow Table of one chunk's samples (module docstring)."""
    import pyarrow as pa

    start = index * job.chunk
    status = pa.DictionaryArray.from_arrays(
        pa.array(samples.status.astype(np.int8)), pa.array(list(STATUS))
    )
    cols = {
        'sample': pa.array(np.arange(start, start + len(samples), dtype=np.int64)),
        'status': status,
        **{f'torque_{k}_nm': pa.array(samples.torque[:, i]) for i, k in enumerate('xyz')},
        **{f'moment_{i + 1}_kgm2': pa.array(samples.moments[:, i]) for i in range(3)},
        'mean_motion_rad_s': pa.array(np.asarray(samples.mean_motion, dtype=float)),
        'damping_nms': pa.array(np.asarray(samples.damping, dtype=float)),
        **{k: pa.array(ev.abc[:, i]) for i, k in enumerate('abc')},
        'count': pa.array(ev.count.astype(np.int8)),
        'target_continues': pa.array(ev.continues),
        'target_stable': pa.array(ev.stable),
        'target_angle_deg': pa.array(np.degrees(ev.angle_rad)),
    }
    meta = {
        'sat_equilibria_ros': json.dumps(
            {
                'seed': job.seed,
                'chunk': index,
                'chunk_size': job.chunk,
                'frames': 'torque body axes; a, b, c and moments principal axes',
                'units': 'N·m, kg·m², rad/s, N·m·s, deg',
            }
        )
    }
    return pa.table(cols).replace_schema_metadata(meta)


def chunk_task(chunk: tuple[int, int], job: Job, out_dir: str | None = None) -> Tally:
    """One chunk: its tally; with ``out_dir``, its samples written to Parquet first."""
    tally, samples, ev = run_chunk(chunk, job)
    if out_dir is not None:
        import pyarrow.parquet as pq

        path = Path(out_dir) / 'samples' / f'part-{chunk[0]:06d}.parquet'
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix('.parquet.tmp')
        pq.write_table(samples_table(chunk[0], job, samples, ev), tmp)
        tmp.replace(path)
    return tally


def run_monte_carlo(
    job: Job,
    where: Where = IN_PROCESS,
    out_dir: Path | None = None,
    progress: Callable[[int, int], None] | None = None,
    overwrite: bool = False,
) -> dict:
    """
    Run ``job`` where asked.

    The report (``core.uncertainty.run.report``) with the run's wall time, samples/s and where it
    ran. With ``out_dir``: the Parquet samples, the report as ``summary.json`` and the picture
    ``uncertainty.png`` (``check_output_dir``: an earlier run there is replaced only with
    ``overwrite``, nothing else ever).  Raises ``InputError`` for a run beyond the memory budget
    (``check_run_size``) or such a directory.
    """
    check_run_size(job.samples, job.chunk, where)
    t0 = time.perf_counter()
    if out_dir is not None:
        out_dir = Path(out_dir)
        earlier = check_output_dir(out_dir, overwrite)
        out_dir.mkdir(parents=True, exist_ok=True)
        for old in earlier:
            old.unlink()  # an earlier run's files (only those) would mix into this one
    tallies = run_chunks(
        chunk_task,
        job.chunks(),
        where,
        progress=progress,
        job=job,
        max_threads=run_threads(job.samples, job.chunk, where),
        out_dir=None if out_dir is None else str(out_dir.resolve()),
    )
    tally = sum(tallies, Tally())
    out = report(job, tally)
    wall = time.perf_counter() - t0
    rate = job.samples / wall if wall > 0 else math.inf
    out['run'] = {'where': where.describe(), 'wall_s': wall, 'samples_per_s': rate}
    if out_dir is not None:
        from .plots import uncertainty_png

        out['files'] = {
            'samples': str(out_dir / 'samples'),
            'summary': str(out_dir / 'summary.json'),
            'picture': str(out_dir / 'uncertainty.png'),
        }
        (out_dir / SUMMARY).write_text(
            json.dumps(out, indent=2) + '\n'
        )  # first: the picture is the lesser loss
        uncertainty_png(out_dir / SAMPLES, out, out_dir / PICTURE)
    return out
