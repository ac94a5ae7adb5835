# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The picture of a Monte Carlo run.

The count histogram with its Wilson intervals, the samples in the (a, b) plane coloured by their
number of equilibria, and the distribution of the target continuation's angle (matplotlib, Agg).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

#: samples drawn in the scatter (read from the first Parquet files)
SCATTER_MAX = 40_000
COLOURS = {0: '#7f7f7f', 8: '#d62728', 16: '#ff7f0e', 24: '#2ca02c'}


def _read_some(samples_dir: Path, limit: int) -> dict[str, np.ndarray]:
    import pyarrow.parquet as pq

    parts, have = [], 0
    for f in sorted(Path(samples_dir).glob('part-*.parquet')):
        t = pq.read_table(f, columns=['a', 'b', 'count', 'target_continues', 'target_angle_deg'])
        parts.append(t)
        have += t.num_rows
        if have >= limit:
            break
    if not parts:
        return {
            k: np.empty(0) for k in ('a', 'b', 'count', 'target_continues', 'target_angle_deg')
        }
    import pyarrow as pa

    t = pa.concat_tables(parts).slice(0, limit)
    return {name: t.column(name).to_numpy(zero_copy_only=False) for name in t.column_names}


def uncertainty_png(samples_dir: Path, summary: dict, out_png: Path) -> Path:
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    d = _read_some(samples_dir, SCATTER_MAX)
    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(15, 4.6))
    ks = sorted(int(k) for k in summary.get('p_count', {}))
    ps = [summary['p_count'][str(k)] for k in ks]
    ax1.bar(
        [str(k) for k in ks],
        [p['p'] for p in ps],
        color=[COLOURS.get(k, '#1f77b4') for k in ks],
        yerr=np.clip(
            [[p['p'] - p['low'] for p in ps], [p['high'] - p['p'] for p in ps]], 0.0, None
        ),
        capsize=4,
    )  # (a summary.json of an older version may have a bound a rounding off the wrong side)
    ax1.set_xlabel('number of equilibria')
    ax1.set_ylabel('probability (95 % Wilson interval)')
    nominal = summary.get('nominal', {})
    ax1.set_title(f'{summary.get("usable", 0):,} usable samples; nominal {nominal.get("count")}')
    ok = d['count'] >= 0
    for k in sorted(set(d['count'][ok].tolist())):
        sel = d['count'] == k
        ax2.scatter(
            d['a'][sel],
            d['b'][sel],
            s=2,
            alpha=0.4,
            color=COLOURS.get(int(k), '#1f77b4'),
            label=f'{int(k)} equilibria',
            rasterized=True,
        )
    if nominal.get('abc'):
        ax2.plot(*nominal['abc'][:2], 'k+', ms=14, mew=2, label='nominal')
    ax2.set_xlabel('a')
    ax2.set_ylabel('b')
    ax2.set_title(f'(a, b) of {int(ok.sum()):,} samples (principal axes)')
    ax2.legend(loc='best', fontsize=8, markerscale=4)
    ang = d['target_angle_deg'][d['target_continues'].astype(bool)]
    if ang.size:
        ax3.hist(ang, bins=80, color='#1f77b4')
        for name, v in summary.get('target_angle_deg', {}).items():
            if v is not None and np.isfinite(v):
                ax3.axvline(v, color='k', lw=0.8, ls='--')
                ax3.text(v, ax3.get_ylim()[1] * 0.95, name, rotation=90, va='top', fontsize=8)
        p = summary.get('p_target_stable', {})
        ax3.set_title(f'target continuation: P(stable) = {p.get("p", float("nan")):.4f}')
    else:
        ax3.set_title('no target continuation in these samples')
    ax3.set_xlabel('angle from the nominal target, deg')
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)
    return Path(out_png)
