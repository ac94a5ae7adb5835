# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
A decision's follow-ups: the slower parts after it, as ``ClassificationUpdate`` s of it.

Each ``Continue`` of the loop runs the next stage (``advance``): the boundary distance and the
margins (``complete``), the lead time of the target (``forecast``, when enabled), then the Monte
Carlo confidence step by step (``confidence``, when asked for).  None delays or contradicts the
decision; a newer decision makes an unfinished follow-up moot (the loop drops it).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import math
from typing import TYPE_CHECKING

import numpy as np

from .engine import Advice, ConfidenceJob
from .events import ClassificationUpdate, Continue, Output
from .lead_time import with_forecast
from ..core.attitude import rotation_angle

if TYPE_CHECKING:
    from .loop import AdvisorLoop

#: The markers are rebuilt when an equilibrium turned by more than this (rad) — at most every
#: MARKER_PERIOD_NS —, or at once when the verdicts or the target changed.
MARKER_STILL_RAD = 1e-3
MARKER_PERIOD_NS = 1_000_000_000


@dataclass
class FollowUp:
    """A decision's follow-up: its stage (``complete``, ``forecast``, ``confidence``)."""

    seq: int
    stamp_ns: int
    advice: Advice
    stage: str = 'complete'  # then "forecast" (if enabled), "confidence" (if asked for)
    job: ConfidenceJob | None = None


def advance(loop: AdvisorLoop, ev: Continue) -> list[Output]:
    """Run the next stage of ``loop``'s follow-up (``ev.steps`` confidence steps at most)."""
    f = loop._follow
    if f is None:
        return []
    if f.stage == 'complete':
        return _complete(loop, f, ev.now_ns)
    if f.stage == 'forecast':
        return _forecast(loop, f)
    assert f.job is not None
    steps = math.inf if ev.steps is None else ev.steps
    n = 0
    while n < steps:
        n += 1
        advice = f.job.step()
        if advice is not None:
            loop._follow = None
            loop.last_advice = advice
            return [_update(f, advice, markers=False)]
    return []


def _forecast(loop: AdvisorLoop, f: FollowUp) -> list[Output]:
    """Return the lead time of the decision's target (``lead_time``), then the confidence."""
    fc = loop.lead.forecast_for(f.advice)
    advice = f.advice if fc is None else with_forecast(f.advice, fc, loop.lead.config.warn_s)
    loop.last_advice = advice
    _next_stage(loop, f, advice)
    if fc is None:
        return advance(loop, Continue(0, steps=1)) if loop._follow is not None else []
    label = fc.label()  # the target's marker says the lead time: redrawn when that text changes
    redraw = markers_changed(loop, advice) or label != loop._label_shown
    loop._label_shown = label
    return [_update(f, advice, markers=redraw)]


def _next_stage(loop: AdvisorLoop, f: FollowUp, advice: Advice) -> None:
    """After margins: the forecast; after the forecast: the confidence (if asked for)."""
    if f.stage == 'complete' and loop.lead.config.enabled:
        loop._follow = replace(f, advice=advice, stage='forecast')
        return
    job = loop.engine.confidence_job(advice, loop._reuse_confidence)
    if isinstance(job, ConfidenceJob):
        loop._follow = replace(f, advice=advice, stage='confidence', job=job)
    else:
        loop._follow = None
        loop.last_advice = job


def _complete(loop: AdvisorLoop, f: FollowUp, now_ns: int) -> list[Output]:
    age = None if loop._last_margin_ns is None else now_ns - loop._last_margin_ns
    reuse = age is not None and 0 <= age < float(loop.params['margin_period_s']) * 1e9
    try:
        advice = loop.engine.complete(f.advice, reuse_margin=reuse, confidence=False)
    except Exception:
        advice = loop.engine.complete(f.advice, margin=False)
    if advice.margin is not None and not reuse:
        loop._last_margin_ns = now_ns
    loop.last_advice = advice
    loop._reuse_confidence = reuse
    _next_stage(loop, f, advice)
    if (
        loop._follow is None and loop.last_advice is not advice
    ):  # the confidence memo applied at once
        advice = loop.last_advice
    return [_update(f, advice, markers=markers_changed(loop, advice, now_ns))]


def _update(f: FollowUp, advice: Advice, markers: bool) -> ClassificationUpdate:
    values = {**advice.values(), 'stamp_ns': str(int(f.stamp_ns)), 'decision': str(f.seq)}
    return ClassificationUpdate(
        f.seq, f.stamp_ns, advice, advice.level, advice.message, values, markers
    )


def markers_changed(loop: AdvisorLoop, advice: Advice, now_ns: int | None = None) -> bool:
    """
    Whether the 3D picture of ``advice`` is to be drawn again.

    Other verdicts or target at once; equilibria that turned by more than ``MARKER_STILL_RAD``
    at most every ``MARKER_PERIOD_NS`` of the clock (a picture for people: ~100 markers each
    time).
    """
    key = (tuple(advice.stability.verdicts), advice.target_index)
    last = loop._markers_shown
    if last is not None and last[0] == key and len(last[1]) == len(advice.dcm):
        if (
            len(advice.dcm) == 0
            or float(np.max(rotation_angle(last[1], advice.dcm))) < MARKER_STILL_RAD
        ):
            return False
        shown = loop._markers_ns
        if now_ns is not None and shown is not None and 0 <= now_ns - shown < MARKER_PERIOD_NS:
            return False
    loop._markers_shown = (key, np.array(advice.dcm, copy=True))
    loop._markers_ns = now_ns
    return True


__all__ = ['FollowUp', 'MARKER_PERIOD_NS', 'MARKER_STILL_RAD', 'advance', 'markers_changed']
