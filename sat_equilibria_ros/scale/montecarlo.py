"""A Monte Carlo run on Dask: the chunks of ``core.uncertainty.run.Job`` as independent tasks
(``scale.cluster.run_chunks``: this process, a LocalCluster or a scheduler address), each
returning its small ``Tally`` and, with an output directory, writing its samples as one
Parquet file ``samples/part-<chunk>.parquet`` itself (on a cluster the directory must be on a
file system the workers share).  The merged tally, hence the summary, does not depend on
where the chunks ran.

Parquet columns (one row per sample): ``sample`` (global index), ``status`` (reason a sample
is not usable, ``ok`` otherwise), ``torque_{x,y,z}_nm`` (body), ``moment_{1,2,3}_kgm2``
(principal, in the sample's principal frame), ``mean_motion_rad_s``, ``damping_nms``,
``a, b, c`` (seed 000 §2, that frame), ``count`` (−1: not usable), ``target_continues``,
``target_stable``, ``target_angle_deg`` (NaN without a continuation).
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..core.uncertainty.evaluate import Evaluated
from ..core.uncertainty.model import STATUS, Samples
from ..core.uncertainty.run import Job, report, run_chunk
from ..core.uncertainty.summary import Tally
from .cluster import IN_PROCESS, Where, run_chunks


def samples_table(index: int, job: Job, samples: Samples, ev: Evaluated):
    """A pyarrow Table of one chunk's samples (module docstring)."""
    import pyarrow as pa

    start = index * job.chunk
    status = pa.DictionaryArray.from_arrays(pa.array(samples.status.astype(np.int8)), pa.array(list(STATUS)))
    cols = {
        "sample": pa.array(np.arange(start, start + len(samples), dtype=np.int64)),
        "status": status,
        **{f"torque_{k}_nm": pa.array(samples.torque[:, i]) for i, k in enumerate("xyz")},
        **{f"moment_{i + 1}_kgm2": pa.array(samples.moments[:, i]) for i in range(3)},
        "mean_motion_rad_s": pa.array(np.asarray(samples.mean_motion, dtype=float)),
        "damping_nms": pa.array(np.asarray(samples.damping, dtype=float)),
        **{k: pa.array(ev.abc[:, i]) for i, k in enumerate("abc")},
        "count": pa.array(ev.count.astype(np.int8)),
        "target_continues": pa.array(ev.continues),
        "target_stable": pa.array(ev.stable),
        "target_angle_deg": pa.array(np.degrees(ev.angle_rad)),
    }
    meta = {"sat_equilibria_ros": json.dumps({"seed": job.seed, "chunk": index, "chunk_size": job.chunk,
                                              "frames": "torque body axes; a, b, c and moments principal axes",
                                              "units": "N·m, kg·m², rad/s, N·m·s, deg"})}
    return pa.table(cols).replace_schema_metadata(meta)


def chunk_task(chunk: tuple[int, int], job: Job, out_dir: str | None = None) -> Tally:
    """One chunk: its tally; with ``out_dir``, its samples written to Parquet first."""
    tally, samples, ev = run_chunk(chunk, job)
    if out_dir is not None:
        import pyarrow.parquet as pq

        path = Path(out_dir) / "samples" / f"part-{chunk[0]:06d}.parquet"
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".parquet.tmp")
        pq.write_table(samples_table(chunk[0], job, samples, ev), tmp)
        tmp.replace(path)
    return tally


def run_monte_carlo(job: Job, where: Where = IN_PROCESS, out_dir: Path | None = None,
                    progress: Callable[[int, int], None] | None = None) -> dict:
    """Run ``job`` where asked; the report (``core.uncertainty.run.report``) with the
    run's wall time, samples/s and where it ran.  With ``out_dir``: the Parquet samples, the
    report as ``summary.json`` and the picture ``uncertainty.png``."""
    t0 = time.perf_counter()
    if out_dir is not None:
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        for old in (out_dir / "samples").glob("part-*.parquet"):
            old.unlink()  # a previous run's files would mix into this one
    tallies = run_chunks(chunk_task, job.chunks(), where, progress=progress, job=job,
                         out_dir=None if out_dir is None else str(out_dir.resolve()))
    tally = sum(tallies, Tally())
    out = report(job, tally)
    wall = time.perf_counter() - t0
    rate = job.samples / wall if wall > 0 else math.inf
    out["run"] = {"where": where.describe(), "wall_s": wall, "samples_per_s": rate}
    if out_dir is not None:
        from .plots import uncertainty_png

        out["files"] = {"samples": str(out_dir / "samples"), "summary": str(out_dir / "summary.json"),
                        "picture": str(out_dir / "uncertainty.png")}
        uncertainty_png(out_dir / "samples", out, out_dir / "uncertainty.png")
        (out_dir / "summary.json").write_text(json.dumps(out, indent=2) + "\n")
    return out
