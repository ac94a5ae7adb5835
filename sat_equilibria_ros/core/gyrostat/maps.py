# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Region maps of the gyrostat (not in the seeds).

The number of equilibria over a plane of two rotor-momentum components, for one spacecraft and
environment.

``gyrostat_map`` solves a raster of rotor momenta k = base + u e_i + v e_j (N·m·s, body
axes i, j) in boustrophedon order, each point continued from its neighbour
(``sweep.solve_gyrostat_many``) and certified on its own.  The boundaries between count
classes are where two real equilibria merge (a fold of (*)): on every grid edge whose two
certified ends differ in count, the fold is located by bisection on the count (each
probe continued from the nearer end), and the two equilibria that merge there are
checked to approach each other (``GyrostatMap.folds``, ``fold_gap``).  ``draw_gyrostat_map``
colours the raster by count (24/20/16/12/8/4/0), marks points that are not certified
complete, and draws the fold points on top, as the constant-torque maps draw their
discriminant curves.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .direct import GyrostatSolution, solve_gyrostat
from .sweep import solve_gyrostat_many
from ..environment import as_environment, EnvironmentLike, TidalEnvironment
from ..model import Spacecraft

#: Colours of the count classes (folds carry odd merged counts only on measure zero).
COLOURS = {
    24: '#238b45',
    20: '#74c476',
    16: '#fdd49e',
    12: '#fc8d59',
    8: '#9ecae1',
    4: '#807dba',
    0: '#f2f2f2',
}
AXIS_NAMES = 'xyz'


@dataclass(frozen=True, eq=False)
class GyrostatMap:
    """
    Counts on the grid (v rows, u columns).

    ``complete`` where the real set is proved complete, ``certified`` where all 24 complex
    solutions are; ``folds`` (F, 2) the fold points (u, v) in N·m·s on the grid edges whose ends
    differ in count (several per edge if several folds fall in one grid step), ``fold_counts`` (F,
    2) the counts just on either side of each, ``fold_gap`` (F,) the distance between the two
    closest equilibria on the side with more of them at the located fold (max-abs over the DCM
    entries), which is small where the boundary is a fold, ``fold_bracket`` (F,) the bracket's
    length as a fraction of the grid step (2^-iterations, more where a probe could not be
    certified).
    """

    spacecraft: Spacecraft
    environment: TidalEnvironment
    axes: tuple[int, int]
    base: np.ndarray
    torque: np.ndarray
    u: np.ndarray
    v: np.ndarray
    count: np.ndarray
    complete: np.ndarray
    certified: np.ndarray
    folds: np.ndarray
    fold_counts: np.ndarray
    fold_gap: np.ndarray
    fold_bracket: np.ndarray

    def fractions(self) -> dict[int, float]:
        """Area fraction of each count among the certified-complete points."""
        c = self.count[self.complete]
        return {int(k): float(np.mean(c == k)) for k in np.unique(c)} if c.size else {}

    def to_dict(self) -> dict[str, Any]:
        return {
            'axes': [AXIS_NAMES[a] for a in self.axes],
            'base_rotor_momentum_nms': self.base.tolist(),
            'torque_nm': self.torque.tolist(),
            'environment': self.environment.to_dict(),
            'principal_moments': self.spacecraft.principal_moments.tolist(),
            'u_nms': [float(self.u[0]), float(self.u[-1]), len(self.u)],
            'v_nms': [float(self.v[0]), float(self.v[-1]), len(self.v)],
            'fractions': {str(k): v for k, v in self.fractions().items()},
            'counts_seen': sorted(int(k) for k in np.unique(self.count[self.complete])),
            'not_complete': int((~self.complete).sum()),
            'certified': int(self.certified.sum()),
            'points': int(self.count.size),
            'folds': len(self.folds),
            'fold_gap_max': float(self.fold_gap.max()) if len(self.fold_gap) else None,
            'fold_bracket_max': float(self.fold_bracket.max()) if len(self.fold_bracket) else None,
        }


def _closest_pair(sol: GyrostatSolution) -> float:
    """Smallest max-abs distance between two of the equilibria (their y, α axes)."""
    R = sol.equilibria.dcm
    if len(R) < 2:
        return np.inf
    X = R.reshape(len(R), 9)
    d = np.abs(X[:, None] - X[None]).max(axis=2)
    np.fill_diagonal(d, np.inf)
    return float(d.min())


