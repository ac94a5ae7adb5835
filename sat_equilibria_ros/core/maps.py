# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Maps of the number of equilibria in the (b, c) plane at fixed a (seed 000 §4, Figs. 1–8).

``region_map(a)`` samples the certified count (``regions.classify_batch``, equal to the
scalar solver point for point) on a square grid; ``draw_map(a, out_png)`` draws it the way
the seed's figures do (b vertical, c horizontal, every connected region coloured by its
count and labelled with it at an interior point, the boundaries — sections of the
discriminant surface P2 = 0 — drawn as contour lines between the count levels);
``count_regions(a)`` counts the connected regions of each count class with
``scipy.ndimage.label``; ``draw_torque_map`` is the dimensional variant over two body
torque components (N·m) of a given spacecraft and orbit.

Domain of ``count_regions`` (documented choice)
-----------------------------------------------
The seed counts regions inside its box (4.1)–(4.2): |b|, |c| ≤ 2, b² + c² ≤ 4,
a² + b² + c² ≤ 5.  That box is only a bound on where equilibria can exist (the tight one is
a² + b² + c² ≤ 13/3, docs/existence_bound.md), so a region count must not depend on it.
``count_regions`` therefore counts the connected regions **of the whole (b, c) plane**: by
default (``extent=None``) the square is taken just large enough to contain the existence disk
b² + c² ≤ 13/3 − a² (outside it nothing exists, see ``solve/spectral.py``), so every region
with equilibria lies inside the square and the region without equilibria is the single
unbounded component plus any bounded "holes".
With an explicit ``extent`` the square |b|, |c| ≤ extent itself is the domain (regions cut
by its edge may split).

Regions versus points
---------------------
At a bifurcation value some classes exist only on a set of measure zero (isolated points
or curves, e.g. a = −2, b = c = 0 with 4 merged equilibria).  On a grid those show up at
most as a few pixels, and grid pixels exactly on a fold carry the fold's count
(4, 12 or 20: merged equilibria).  ``count_regions`` counts only the classes 0, 8, 16, 24
and only components of at least ``min_pixels`` pixels (default: 0.02 % of the square,
about 130 pixels at resolution 801); thinner slivers and points are left to the analysis
in ``tools/bifurcation_table.py``.  The grid includes the lines b = 0, c = 0 and b = ±c
(odd resolution, symmetric square), on which many regions touch at a corner: components
are 4-connected, so two regions meeting at a single point are two regions.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
import math
from typing import Any, TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .regions import classify_batch

if TYPE_CHECKING:
    from .model import Spacecraft

#: Counts of open regions (folds give 4, 12, 20: merged equilibria, measure zero).
REGION_COUNTS = (0, 8, 16, 24)
#: Largest b² + c² (at a = 0) and largest a² + b² + c² admitting an equilibrium.
TORQUE_NORM2_MAX = 13.0 / 3.0
#: Fraction of a pixel by which ``count_regions`` shifts the c grid off the symmetry lines.
GRID_SHIFT = 1.0 / 3.0
#: Colours of the count classes (0, 8, 16, 24) and of fold pixels.
COLOURS = {0: '#f2f2f2', 8: '#9ecae1', 16: '#fdd49e', 24: '#a1d99b'}
FOLD_COLOUR = '#444444'


def existence_radius(a: float) -> float:
    """Radius of the disk b² + c² ≤ 13/3 − a² outside which nothing exists (0 if empty)."""
    return math.sqrt(max(TORQUE_NORM2_MAX - a * a, 0.0))


def auto_extent(a: float) -> float:
    """Half-width of a square that contains the existence disk at this a with a margin."""
    return max(existence_radius(a) * 1.04, 0.1)


