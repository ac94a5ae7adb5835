# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
A Monte Carlo run.

N samples in chunks of fixed size, chunk i drawn from ``SeedSequence(seed, spawn_key=(i,))``, so
that its samples depend only on (seed, i) and the merged tally is the same however the chunks are
spread (``scale.montecarlo`` runs the same ``run_chunk`` on Dask workers). ``monte_carlo`` is the
in-process loop.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .evaluate import evaluate, Evaluated, Nominal, nominal
from .margin import fold_margin_sigma
from .model import Samples, UncertaintyModel
from .summary import summarize, Tally
from ..regions import region_label

#: samples per chunk: large enough for numpy to run at full speed, small enough for the
#: (chunk, 24, 3, 3) work arrays (~110 MB at the most) and for a fine progress report
CHUNK = 65_536


@dataclass(frozen=True, eq=False)
class Job:
    """Everything a worker needs for one run (picklable)."""

    model: UncertaintyModel
    nominal: Nominal
    seed: int
    samples: int
    chunk: int = CHUNK
    regions_only: bool = False

    def chunks(self) -> list[tuple[int, int]]:
        """(index, size) of every chunk."""
        starts = range(0, self.samples, self.chunk)
        return [(i, min(self.chunk, self.samples - start)) for i, start in enumerate(starts)]


def chunk_rng(seed: int, index: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))


def run_chunk(chunk: tuple[int, int], job: Job) -> tuple[Tally, Samples, Evaluated]:
    """Draw and evaluate chunk ``(index, size)`` of ``job``."""
    index, size = chunk
    samples = job.model.sample(size, chunk_rng(job.seed, index))
    ev = evaluate(samples, job.nominal, regions_only=job.regions_only)
    return Tally.of(ev), samples, ev


def make_job(
    model: UncertaintyModel,
    samples: int,
    seed: int = 0,
    attitude_dcm: ArrayLike | None = None,
    target_dcm: ArrayLike | None = None,
    regions_only: bool = False,
    chunk: int = CHUNK,
) -> Job:
    if samples < 1 or chunk < 1:
        raise ValueError('samples and chunk must be ≥ 1')
    return Job(
        model,
        nominal(model, attitude_dcm, target_dcm),
        int(seed),
        int(samples),
        int(chunk),
        regions_only,
    )


def report(job: Job, tally: Tally, fold_sigma: float | None = None) -> dict[str, Any]:
    """
    Return the run's JSON summary.

    The nominal advice, the probabilities (``summary.summarize``) and the fold margin in sigma
    (``margin.fold_margin_sigma``, computed unless given).
    """
    nom = job.nominal
    has_target = nom.target is not None and not job.regions_only
    abc = nom.solution.abc
    out = {
        'seed': job.seed,
        'chunk': job.chunk,
        'nominal': {
            'count': nom.count,
            'region': region_label(nom.count, False) if abc is not None else None,
            'abc': None if abc is None else [float(v) for v in abc],
            'stable': int(nom.stable.sum()),
            'target_index': nom.target,
            'target_quaternion_xyzw': None
            if nom.target is None
            else [float(v) for v in nom.solution.equilibria.quaternions_xyzw[nom.target]],
        },
        **summarize(tally, nom.count if abc is not None else None, has_target),
    }
    sigma = fold_margin_sigma(job.model) if fold_sigma is None else fold_sigma
    out['fold_margin_sigma'] = None if not math.isfinite(sigma) else float(sigma)
    return out


def monte_carlo(
    job: Job,
    progress: Callable[[int, int], None] | None = None,
    keep: Callable[[int, Samples, Evaluated], None] | None = None,
) -> tuple[Tally, dict[str, Any]]:
    """
    Every chunk of ``job`` in this process, in order: (the merged tally, the report).

    ``keep(index, samples, evaluated)`` sees each chunk's per-sample results.
    """
    tally = Tally()
    chunks = job.chunks()
    for k, chunk in enumerate(chunks, start=1):
        t, samples, ev = run_chunk(chunk, job)
        tally = tally + t
        if keep is not None:
            keep(chunk[0], samples, ev)
        if progress is not None:
            progress(k, len(chunks))
    return tally, report(job, tally)
