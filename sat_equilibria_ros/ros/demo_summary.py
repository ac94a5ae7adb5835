# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
What a demo run (``demo.py``, ``demo_basilisk.py``) tells at its end.

The summary, the changes noted from the classifications, the lead time, and the shared close of the
graph (the advisor's log finished, the review report written).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
import time
from typing import Any

import rclpy


@dataclass
class DemoSummary:
    orbits: float
    events: list[str] = field(default_factory=list)
    final_angle_deg: float | None = None
    final_count: int | None = None
    mcap_files: list[Path] = field(default_factory=list)
    bag_dir: Path | None = None  # the rosbag2 bag directory holding mcap_files and metadata.yaml
    report: Path | None = None
    wall_s: float = 0.0
    plant: str = 'embedded'  # or "basilisk" (ros/demo_basilisk.py)
    # the Basilisk plant only: slews flown, the last passive hold (control off) and its largest
    # angle from the advised target, simulated seconds per wall second inside Basilisk
    basilisk_version: str | None = None
    slews: int = 0
    hold_orbits: float = 0.0
    hold_max_deg: float | None = None
    real_time_factor: float | None = None
    # the lead time (issue 21): the first forecast made at or after FORECAST_AT_ORBITS, in orbits
    forecast_made_at: float | None = None
    forecast_crossing: float | None = None  # when that forecast put the next region change
    forecast_low: float | None = None
    forecast_high: float | None = None
    crossing_at: float | None = None  # when the first region change happened

    @property
    def settled(self) -> bool:
        return self.final_angle_deg is not None and self.final_angle_deg < 1.0

    @property
    def held(self) -> bool:
        """Basilisk: control off for ≥ 3 orbits within 0.05° of the target (issue 19)."""
        return (
            self.hold_max_deg is not None
            and self.hold_max_deg < 0.05
            and self.hold_orbits >= 3.0
            and self.final_angle_deg is not None
            and self.final_angle_deg < 0.05
        )


#: The demo reports the forecast made at this point of the run (orbits), and how it came true.
FORECAST_AT_ORBITS = 1.5


def note_forecast(summary: DemoSummary, v: dict, orbit_no: float, period_s: float) -> None:
    """
    Note the first forecast of a region change and the first region change itself.

    The forecast counts if made at or after ``FORECAST_AT_ORBITS``; both are noted in orbits.
    """
    if summary.crossing_at is None and any(': equilibria ' in e for e in summary.events):
        summary.crossing_at = orbit_no
    t = v.get('time_to_region_change_s', '')
    if summary.forecast_made_at is None and orbit_no >= FORECAST_AT_ORBITS and t:
        summary.forecast_made_at = orbit_no
        summary.forecast_crossing = orbit_no + float(t) / period_s
        lo, hi = (
            v.get('time_to_region_change_low_s', ''),
            v.get('time_to_region_change_high_s', ''),
        )
        summary.forecast_low = orbit_no + float(lo) / period_s if lo else None
        summary.forecast_high = orbit_no + float(hi) / period_s if hi else None


LEVEL_NAMES = {0: 'OK', 1: 'WARN', 2: 'ERROR', 3: 'STALE'}


def note_changes(summary: DemoSummary, last: dict, v: dict, orbit_no: float) -> None:
    """Note in ``summary`` what a classification (key/values, level) changed since ``last``."""
    where = f't = {orbit_no:5.2f} orbits'
    level = v['level']
    if v.get('equilibria_count'):
        count, stable = int(v['equilibria_count']), int(v['stable_count'])
        if last['count'] is not None and count != last['count']:
            at = (
                f', a, b, c = {float(v["a"]):.3f}, {float(v["b"]):.3f}, {float(v["c"]):.3f}'
                if v.get('a')
                else ''
            )
            summary.events.append(
                f'{where}: equilibria {last["count"]} → {count} (region {v.get("region")}){at}'
            )
        if last['stable'] is not None and stable != last['stable']:
            summary.events.append(f'{where}: stable equilibria {last["stable"]} → {stable}')
        last.update(count=count, stable=stable)
    if last['level'] is not None and level != last['level']:
        summary.events.append(f'{where}: classification {last["level"]} → {level}: {v["message"]}')
    decision = v.get('decision', '')
    if not decision or decision != last.get(
        'decision'
    ):  # (an update repeats its decision's events)
        for e in filter(None, v.get('events', '').split(',')):
            summary.events.append(f'{where}: target event {e}')
    last['decision'] = decision
    last['level'] = level


def close_graph(summary: DemoSummary, advisor: Any, executor: Any, context: Any) -> None:
    """Finish the advisor's log (its files into ``summary``) and shut the graph down."""
    if advisor is not None:
        advisor.close()
        if advisor.recorder is not None:
            summary.mcap_files = list(advisor.recorder.files)
            summary.bag_dir = advisor.recorder.directory
    executor.shutdown()
    rclpy.try_shutdown(context=context)


def finish(summary: DemoSummary, out_dir: Path, report: bool, t_wall: float) -> DemoSummary:
    """Return the review report beside the bag (when asked for) and the wall time."""
    if report and summary.mcap_files:
        from ..review.report import write_report

        summary.report = write_report(summary.mcap_files, out_dir / 'report.png')
    summary.wall_s = time.perf_counter() - t_wall
    return summary
