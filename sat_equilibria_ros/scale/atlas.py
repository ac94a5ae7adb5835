# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Region atlas.

The number of equilibria at every voxel centre of a cube of torques, computed on Dask and stored as
a chunked Zarr array of int8 counts.

Two cubes (``AtlasCube``):

* ``abc``: the dimensionless torque (a, b, c) of seed 000 §2 (principal axes) over
  [−L, L]³; the default L = √(13/3) encloses every equilibrium (none exists beyond
  a² + b² + c² = 13/3);
* ``torque``: the body-frame torque (Tx, Ty, Tz) in N·m over [−T, T]³ for a spacecraft
  (inertia tensor in body axes, kg·m²) on a circular orbit of mean motion ω0 (rad/s); each
  voxel's torque becomes (a, b, c) = (Pᵀ T) ⊘ s with P = ``body_from_principal``
  (v_body = P · v_principal) and s = ``torque_scale(ω0)`` (N·m), the conversion of
  ``Spacecraft.dimensionless_torque``.  Equal principal moments have no (a, b, c): refused.

Voxel centres: along each axis x_i = (2i + 1 − R) · E / R, i = 0 … R−1 (spacing 2E/R, E the
half-width), so x_{R−1−i} = −x_i exactly and no centre lies on a face.  Array index
[i, j, k] ↔ (x_i, y_j, z_k): axis 0 is a (Tx), axis 1 b (Ty), axis 2 c (Tz).  Values: counts
of ``regions.classify_batch`` (0, 8, 16, 24; 4, 12, 20 only within tolerance of a fold);
−1, the fill value, is a voxel never written (an interrupted run: attribute ``complete``
false).  The attributes (``atlas_attributes``) say all of this in the store itself.