def _bisect_fold(
    spacecraft: Spacecraft,
    env: TidalEnvironment,
    torque: ArrayLike | None,
    k0: ArrayLike,
    s0: GyrostatSolution,
    k1: ArrayLike,
    s1: GyrostatSolution,
    iters: int,
) -> tuple[np.ndarray, float, tuple[int, int], np.ndarray, GyrostatSolution, float]:
    """
    Locate a count change on the segment k0 → k1 (both ends complete) by bisection.

    Each probe is continued from the k0-side end of the bracket; returns (k at the fold, the
    merging pair's distance on the side with more equilibria, the counts on either side, the
    end of the bracket on the k1 side and its solution, the bracket's length as a fraction of
    the segment — larger than 2^-iters where a probe could not be certified).
    """
    a, b, sa, sb = np.asarray(k0, float), np.asarray(k1, float), s0, s1
    length = 1.0
    for _ in range(iters):
        m = 0.5 * (a + b)
        sm = solve_gyrostat(spacecraft, m, env, torque, warm_from=sa)
        if not sm.report.real_complete:
            break
        length *= 0.5
        if sm.count == sa.count:
            a, sa = m, sm
        else:
            b, sb = m, sm
    more = sa if sa.count > sb.count else sb
    return 0.5 * (a + b), _closest_pair(more), (sa.count, sb.count), b, sb, length


def _edge_folds(
    spacecraft: Spacecraft,
    env: TidalEnvironment,
    torque: ArrayLike | None,
    k0: ArrayLike,
    s0: GyrostatSolution,
    k1: ArrayLike,
    s1: GyrostatSolution,
    iters: int,
) -> list[tuple[np.ndarray, float, tuple[int, int], float]]:
    """
    Every fold found on one grid edge.

    After each located fold the rest of the edge is searched again while its ends still differ
    (several folds may fall in one grid step).
    """
    found: list[tuple[np.ndarray, float, tuple[int, int], float]] = []
    a, sa = np.asarray(k0, float), s0
    span = float(np.abs(np.asarray(k1, float) - a).max())
    while sa.count != s1.count and len(found) < 8:
        kf, gap, counts, b, sb, length = _bisect_fold(
            spacecraft, env, torque, a, sa, k1, s1, iters
        )
        width = length * float(np.abs(np.asarray(k1, float) - a).max()) / span if span > 0 else 0.0
        found.append((kf, gap, counts, width))
        if np.array_equal(b, np.asarray(k1, float)):
            break
        a, sa = b, sb
    return found