def region_map(
    a: float,
    extent: float = 2.0,
    resolution: int = 801,
    progress: Callable[[int, int], None] | None = None,
    shift: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Count on the grid |b|, |c| ≤ extent: ``(b_grid, c_grid, counts)``.

    ``b_grid`` and ``c_grid`` are 1-D (length ``resolution``), ``counts[i, j]`` is the
    number of equilibria at (a, b_grid[i], c_grid[j]) — rows b, columns c, as drawn
    (b vertical, c horizontal).  An odd resolution puts b = 0, c = 0 on the grid.
    ``shift`` moves the c grid by that fraction of a pixel (``count_regions`` uses it to
    keep grid points off the symmetry lines b = ±c, b = 0, c = 0, where thin cusps of
    regions would otherwise show up as chains of single pixels).
    """
    if resolution < 2:
        raise ValueError('resolution must be at least 2')
    if not extent > 0:
        raise ValueError('extent must be positive')
    g = np.linspace(-extent, extent, int(resolution))
    gc = g + shift * (g[1] - g[0])
    B, C = np.meshgrid(g, gc, indexing='ij')
    counts = classify_batch(float(a), B, C, progress=progress)
    return g, gc, counts


def label_regions(
    counts: np.ndarray, min_pixels: int | None = None, erode: bool = True
) -> list[dict[str, Any]]:
    """
    Connect components of each count class 0/8/16/24 (4-connected).

    Returns one dict per component of at least ``min_pixels`` pixels: ``count``, ``pixels``,
    ``index`` (row, column of its most interior pixel, i.e. largest distance to any other
    class) and ``touches_edge``.  Sorted by count, then by size (largest first).
    """
    from scipy import ndimage

    if min_pixels is None:
        min_pixels = default_min_pixels(counts.shape[0])
    out: list[dict[str, Any]] = []
    for cnt in REGION_COUNTS:
        mask = counts == cnt
        if erode:
            # one 4-neighbour erosion: regions that touch at a point (or within a pixel of
            # it) are separated, sub-pixel cusp tips and stray fold pixels are dropped
            mask = ndimage.binary_erosion(mask, border_value=1)
        if not mask.any():
            continue
        lab, m = ndimage.label(mask)
        if m == 0:
            continue
        idx = np.arange(1, m + 1)
        sizes = ndimage.sum_labels(mask, lab, idx)
        # distance to the nearest pixel of another class or to the square's edge
        depth = ndimage.distance_transform_edt(np.pad(mask, 1, mode='constant'))[1:-1, 1:-1]
        pos = ndimage.maximum_position(depth, lab, idx)
        edge = np.zeros(m + 1, dtype=bool)
        for border in (lab[0, :], lab[-1, :], lab[:, 0], lab[:, -1]):
            edge[np.unique(border)] = True
        for k, size, p in zip(idx, sizes, pos):
            if size >= min_pixels:
                out.append(
                    {
                        'count': cnt,
                        'pixels': int(size),
                        'index': (int(p[0]), int(p[1])),
                        'touches_edge': bool(edge[k]),
                    }
                )
    out.sort(key=lambda r: (r['count'], -r['pixels']))
    return out


def default_min_pixels(resolution: int) -> int:
    """Smallest (eroded) component counted as a region: 4 pixels."""
    return 4


def count_regions(
    a: float, extent: float | None = None, resolution: int = 801, min_pixels: int | None = None
) -> dict[int, int]:
    """
    Count the connected regions with 0, 8, 16, 24 equilibria in the (b, c) plane at a.

    ``extent=None`` (default): the whole plane (the square is sized to contain the
    existence disk, see the module docstring); otherwise the square |b|, |c| ≤ extent.
    Components smaller than ``min_pixels`` (points, slivers, fold pixels) are not counted.
    Classes without a region are reported as 0.
    """
    ext = auto_extent(a) if extent is None else float(extent)
    _, _, counts = region_map(a, ext, resolution, shift=GRID_SHIFT)
    regions = label_regions(counts, min_pixels)
    result = dict.fromkeys(REGION_COUNTS, 0)
    for r in regions:
        result[r['count']] += 1
    return result


def _draw_counts(
    ax: Any,
    x_grid: np.ndarray,
    y_grid: np.ndarray,
    counts: np.ndarray,
    label_min_pixels: int | None = None,
) -> None:
    """counts[i, j] at (x_grid[j], y_grid[i]): filled classes, fold lines, labels."""
    from matplotlib.colors import BoundaryNorm, ListedColormap

    cmap = ListedColormap([COLOURS[0], COLOURS[8], COLOURS[16], COLOURS[24]])
    norm = BoundaryNorm([-2, 4, 12, 20, 26], cmap.N)
    ax.pcolormesh(x_grid, y_grid, counts, cmap=cmap, norm=norm, shading='nearest', rasterized=True)
    if len(np.unique(counts)) > 1:
        ax.contour(x_grid, y_grid, counts, levels=[4, 12, 20], colors=FOLD_COLOUR, linewidths=0.9)
    n = counts.shape[0]
    for r in label_regions(
        counts, label_min_pixels if label_min_pixels is not None else max(4, n * n // 4000)
    ):
        i, j = r['index']
        ax.text(
            x_grid[j],
            y_grid[i],
            str(r['count']),
            ha='center',
            va='center',
            fontsize=9,
            fontweight='bold',
            color='#222222',
        )
    ax.set_aspect('equal')


def draw_map(
    a: float,
    out_png: str,
    extent: float = 2.0,
    resolution: int = 801,
    title: str | None = None,
    counts: np.ndarray | None = None,
) -> dict[int, int]:
    """
    Draw the (b, c) map at a like Figs.

    1–8 of seed 000 and save it to ``out_png``.

    b vertical, c horizontal; regions coloured by the number of equilibria and labelled
    with it; fold boundaries (P2 = 0) as dark contour lines; the existence circle
    b² + c² = 13/3 − a² dashed.  Returns the region counts of the drawn square
    (``{count: n_regions}``).  ``counts`` may pass a precomputed ``region_map``.
    """
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    if counts is None:
        b_grid, c_grid, counts = region_map(a, extent, resolution)
    else:
        b_grid = c_grid = np.linspace(-extent, extent, counts.shape[0])
    fig, ax = plt.subplots(figsize=(6.0, 6.0), dpi=110)
    _draw_counts(ax, c_grid, b_grid, counts)
    r = existence_radius(a)
    if r > 0:
        t = np.linspace(0, 2 * np.pi, 400)
        ax.plot(r * np.cos(t), r * np.sin(t), ls='--', lw=0.7, color='#888888')
    ax.set_xlim(-extent, extent)
    ax.set_ylim(-extent, extent)
    ax.set_xlabel('c')
    ax.set_ylabel('b')
    ax.set_title(title if title is not None else f'number of equilibria, a = {a:.6g}')
    return _save_and_count(fig, out_png, counts)


def _save_and_count(fig: Any, out_png: str, counts: np.ndarray) -> dict[int, int]:
    """Save and close the figure; the drawn square's region counts ``{count: n_regions}``."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(out_png)
    plt.close(fig)
    result = dict.fromkeys(REGION_COUNTS, 0)
    for reg in label_regions(counts):
        result[reg['count']] += 1
    return result


def torque_grid_abc(
    spacecraft_inertia: Spacecraft | ArrayLike,
    mean_motion: float,
    fixed_torque: Sequence[float],
    axes: tuple[int, int],
    extent_nm: float,
    resolution: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """
    Return (u_grid, v_grid, a, b, c) for body torques T = fixed_torque, two components swept.

    The components axes[0] = u, axes[1] = v are swept over [−extent_nm, extent_nm] (N·m);
    a, b, c have shape (resolution, resolution) with rows v (vertical), columns u
    (horizontal).
    """
    from .model import Spacecraft

    sc = (
        spacecraft_inertia
        if isinstance(spacecraft_inertia, Spacecraft)
        else Spacecraft(np.asarray(spacecraft_inertia, dtype=float))
    )
    i, j = axes
    if i == j or not {i, j} <= {0, 1, 2}:
        raise ValueError('axes must be two different body axes among 0, 1, 2')
    # (a, b, c) is linear in the body torque: its matrix from dimensionless_torque
    M = np.array([sc.dimensionless_torque(e, mean_motion) for e in np.eye(3)]).T  # (3, 3)
    g = np.linspace(-extent_nm, extent_nm, int(resolution))
    V, U = np.meshgrid(g, g, indexing='ij')
    T = np.broadcast_to(np.asarray(fixed_torque, dtype=float), U.shape + (3,)).copy()
    T[..., i] = U
    T[..., j] = V
    abc = T @ M.T
    return g, g.copy(), abc[..., 0], abc[..., 1], abc[..., 2]


def draw_torque_map(
    spacecraft_inertia: Spacecraft | ArrayLike,
    mean_motion: float,
    fixed_torque: Sequence[float],
    axes: tuple[int, int] = (0, 1),
    extent_nm: float = 1e-6,
    out_png: str = 'torque_map.png',
    resolution: int = 401,
    title: str | None = None,
) -> dict[int, int]:
    """
    Draw the number of equilibria over two body torque components (N·m), the third fixed.

    ``spacecraft_inertia``: a ``model.Spacecraft`` or a 3×3 inertia tensor (kg·m², body
    axes); ``mean_motion`` ω0 (rad/s); ``fixed_torque`` the body torque (N·m) whose
    components ``axes[0]`` (horizontal) and ``axes[1]`` (vertical) are swept over
    [−extent_nm, extent_nm].  The torque is mapped to (a, b, c) with
    ``Spacecraft.dimensionless_torque`` (principal axes, seed 000 §2).  Returns the
    region counts of the drawn square.
    """
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    u, v, a, b, c = torque_grid_abc(
        spacecraft_inertia, mean_motion, fixed_torque, axes, extent_nm, resolution
    )
    counts = classify_batch(a, b, c)
    names = 'xyz'
    fig, ax = plt.subplots(figsize=(6.0, 6.0), dpi=110)
    _draw_counts(ax, u, v, counts)
    ax.set_xlabel(f'body torque T{names[axes[0]]} (N·m)')
    ax.set_ylabel(f'body torque T{names[axes[1]]} (N·m)')
    k = ({0, 1, 2} - set(axes)).pop()
    ax.set_title(
        title
        if title is not None
        else f'number of equilibria, T{names[k]} = {float(np.asarray(fixed_torque)[k]):.3g} N·m'
    )
    ax.ticklabel_format(style='sci', scilimits=(-3, 3))
    return _save_and_count(fig, out_png, counts)