Memory: every block computes its own coordinates from ``block_info`` and is written to the
store where it was computed; the client receives one 25-bin histogram per block.  The store
and the histograms are one graph, so each block is classified once (no second read).  A block
in classification needs ≈ ``VOXEL_BYTES`` per voxel (measured ≈ 42 B at 256³) and the client
≈ ``BLOCK_BYTES`` per block (its three tasks and its histogram; measured 11.5 kB):
``check_atlas_size`` refuses a grid beyond the memory budget before anything is allocated, and
this process classifies no more blocks at once than fit.
"""

from __future__ import annotations

from collections.abc import Callable
import contextlib
from dataclasses import dataclass, field
from functools import partial
import json
import math
from pathlib import Path
import shutil
import time
from typing import Any

import dask
import dask.array as da
import numpy as np

from .cluster import check_run_memory, dask_client, run_threads, Where
from .. import __version__
from ..core.environment import check_mean_motion
from ..core.model import Spacecraft
from ..core.regions import classify_batch
from ..errors import InputError

#: Half-width of the default (a, b, c) cube: the existence bound a² + b² + c² ≤ 13/3.
DEFAULT_EXTENT = math.sqrt(13.0 / 3.0)
DEFAULT_CHUNK = 128
MAX_CHUNK = 256  # a block of 256³ points needs ≈ 0.7 GB of temporaries per thread
MAX_RESOLUTION = 10_000  # 10¹² voxels, 1 TB of int8 before compression
MAX_BLOCKS = 2**21  # blocks of one graph
#: working memory of one voxel of a block while it is classified, bytes (measured ≈ 42 B)
VOXEL_BYTES = 48
#: memory of one block in the client (tasks and histogram), bytes (measured ≈ 11.5 kB)
BLOCK_BYTES = 16_000
#: Stored value of a voxel that was never written.
FILL = -1
#: Histogram bins per block: counts 0 … 24.
NBINS = 25
FORMAT = 'sat_equilibria_ros.atlas'
FORMAT_VERSION = 1


@dataclass(frozen=True)
class AtlasCube:
    """
    The sampled cube: ``resolution`` R voxels per side over [−extent, extent]³.

    Without ``spacecraft``: the dimensionless (a, b, c) cube (extent L, dimensionless).
    With it: the body-frame torque cube (extent T in N·m) of that spacecraft (inertia in body
    axes, kg·m²) at mean motion ``mean_motion`` ω0 (rad/s).  Raises ``InputError``.
    """

    resolution: int
    extent: float = DEFAULT_EXTENT
    spacecraft: Spacecraft | None = None
    mean_motion: float | None = None
    #: s = ω0² (C − B, A − C, B − A), N·m (torque cube only)
    scale_nm: np.ndarray | None = field(init=False, default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        R = self.resolution
        if (
            isinstance(R, bool)
            or not isinstance(R, int | np.integer)
            or not 2 <= R <= MAX_RESOLUTION
        ):
            raise InputError(
                f'resolution must be an integer in [2, {MAX_RESOLUTION}] voxels per side,'
                f' got {R!r}'
            )
        units = 'N·m' if self.spacecraft is not None else '(dimensionless)'
        if not (math.isfinite(self.extent) and 0.0 < self.extent <= 1e300):
            raise InputError(
                f"the cube's half-width must be positive and finite, got {self.extent!r} {units}"
            )
        if self.spacecraft is None:
            if self.mean_motion is not None:
                raise InputError(
                    'a mean motion goes with a spacecraft (torque cube), not with the (a, b, c)'
                    ' cube'
                )
            return
        if self.mean_motion is None:
            raise InputError("a torque cube needs the orbit's mean motion ω0 (rad/s)")
        if equal := self.spacecraft.equal_moments():
            raise InputError(
                f'principal moments {", ".join(str(i + 1) for i in equal)} are equal '
                f'({self.spacecraft.principal_moments.tolist()} kg·m²): the torque has no '
                'dimensionless form (a, b, c), so there is no torque atlas'
            )
        s = self.spacecraft.torque_scale(check_mean_motion(self.mean_motion))
        with np.errstate(over='ignore'):
            reach = (
                self.extent * np.abs(self.spacecraft.body_from_principal).sum(axis=0) / np.abs(s)
            )
        if not np.all(np.isfinite(reach)):
            raise InputError(
                f'a torque of {self.extent:g} N·m overflows the dimensionless form '
                f'(ω0² · moment differences = {s.tolist()} N·m)'
            )
        object.__setattr__(self, 'scale_nm', s)

    @property
    def kind(self) -> str:
        return 'abc' if self.spacecraft is None else 'torque'

    @property
    def axes(self) -> tuple[str, str, str]:
        return ('a', 'b', 'c') if self.spacecraft is None else ('Tx', 'Ty', 'Tz')

    @property
    def units(self) -> str:
        return '1' if self.spacecraft is None else 'N·m'

    @property
    def points(self) -> int:
        return int(self.resolution) ** 3

    def centres(self, start: int = 0, stop: int | None = None) -> np.ndarray:
        """Voxel centres x_i = (2i + 1 − R) · E / R for i in [start, stop) (one axis)."""
        R = int(self.resolution)
        i = np.arange(start, R if stop is None else stop, dtype=float)
        return (2.0 * i + 1.0 - R) * self.extent / R

    def abc_reach(self) -> tuple[float, float, float]:
        """Largest |a|, |b|, |c| over the cube's corners (the cube in (a, b, c))."""
        if self.spacecraft is None:
            return (self.extent,) * 3
        assert self.scale_nm is not None
        r = (
            self.extent
            * np.abs(self.spacecraft.body_from_principal).sum(axis=0)
            / np.abs(self.scale_nm)
        )
        return float(r[0]), float(r[1]), float(r[2])

    def _block_function(self) -> Callable[..., np.ndarray]:
        if self.spacecraft is None:
            return partial(_classify_block, int(self.resolution), float(self.extent), None, None)
        assert self.scale_nm is not None
        return partial(
            _classify_block,
            int(self.resolution),
            float(self.extent),
            np.array(self.spacecraft.body_from_principal.T),
            np.array(self.scale_nm),
        )