def gyrostat_map(
    spacecraft: Spacecraft,
    environment: EnvironmentLike | None = None,
    *,
    u_range: Sequence[float],
    v_range: Sequence[float],
    resolution: int | Sequence[int] = 40,
    axes: Sequence[int] = (0, 1),
    base: ArrayLike | None = None,
    torque: ArrayLike | None = None,
    fold_iterations: int = 12,
    mean_motion: float | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> GyrostatMap:
    """
    Count the equilibria over k = base + u e_axes[0] + v e_axes[1] (N·m·s, body axes).

    u ∈ u_range, v ∈ v_range (resolution points per side, or (nu, nv); an even count keeps a
    symmetric grid off the principal axes, where folds sit at round values), with a constant
    body torque (N·m) if given; folds located on the grid edges (``fold_iterations``
    bisections each: a fold is placed to 2^-iterations of a grid step; 0 = none).
    """
    env = as_environment(environment if environment is not None else mean_motion)
    if isinstance(resolution, int | np.integer):
        nu = nv = int(resolution)
    else:
        nu, nv = (int(x) for x in resolution)
    i, j = int(axes[0]), int(axes[1])
    if i == j or {i, j} - {0, 1, 2}:
        raise ValueError(
            f'axes must be two different body axes 0, 1, 2 (x, y, z), got {tuple(axes)}'
        )
    if nu < 2 or nv < 2:
        raise ValueError('resolution must be at least 2 points per side')
    u = np.linspace(float(u_range[0]), float(u_range[1]), nu)
    v = np.linspace(float(v_range[0]), float(v_range[1]), nv)
    k_base = np.zeros(3) if base is None else np.asarray(base, dtype=float).reshape(3)
    T = np.zeros(3) if torque is None else np.asarray(torque, dtype=float).reshape(3)
    # boustrophedon raster: consecutive points are grid neighbours
    order = [
        (r, c) for r in range(nv) for c in (range(nu) if r % 2 == 0 else range(nu - 1, -1, -1))
    ]
    K = np.repeat(k_base[None], len(order), axis=0)
    K[:, i] += [u[c] for _, c in order]
    K[:, j] += [v[r] for r, _ in order]
    sweep = solve_gyrostat_many(spacecraft, K, env, T, keep_solutions=True, progress=progress)
    assert sweep.solutions is not None
    grid: dict[tuple[int, int], GyrostatSolution] = dict(zip(order, sweep.solutions, strict=True))
    where = {rc: n for n, rc in enumerate(order)}
    count = np.zeros((nv, nu), int)
    complete = np.zeros((nv, nu), bool)
    certified = np.zeros((nv, nu), bool)
    for (r, c), sol in grid.items():
        count[r, c], complete[r, c], certified[r, c] = (
            sol.count,
            sol.report.real_complete,
            sol.report.certified,
        )
    folds, sides, gaps, widths = [], [], [], []
    if fold_iterations > 0:
        for (r, c), s0 in grid.items():
            for r1, c1 in ((r, c + 1), (r + 1, c)):
                if r1 >= nv or c1 >= nu:
                    continue
                s1 = grid[(r1, c1)]
                if (
                    not (s0.report.real_complete and s1.report.real_complete)
                    or s0.count == s1.count
                ):
                    continue
                for kf, gap, counts, width in _edge_folds(
                    spacecraft,
                    env,
                    T,
                    K[where[(r, c)]],
                    s0,
                    K[where[(r1, c1)]],
                    s1,
                    fold_iterations,
                ):
                    folds.append((kf[i] - k_base[i], kf[j] - k_base[j]))
                    sides.append(counts)
                    gaps.append(gap)
                    widths.append(width)
    return GyrostatMap(
        spacecraft,
        env,
        (i, j),
        k_base,
        T,
        u,
        v,
        count,
        complete,
        certified,
        np.array(folds).reshape(-1, 2),
        np.array(sides, int).reshape(-1, 2),
        np.array(gaps),
        np.array(widths),
    )


def draw_gyrostat_map(gmap: GyrostatMap, out_png: str, title: str | None = None) -> None:
    """
    Draw the map into the PNG file ``out_png``.

    Counts coloured, points not certified complete marked ×, folds as black dots (matplotlib, Agg).
    """
    import matplotlib

    matplotlib.use('Agg')
    from matplotlib import pyplot as plt
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    levels = sorted(COLOURS)
    cmap = ListedColormap([COLOURS[k] for k in levels])
    norm = BoundaryNorm([k - 2 for k in levels] + [levels[-1] + 2], cmap.N)
    fig, ax = plt.subplots(figsize=(6.4, 5.6), dpi=120)
    ax.pcolormesh(gmap.u, gmap.v, gmap.count, cmap=cmap, norm=norm, shading='nearest')
    if len(gmap.folds):
        ax.plot(
            gmap.folds[:, 0],
            gmap.folds[:, 1],
            '.',
            color='black',
            ms=1.6,
            label='fold (two equilibria merge)',
        )
    bad = ~gmap.complete
    if bad.any():
        vv, uu = np.nonzero(bad)
        ax.plot(gmap.u[uu], gmap.v[vv], 'x', color='red', ms=4, label='not certified complete')
    seen = sorted(set(np.unique(gmap.count[gmap.complete]).tolist()), reverse=True)
    handles = [Patch(color=COLOURS.get(k, 'white'), label=f'{k} equilibria') for k in seen]
    h2, _ = ax.get_legend_handles_labels()
    ax.legend(handles=handles + h2, loc='upper right', fontsize=7, framealpha=0.85)
    names = [AXIS_NAMES[a] for a in gmap.axes]
    ax.set_xlabel(
        f'rotor momentum k_{names[0]} − {gmap.base[gmap.axes[0]]:g}, N·m·s (body {names[0]})'
    )
    ax.set_ylabel(
        f'rotor momentum k_{names[1]} − {gmap.base[gmap.axes[1]]:g}, N·m·s (body {names[1]})'
    )
    ax.ticklabel_format(style='sci', scilimits=(-3, 3))
    ax.set_title(title or 'number of equilibria of the gyrostat', fontsize=9)
    fig.tight_layout()
    fig.savefig(out_png)
    plt.close(fig)
