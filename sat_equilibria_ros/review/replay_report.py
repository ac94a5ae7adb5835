# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
What a replay found (``ReplayReport``), and the comparison that finds it (``compare``).

The replayed decision stream against the recorded one, decision by decision, in order: every
target and NO TARGET (stamp, presence, attitude), every classification (level, counts, region,
target, status); each divergence with its log time and cause.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
from pathlib import Path

import numpy as np

from ..advisor.events import Decision
from ..core.attitude import rotation_angle
from ..logs.reading import ReadProblems

#: Targets closer than this are "the same" in the comparison.
SAME_TARGET_RAD = 1e-9
#: The classification's keys compared (timing and Monte Carlo sample counts are not decisions).
COMPARED_KEYS = (
    'equilibria_count',
    'stable_count',
    'undecided_count',
    'region',
    'target_index',
    'status',
    'stamp_ns',
    'dropped_inputs',
    'stale_inputs',
)


@dataclass
class ReplayReport:
    inputs: int = 0
    rejected: int = 0
    solves: int = 0
    solve_failures: int = 0
    recorded_outputs: int = 0  # recorded decisions (every target_attitude: targets and NO TARGETs)
    compared: int = 0
    changed_counts: list[tuple[int, int, int]] = field(
        default_factory=list
    )  # stamp, recorded, new
    changed_targets: list[tuple[int, float]] = field(
        default_factory=list
    )  # stamp, angle rad (inf: presence)
    unmatched: int = 0
    classifications: int = 0  # recorded classifications compared
    differences: list[tuple[int, str]] = field(
        default_factory=list
    )  # (log time ns, what differs), in order
    recorded_rejected: int | None = None  # the last recorded health status's rejected_total
    recorded_shed: int = 0  # the last recorded health status's shed_total
    out_files: list[Path] = field(default_factory=list)
    problems: ReadProblems = field(default_factory=ReadProblems)

    def text(self) -> str:
        lines = [
            f'inputs {self.inputs} ({self.rejected} rejected), offline solves {self.solves} '
            f'({self.solve_failures} failed), '
            f'recorded outputs {self.recorded_outputs}, compared {self.compared},'
            f' unmatched {self.unmatched}',
            f'changed equilibrium counts: {len(self.changed_counts)}',
            *[
                f'  stamp {s / 1e9:.3f} s: {old} → {new}'
                for s, old, new in self.changed_counts[:20]
            ],
            f'changed targets: {len(self.changed_targets)}',
            *[
                f'  stamp {s / 1e9:.3f} s: '
                + (
                    'target appeared/disappeared'
                    if math.isinf(a)
                    else f'moved {math.degrees(a):.6f}°'
                )
                for s, a in self.changed_targets[:20]
            ],
            f'classifications compared {self.classifications}; rejections recorded '
            f'{"—" if self.recorded_rejected is None else self.recorded_rejected},'
            f' replayed {self.rejected}',
            f'differences: {len(self.differences)}',
        ]
        if self.recorded_shed:
            lines.insert(
                1,
                f'inputs shed by the node (it fell behind): {self.recorded_shed}',
            )
        if self.differences:
            t, what = self.differences[0]
            lines.append(f'first divergence at log time {t / 1e9:.6f} s: {what}')
        if self.out_files:
            lines.append(
                f'outputs written to the bag {self.out_files[0].parent} '
                f'({", ".join(f.name for f in self.out_files)})'
            )
        return '\n'.join(lines)


def compare(
    report: ReplayReport,
    recorded_targets: list[tuple[int, int, np.ndarray | None]],
    new_decisions: list[Decision],
    recorded_classes: list[tuple[int, dict[str, str], int]],
    new_classes: list[tuple[dict[str, str], int]],
) -> None:
    """
    Fill ``report``'s comparison of the recorded and the replayed decisions, in order.

    ``recorded_targets``: (log time, stamp, target DCM or None) of each recorded decision;
    ``recorded_classes``: (log time, key/values, level) of each recorded classification;
    ``new_classes``: (key/values, level) of each replayed one.  The differences end sorted by
    log time.
    """
    report.recorded_outputs = len(recorded_targets)
    report.compared = min(len(recorded_targets), len(new_decisions))
    report.unmatched = abs(len(recorded_targets) - len(new_decisions))
    for (log_ns, stamp, old), new in zip(recorded_targets, new_decisions):
        new_t = (
            new.advice.dcm[new.advice.target_index]
            if new.has_target and new.advice is not None
            else None
        )
        if new.stamp_ns != stamp:
            _differ(
                report,
                log_ns,
                f'decision #{new.seq}: stamp recorded {stamp / 1e9:.9f} s, replayed '
                f'{new.stamp_ns / 1e9:.9f} s',
            )
        if (old is None) != (new_t is None):
            report.changed_targets.append((stamp, math.inf))
            _differ(
                report,
                log_ns,
                f'decision #{new.seq}: recorded {"NO TARGET" if old is None else "a target"}, '
                f'replayed {"NO TARGET" if new_t is None else "a target"}'
                f' ({new.message[:120]})',
            )
        elif (
            old is not None
            and new_t is not None
            and float(rotation_angle(old, new_t)) > SAME_TARGET_RAD
        ):
            angle = float(rotation_angle(old, new_t))
            report.changed_targets.append((stamp, angle))
            _differ(
                report, log_ns, f'decision #{new.seq}: target moved {math.degrees(angle):.6f}°'
            )
    for (log_ns, old_v, old_level), (new_v, new_level) in zip(recorded_classes, new_classes):
        report.classifications += 1
        old_count, new_count = (
            old_v.get('equilibria_count', ''),
            new_v.get('equilibria_count', ''),
        )
        if old_count != new_count and old_count.isdigit() and new_count.isdigit():
            report.changed_counts.append(
                (int(old_v.get('stamp_ns', '0') or 0), int(old_count), int(new_count))
            )
        diff = [k for k in COMPARED_KEYS if old_v.get(k, '') != new_v.get(k, '')]
        if old_level != new_level:
            diff.insert(0, 'level')
        if diff:
            _differ(
                report,
                log_ns,
                'classification differs in '
                + ', '.join(
                    f'{k} ({old_v.get(k, old_level)!s:.40} → {new_v.get(k, new_level)!s:.40})'
                    for k in diff
                ),
            )
    if len(recorded_classes) != len(new_classes):
        _differ(
            report,
            recorded_classes[-1][0] if recorded_classes else 0,
            f'{len(recorded_classes)} classifications recorded, {len(new_classes)} replayed',
        )
    if report.unmatched:
        _differ(
            report,
            recorded_targets[-1][0] if recorded_targets else 0,
            f'{len(recorded_targets)} decisions recorded, {len(new_decisions)} replayed',
        )
    report.differences.sort(key=lambda d: d[0])


def _differ(report: ReplayReport, log_ns: int, what: str) -> None:
    report.differences.append((log_ns, what))