def _classify_block(
    R: int,
    E: float,
    principal_from_body: np.ndarray | None,
    s: np.ndarray | None,
    block_info: dict[Any, Any] | None = None,
) -> np.ndarray:
    """Count (int8) of one block, from its own voxel centres (``block_info`` location)."""
    assert block_info is not None
    (i0, i1), (j0, j1), (k0, k1) = block_info[None]['array-location']
    x, y, z = (
        (2.0 * np.arange(lo, hi, dtype=float) + 1.0 - R) * E / R
        for lo, hi in ((i0, i1), (j0, j1), (k0, k1))
    )
    x, y, z = x[:, None, None], y[None, :, None], z[None, None, :]
    if principal_from_body is None or s is None:
        counts = classify_batch(x, y, z)
    else:  # T_principal = Pᵀ T_body; (a, b, c) = T_principal ⊘ s
        Q = principal_from_body
        a, b, c = ((Q[n, 0] * x + Q[n, 1] * y + Q[n, 2] * z) / s[n] for n in range(3))
        counts = classify_batch(a, b, c)
    return counts.astype(np.int8)


def _histogram_block(block: np.ndarray) -> np.ndarray:
    return np.bincount(block.ravel(), minlength=NBINS).reshape(1, 1, 1, NBINS)


def atlas_attributes(cube: AtlasCube, chunk: int) -> dict[str, Any]:
    """Return the Zarr attributes: what the stored array is, in its own words (JSON)."""
    R, E = int(cube.resolution), float(cube.extent)
    attrs: dict[str, Any] = {
        'format': FORMAT,
        'format_version': FORMAT_VERSION,
        'package': 'sat_equilibria_ros',
        'package_version': __version__,
        'kind': cube.kind,
        'description': (
            'number of equilibria of a rigid satellite on a circular orbit under gravity gradient'
            ' and a constant torque (seed 000), at each voxel centre of the cube'
        ),
        'values': (
            'count of equilibria: 0, 8, 16, 24 (4, 12, 20 only within tolerance of a fold);'
            ' -1 = not written'
        ),
        'fill_value': FILL,
        'axes': list(cube.axes),
        'units': [cube.units] * 3,
        'frame': (
            'dimensionless torque (a, b, c) of seed 000 §2, principal axes'
            if cube.spacecraft is None
            else 'torque in body axes (the frame of the inertia tensor), N·m'
        ),
        'extent': E,
        'resolution': R,
        'spacing': 2.0 * E / R,
        'voxel_centre': (
            'x[i] = (2*i + 1 - resolution) * extent / resolution, i = 0 .. resolution-1,'
            ' every axis'
        ),
        'index_order': 'array[i, j, k] is the voxel at (axes[0][i], axes[1][j], axes[2][k])',
        'chunk': int(chunk),
        'complete': False,
    }
    sc, w0, s = cube.spacecraft, cube.mean_motion, cube.scale_nm
    if sc is not None and w0 is not None and s is not None:
        attrs.update(
            {
                'inertia_kg_m2': sc.inertia.tolist(),
                'principal_moments_kg_m2': sc.principal_moments.tolist(),
                'body_from_principal': sc.body_from_principal.tolist(),
                'mean_motion_rad_s': float(w0),
                'torque_scale_nm': s.tolist(),
                'abc_of_torque': (
                    '(a, b, c) = (body_from_principal^T T) / torque_scale_nm, elementwise'
                ),
            }
        )
    return attrs


@dataclass(frozen=True)
class AtlasSummary:
    """
    What an atlas run did.

    ``voxels`` and ``fractions`` (of the cube's volume) per count of equilibria, ``abc_reach``
    (largest |a|, |b|, |c| in the cube), the compute time ``elapsed_s`` (store creation to the last
    write; not a cluster's start-up) and where it ran.
    """

    out: str
    kind: str
    resolution: int
    extent: float
    units: str
    chunk: int
    points: int
    voxels: dict[int, int]
    fractions: dict[int, float]
    abc_reach: tuple[float, float, float]
    elapsed_s: float
    points_per_s: float
    where: str
    workers: int
    threads: int

    def to_json(self) -> dict[str, Any]:
        d = dict(self.__dict__)
        d['voxels'] = {str(k): v for k, v in self.voxels.items()}
        d['fractions'] = {str(k): v for k, v in self.fractions.items()}
        d['abc_reach'] = list(self.abc_reach)
        return d


