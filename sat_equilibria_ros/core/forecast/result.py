# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``Forecast``: the lead times of issue 21 and their two written forms.

Times are seconds from "now" (the trend's reference: the newest torque sample used).
**None** means *none within the horizon* (nothing is crossed before ``horizon_s``, or there is
no target to lose: then ``target_index`` is None too); a *high* bound of None means the
interval reaches beyond the horizon.  No field is ever ∞ or NaN.  In ``values()`` (the node's
classification key/values) None is the empty string and numbers are ``%.6g``; in
``as_dict()`` (JSON) None is null.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..trend import TrendEstimate

#: the causes of a target loss
FOLD, STABILITY = 'fold', 'stability'


@dataclass(frozen=True, eq=False)
class Forecast:
    """
    Lead times along τ(t) = τ0 + τ̇ t (module docstring for None).

    ``cause``: 'fold' (the target's continuation vanishes: its root merges with a neighbour),
    'stability' (it continues but is no longer asymptotically stable; UNDECIDED counts), or
    None (no loss within the horizon).  ``region_now`` / ``region_after``: ``R24`` … ``R0``,
    ``fold`` on a boundary, before and just after the first region change (None: no change).
    ``complete`` False: the time budget ran out — a time is then the early end of its
    bracket and its bounds include the bracket; or a crossing after the budget was not
    searched for (the missing time reads None).  ``confidence``: of the [low, high] intervals.
    """

    horizon_s: float
    time_to_target_loss_s: float | None
    time_to_target_loss_low_s: float | None
    time_to_target_loss_high_s: float | None
    cause: str | None
    time_to_region_change_s: float | None
    time_to_region_change_low_s: float | None
    time_to_region_change_high_s: float | None
    region_now: str
    region_after: str | None
    target_index: int | None = None
    confidence: float = 0.95
    complete: bool = True
    elapsed_s: float = 0.0
    trend: TrendEstimate | None = field(default=None, repr=False)

    def values(self) -> dict[str, str]:
        """
        Return the node's classification key/values.

        Times in keys ending in ``_s`` ('' = none within the horizon), ``forecast_cause`` ('fold',
        'stability' or ''), the regions, ``forecast_complete`` ('true'/'false').
        """

        def num(v: float | None) -> str:
            return '' if v is None else f'{v:.6g}'

        return {
            'time_to_target_loss_s': num(self.time_to_target_loss_s),
            'time_to_target_loss_low_s': num(self.time_to_target_loss_low_s),
            'time_to_target_loss_high_s': num(self.time_to_target_loss_high_s),
            'forecast_cause': self.cause or '',
            'time_to_region_change_s': num(self.time_to_region_change_s),
            'time_to_region_change_low_s': num(self.time_to_region_change_low_s),
            'time_to_region_change_high_s': num(self.time_to_region_change_high_s),
            'forecast_region_now': self.region_now,
            'forecast_region_after': self.region_after or '',
            'forecast_horizon_s': num(self.horizon_s),
            'forecast_complete': 'true' if self.complete else 'false',
        }

    def label(self) -> str:
        """
        Return a short text for the target's marker.

        It is '' when nothing is forecast within the horizon.
        """
        if self.time_to_target_loss_s is not None:
            return f'lost in {duration_text(self.time_to_target_loss_s)} ({self.cause})'
        if self.time_to_region_change_s is not None:
            return f'region change in {duration_text(self.time_to_region_change_s)}'
        return ''

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready (None → null), with the trend used when known."""
        out: dict[str, Any] = {
            'time_to_target_loss_s': self.time_to_target_loss_s,
            'time_to_target_loss_low_s': self.time_to_target_loss_low_s,
            'time_to_target_loss_high_s': self.time_to_target_loss_high_s,
            'cause': self.cause,
            'target_index': self.target_index,
            'time_to_region_change_s': self.time_to_region_change_s,
            'time_to_region_change_low_s': self.time_to_region_change_low_s,
            'time_to_region_change_high_s': self.time_to_region_change_high_s,
            'region_now': self.region_now,
            'region_after': self.region_after,
            'horizon_s': self.horizon_s,
            'confidence': self.confidence,
            'complete': self.complete,
            'elapsed_s': self.elapsed_s,
        }
        if self.trend is not None:
            tr = self.trend
            sd = np.sqrt(np.maximum(np.diag(tr.covariance), 0.0))
            out['trend'] = {
                't_ref_s': tr.t_ref_s,
                'torque_nm': tr.value.tolist(),
                'torque_sigma_nm': sd[:3].tolist(),
                'rate_nm_s': tr.rate.tolist(),
                'rate_sigma_nm_s': sd[3:].tolist(),
                'samples': tr.n_samples,
                'span_s': tr.span_s,
            }
        return out


__all__ = ['FOLD', 'STABILITY', 'Forecast']


def duration_text(seconds: float | None) -> str:
    """
    Format a lead time for people: s below 2 min, min below 2 h, else h.

    None gives 'beyond the horizon'.
    """
    if seconds is None:
        return 'beyond the horizon'
    if seconds < 120:
        return f'{seconds:.0f} s'
    return f'{seconds / 60:.1f} min' if seconds < 7200 else f'{seconds / 3600:.1f} h'
