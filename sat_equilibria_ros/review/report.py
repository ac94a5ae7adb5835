# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Offline review of an advisor log: a timeline picture (PNG) and a text summary.

Panels: disturbance torque (N·m, body axes); dimensionless a, b, c; equilibrium and stable
counts; the angle between the current attitude and the target, with the events (rejected
inputs, target events, region changes) marked.  Time in orbits when the log's parameters
give the orbital rate, else in seconds (the node clock: simulated time in the demo).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
import math
from pathlib import Path

from msg_adapters import quaternion_from_msg, target_from_msg
import numpy as np

from ..core.attitude import dcm_from_quaternion_xyzw, rotation_angle
from ..logs.bagdir import log_files


@dataclass
class Timeline:
    t_torque: list[float] = field(default_factory=list)
    torque: list[np.ndarray] = field(default_factory=list)
    t_class: list[float] = field(default_factory=list)
    abc: list[tuple[float, float, float]] = field(default_factory=list)
    count: list[int] = field(default_factory=list)
    stable: list[int] = field(default_factory=list)
    region: list[str] = field(default_factory=list)
    t_angle: list[float] = field(default_factory=list)
    angle_deg: list[float] = field(default_factory=list)
    events: list[tuple[float, str, str]] = field(default_factory=list)  # t, kind, text
    # the lead times the node forecast (issue 21): when given, and the time they pointed at
    t_forecast: list[float] = field(default_factory=list)
    region_change_at: list[float] = field(default_factory=list)  # t + time_to_region_change_s
    target_loss_at: list[float] = field(
        default_factory=list
    )  # t + time_to_target_loss_s (NaN: none)
    inputs: Counter = field(default_factory=Counter)
    time_unit: str = 's'
    scale: float = 1.0
    problems: object = None  # replay.ReadProblems of the read


def timeline(files: list[Path]) -> Timeline:
    from .reading import recorded_parameters
    from ..advisor.parameters import engine_config

    tl = Timeline()
    try:
        w0 = engine_config(recorded_parameters(files)).mean_motion
        tl.scale, tl.time_unit = w0 / (2 * math.pi), 'orbits'
    except Exception:
        pass
    t0 = None
    target = None
    last_region = None
    last_decision = ''
    from .reading import advisor_kind, INPUTS, OUTPUTS, read_logs, ReadProblems

    tl.problems = problems = ReadProblems()
    for m in read_logs(files, problems):
        t0 = m.log_time_ns if t0 is None else t0
        t = (m.log_time_ns - t0) / 1e9 * tl.scale
        leaf = advisor_kind(m, INPUTS + OUTPUTS, problems)
        if leaf is None:
            continue
        if leaf in ('disturbance_torque', 'inertia', 'attitude', 'rotor_momentum'):
            tl.inputs[leaf] += 1
        if leaf == 'disturbance_torque':
            tl.t_torque.append(t)
            tl.torque.append(np.array([m.msg.vector.x, m.msg.vector.y, m.msg.vector.z]))
        elif leaf == 'target_attitude':
            target = _target(m.msg)  # None after NO TARGET (withdrawn)
        elif leaf == 'attitude' and target is not None:
            current = _dcm(m.msg.quaternion)
            if current is not None:
                tl.t_angle.append(t)
                tl.angle_deg.append(math.degrees(float(rotation_angle(current, target))))
        elif leaf == 'classification':
            v = {kv.key: kv.value for kv in m.msg.values}
            if (
                not v.get('equilibria_count')
                or not v.get('stable_count')
                or v.get('status')
                in ('stale', 'solver_failed', 'incomplete', 'inactive', 'inputs_dropped')
            ):
                tl.events.append((t, 'rejected', m.msg.message))  # (no solve: no counts)
                continue
            count, stable = _count(v['equilibria_count']), _count(v['stable_count'])
            if (
                count is None or stable is None or stable > count
            ):  # not the advisor's: skipped, said
                problems.undecodable.append(
                    f'{m.topic} at log time {m.log_time_ns}: unusable classification'
                    f' (equilibria_count {_clip(v["equilibria_count"])},'
                    f' stable_count {_clip(v["stable_count"])}: not counts '
                    f'0–{MAX_COUNT})'
                )
                continue
            tl.t_class.append(t)
            a, b, c = (_finite_or_nan(v.get(k, '')) for k in 'abc')
            tl.abc.append((a, b, c))
            tl.count.append(count)
            tl.stable.append(stable)
            region = v.get('region', '')
            tl.region.append(region)
            if last_region is not None and region != last_region:
                tl.events.append((t, 'region', f'{last_region} → {region}'))
            last_region = region
            decision = v.get('decision', '')
            if (
                not decision or decision != last_decision
            ):  # (an update repeats its decision's events)
                for e in filter(None, v.get('events', '').split(',')):
                    tl.events.append((t, 'target', e))
            last_decision = decision
            rc, loss = (
                _finite_or_nan(v.get('time_to_region_change_s', '')),
                _finite_or_nan(v.get('time_to_target_loss_s', '')),
            )
            if not (math.isnan(rc) and math.isnan(loss)):
                tl.t_forecast.append(t)
                tl.region_change_at.append(t + rc * tl.scale)
                tl.target_loss_at.append(t + loss * tl.scale)
    return tl


def _dcm(quaternion) -> np.ndarray | None:
    try:
        return dcm_from_quaternion_xyzw(quaternion_from_msg(quaternion))
    except ValueError:
        return None


def _target(msg) -> np.ndarray | None:
    try:
        q = target_from_msg(msg)
    except ValueError:
        return None
    return None if q is None else dcm_from_quaternion_xyzw(q)