def check_atlas_size(
    resolution: int, chunk: int, where: Where | None = None, budget: int | None = None
) -> None:
    """
    Raise ``InputError`` unless an atlas of ``resolution``³ voxels fits the budgets.

    The atlas is in blocks of edge ``chunk``; the budgets are the memory budget
    (``cluster.check_run_memory``; module docstring) and the graph's block limit.  Nothing is
    allocated.
    """
    R, edge = int(resolution), min(int(chunk), int(resolution))
    nblocks = -(-R // edge)
    if nblocks**3 > MAX_BLOCKS:
        raise InputError(
            f'{nblocks}³ blocks are too many for one graph (at most {MAX_BLOCKS}): '
            f'use a larger chunk than {edge}'
        )
    check_run_memory(
        f'an atlas of {R}³ voxels in blocks of {edge}³ ({nblocks**3} blocks)',
        nblocks**3,
        BLOCK_BYTES,
        edge**3 * VOXEL_BYTES,
        Where() if where is None else where,
        budget,
    )


def is_atlas(path: Path) -> bool:
    """
    Check whether ``path`` is an atlas store: a Zarr v3 array written by ``build_atlas``.

    It is told by its ``format`` attribute in ``zarr.json``, and must hold nothing but that and
    its chunks (``c/``); no symbolic link is followed.
    """
    meta = path / 'zarr.json'
    if path.is_symlink() or meta.is_symlink() or not meta.is_file():
        return False
    for entry in path.iterdir():
        if not (
            entry.name == 'zarr.json'
            or (entry.name == 'c' and entry.is_dir() and not entry.is_symlink())
        ):
            return False
    try:
        with meta.open('rb') as f:
            data = json.loads(f.read(1 << 20).decode('utf-8'))
    except (OSError, UnicodeDecodeError, ValueError):
        return False
    if not isinstance(data, dict):
        return False
    attrs = data.get('attributes')
    return (
        data.get('node_type') == 'array'
        and isinstance(attrs, dict)
        and attrs.get('format') == FORMAT
    )


def check_output(path: Path, overwrite: bool = False) -> None:
    """
    ``InputError`` unless ``path`` is free.

    absent, an empty directory, or (``overwrite``) an atlas written here before (``is_atlas``).
    Never replaces anything else (a file, a directory of other things, a Zarr store or group that
    is not an atlas).
    """
    if not path.exists() and not path.is_symlink():
        return
    if not path.is_dir():
        raise InputError(f'output path {path} exists and is not a directory (a Zarr store is one)')
    if not any(path.iterdir()):
        return
    if not overwrite:
        raise InputError(
            f'output path {path} exists and is not empty (--overwrite replaces an atlas there)'
        )
    if not is_atlas(path):
        raise InputError(
            f'refusing to overwrite {path}: it is not a Zarr store of an atlas'
            ' (an array written by sat-equilibria atlas, with nothing else in it)'
        )


def build_atlas(
    cube: AtlasCube,
    out: str | Path,
    *,
    chunk: int = DEFAULT_CHUNK,
    where: Where | None = None,
    overwrite: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> AtlasSummary:
    """
    Classify every voxel of ``cube`` and store the counts at ``out``.

    ``out`` is a Zarr v3 array of int8, chunks of edge ``chunk``; the counts are computed
    ``where`` asked (``scale.cluster.Where``, default this process; for a scheduler the path
    must be on a file system that every worker shares).

    The volume fraction of each count comes from the same graph.  ``progress(done, total)``
    after each finished block.  Raises ``InputError`` for a bad chunk or output path.
    """
    if (
        isinstance(chunk, bool)
        or not isinstance(chunk, int | np.integer)
        or not 1 <= chunk <= MAX_CHUNK
    ):
        raise InputError(
            f'chunk must be an integer edge in [1, {MAX_CHUNK}] voxels, got {chunk!r}'
        )
    R = int(cube.resolution)
    chunk = min(int(chunk), R)
    nblocks = -(-R // chunk)
    where = Where() if where is None else where
    check_atlas_size(R, chunk, where)
    path = Path(out).expanduser().absolute()
    check_output(path, overwrite)

    import zarr

    with contextlib.ExitStack() as stack:
        client = stack.enter_context(
            dask_client(where)
        )  # InputError: a scheduler that does not answer
        t0 = time.perf_counter()
        if path.exists() and any(path.iterdir()):
            shutil.rmtree(path)  # a Zarr store (check_output), to be replaced
        target = zarr.create_array(
            store=str(path),
            shape=(R, R, R),
            chunks=(chunk,) * 3,
            dtype='int8',
            fill_value=FILL,
            dimension_names=cube.axes,
            attributes=atlas_attributes(cube, chunk),
        )
        edges = (chunk,) * (R // chunk) + ((R % chunk,) if R % chunk else ())
        counts = da.map_blocks(
            cube._block_function(),
            chunks=(edges,) * 3,
            dtype=np.int8,
            meta=np.empty((0, 0, 0), dtype=np.int8),
        )
        hist = counts.map_blocks(
            _histogram_block,
            new_axis=3,
            chunks=(1, 1, 1, NBINS),
            dtype=np.int64,
            meta=np.empty((0, 0, 0, 0), dtype=np.int64),
        )
        # zarr chunks = dask blocks: no lock; a zarr Array is a store target (dask types it as
        # numpy ArrayLike)
        stored = da.store(counts, target, lock=False, compute=False)  # type: ignore[arg-type]
        total = nblocks**3
        if client is None:
            bins = _compute_threads(
                stored,
                hist,
                total,
                progress,
                run_threads(total, BLOCK_BYTES, chunk**3 * VOXEL_BYTES),
            )
            workers, threads = 1, dask.system.CPU_COUNT
        else:
            bins = _compute_client(client, stored, hist, total, progress)
            info = client.scheduler_info()['workers']
            workers, threads = len(info), sum(int(w.get('nthreads', 1)) for w in info.values())
        elapsed = time.perf_counter() - t0
        voxels = {n: int(bins[n]) for n in range(NBINS) if bins[n] or n in (0, 8, 16, 24)}
        if sum(voxels.values()) != cube.points:
            raise RuntimeError(
                f'histogram of {sum(voxels.values())} voxels, expected {cube.points}'
            )
        fractions = {n: v / cube.points for n, v in voxels.items()}
        target.update_attributes(
            {
                'complete': True,
                'voxels': {str(k): v for k, v in voxels.items()},
                'fractions': {str(k): v for k, v in fractions.items()},
            }
        )
    return AtlasSummary(
        out=str(path),
        kind=cube.kind,
        resolution=R,
        extent=float(cube.extent),
        units=cube.units,
        chunk=chunk,
        points=cube.points,
        voxels=voxels,
        fractions=fractions,
        abc_reach=cube.abc_reach(),
        elapsed_s=elapsed,
        points_per_s=cube.points / elapsed,
        where=where.describe(),
        workers=workers,
        threads=threads,
    )


def _compute_threads(
    stored: Any,
    hist: Any,
    total: int,
    progress: Callable[[int, int], None] | None,
    num_workers: int | None = None,
) -> np.ndarray:
    from dask.diagnostics import Callback

    done = [0]
    name = hist.name

    def _posttask(key: Any, result: Any, dsk: Any, state: Any, worker_id: Any) -> None:
        if isinstance(key, tuple) and key[0] == name:
            done[0] += 1
            if progress is not None:
                progress(done[0], total)

    with Callback(posttask=_posttask):
        _, blocks = dask.compute(stored, hist, scheduler='threads', num_workers=num_workers)
    return np.asarray(blocks).sum(axis=(0, 1, 2))


def _compute_client(
    client: Any, stored: Any, hist: Any, total: int, progress: Callable[[int, int], None] | None
) -> np.ndarray:
    from distributed import as_completed, futures_of

    stored_p, hist_p = client.persist([stored, hist])  # one graph: each block classified once
    for n, _ in enumerate(as_completed(futures_of(hist_p)), start=1):
        if progress is not None:
            progress(n, total)
    blocks = client.compute(hist_p).result()  # raises if a block failed
    client.compute(stored_p).result()  # raises if a write failed
    return np.asarray(blocks).sum(axis=(0, 1, 2))