#: Most equilibria a classification can count: at most 24 isolated ones (core/solve/spectral.py),
#: 24 representatives of a continuum; a recorded count beyond is not the advisor's (a log may
#: hold anything: a 309-digit count overflowed the plot, and no report was made).
MAX_COUNT = 24


def _count(text: str) -> int | None:
    """
    Return a recorded count (0–``MAX_COUNT``), None for anything else.

    A long text is not parsed.
    """
    try:
        value = int(text) if len(text) <= 10 else -1
    except ValueError:
        return None
    return value if 0 <= value <= MAX_COUNT else None


def _clip(text: str) -> str:
    return repr(text) if len(text) <= 24 else f'{text[:20]!r}… ({len(text)} characters)'


def _finite_or_nan(text: str) -> float:
    """
    Parse a classification's a, b or c.

    NaN for empty, unparsable or non-finite text (a log may hold ±inf).
    """
    try:
        value = float(text)
    except ValueError:
        return math.nan
    return value if math.isfinite(value) else math.nan


def summary_text(tl: Timeline) -> str:
    unit = tl.time_unit
    duration = max([*tl.t_torque, *tl.t_class, *tl.t_angle, 0.0])
    lines = [
        f'log spans {duration:.3g} {unit}; inputs: '
        + (', '.join(f'{k} {n}' for k, n in sorted(tl.inputs.items())) or 'none')
    ]
    if tl.count:
        lines.append(
            f'equilibria {min(tl.count)}–{max(tl.count)},'
            f' stable {min(tl.stable)}–{max(tl.stable)}, '
            f'final region {tl.region[-1]}'
        )
    rejected = [e for e in tl.events if e[1] == 'rejected']
    lines.append(f'rejected inputs: {len(rejected)}')
    lines += [f'  {t:.3f} {unit}: {text}' for t, _, text in rejected[:10]]
    for kind, title in (('region', 'region changes'), ('target', 'target events')):
        ev = [e for e in tl.events if e[1] == kind]
        lines.append(f'{title}: {len(ev)}')
        lines += [f'  {t:.3f} {unit}: {text}' for t, _, text in ev[:20]]
    if tl.angle_deg:
        lines.append(
            f'attitude → target: final {tl.angle_deg[-1]:.3f}°, max {max(tl.angle_deg):.3f}°'
        )
    if tl.t_forecast:
        first = next((i for i, x in enumerate(tl.region_change_at) if not math.isnan(x)), None)
        loss = next((i for i, x in enumerate(tl.target_loss_at) if not math.isnan(x)), None)
        lines.append(
            f'forecasts: {len(tl.t_forecast)}'
            + (
                ''
                if first is None
                else f'; the first region change forecast at {tl.t_forecast[first]:.3f} '
                f'{unit} for {tl.region_change_at[first]:.3f} {unit}'
            )
            + (
                ''
                if loss is None
                else f'; the first target loss forecast at {tl.t_forecast[loss]:.3f} '
                f'{unit} for {tl.target_loss_at[loss]:.3f} {unit}'
            )
        )
    return '\n'.join(lines)


def write_report(files: list[Path], out: Path, tl: Timeline | None = None) -> Path:
    """
    PNG timeline at ``out`` and the summary beside it (``.txt``); returns ``out``.

    ``files``: MCAP files and/or bag directories; ``tl``: their ``timeline`` if already read.
    """
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    tl = timeline(log_files([Path(f) for f in files])) if tl is None else tl
    fig, axes = plt.subplots(4, 1, figsize=(11, 11), sharex=True, constrained_layout=True)
    ax = axes[0]
    if tl.torque:
        T = np.array(tl.torque)
        T[~np.isfinite(T)] = np.nan  # rejected inputs are logged too: no inf in the autoscale
        for k, name in enumerate('xyz'):
            ax.plot(tl.t_torque, T[:, k], label=f'T{name}')
    ax.set_ylabel('torque, N·m (body)')
    ax.legend(loc='upper left', fontsize=8)
    ax.set_title(
        'sat_equilibria_ros advisor log — ' + ', '.join(Path(f).name for f in files)[:120],
        fontsize=10,
    )
    ax = axes[1]
    if tl.abc:
        abc = np.array(tl.abc)
        for k, name in enumerate('abc'):
            ax.plot(tl.t_class, abc[:, k], label=name)
    ax.axhline(0.0, color='0.8', lw=0.8)
    ax.set_ylabel('a, b, c (seed 000 §2)')
    ax.legend(loc='upper left', fontsize=8)
    ax = axes[2]
    if tl.count:
        ax.step(tl.t_class, tl.count, where='post', label='equilibria')
        ax.step(tl.t_class, tl.stable, where='post', label='asymptotically stable')
    ax.set_yticks([0, 4, 8, 12, 16, 20, 24])
    ax.set_ylabel('count')
    ax.legend(loc='upper right', fontsize=8)
    ax = axes[3]
    if tl.angle_deg:
        ax.semilogy(
            tl.t_angle, np.maximum(tl.angle_deg, 1e-6), color='k', lw=1, label='attitude → target'
        )
    ax.set_ylabel('angle to target, deg')
    ax.set_xlabel(f'time, {tl.time_unit}')
    colors = {'rejected': 'red', 'region': 'tab:purple', 'target': 'tab:green'}
    for t, kind, text in tl.events:
        for a in axes:
            a.axvline(t, color=colors[kind], lw=0.8, alpha=0.5)
        axes[3].annotate(
            text[:40],
            (t, 1.0),
            xycoords=('data', 'axes fraction'),
            rotation=90,
            fontsize=7,
            va='top',
            ha='right',
            color=colors[kind],
        )
    fig.savefig(out, dpi=110)
    plt.close(fig)
    Path(out).with_suffix('.txt').write_text(summary_text(tl) + '\n')
    return Path(out)
