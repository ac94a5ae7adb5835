# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
What the advisory computation returns (``engine.AdvisorEngine``).

``Advice``: everything the node publishes for one set of inputs; its ``Level``; the
``EngineConfig`` it was computed with.

Units: inertia kg·m² and torque N·m in body axes, mean motion rad/s, damping N·m·s; quaternions
Hamilton x y z w of v_orbital = R · v_body.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import enum
from functools import cached_property
import math

import numpy as np

from .confidence import Confidence, ConfidenceConfig, EMPTY_VALUES
from .lead_time import EMPTY_FORECAST_VALUES, ForecastConfig
from ..core.attitude import quaternions_xyzw
from ..core.environment import TidalEnvironment
from ..core.forecast import Forecast
from ..core.margins import Margin
from ..core.solve import EquilibriumSolution
from ..core.stability import StabilityBatch

#: How far (dimensionless) ``complete`` looks for the nearest fold.
BOUNDARY_SEARCH = 0.25
#: Dimensionless distance to a fold below which the classification is WARN.
NEAR_BOUNDARY = 0.02


class Level(enum.IntEnum):
    """diagnostic_msgs/DiagnosticStatus levels."""

    OK = 0
    WARN = 1
    ERROR = 2
    STALE = 3


@dataclass(frozen=True)
class EngineConfig:
    mean_motion: float
    damping: float = 0.0
    hysteresis_deg: float = 2.0
    near_boundary: float = NEAR_BOUNDARY
    #: None: a circular orbit of ``mean_motion`` (the core solver, unless a rotor momentum is
    #: given); else a ``TidalEnvironment`` (libration point; gyrostat solver, seed 001)
    environment: TidalEnvironment | None = None
    #: the inputs' uncertainty, for p_region / p_target_stable / margin_sigma (None: not asked)
    confidence: ConfidenceConfig | None = None
    #: the lead time before the target vanishes (``lead_time``; None: no forecast)
    forecast: ForecastConfig | None = None


@dataclass(frozen=True, eq=False)
class Advice:
    """Everything the node publishes for one set of inputs."""

    # DimensionalSolution, or GyrostatSolution with a rotor or an environment
    solution: EquilibriumSolution
    dcm: np.ndarray  # (n, 3, 3) the isolated equilibria advised on (body frame), n = count
    stability: StabilityBatch
    target_index: int | None
    target_angle_deg: float | None  # current attitude → target (None without an attitude)
    level: Level
    message: str
    region: str
    boundary_distance: float
    solve_time_us: float
    events: tuple[str, ...] = field(default=())
    margin: Margin | None = None  # of the target; see AdvisorEngine.complete
    config: EngineConfig | None = None  # the configuration it was computed with
    confidence: Confidence | None = (
        None  # under the inputs' uncertainty; see AdvisorEngine.complete
    )
    forecast: Forecast | None = None  # the lead time (advisor/lead_time.py), after the target

    @cached_property
    def quaternions_xyzw(self) -> np.ndarray:
        """Hamilton x y z w of each advised equilibrium: v_orbital = R · v_body."""
        return quaternions_xyzw(self.dcm)

    @property
    def target_quaternion_xyzw(self) -> np.ndarray | None:
        return None if self.target_index is None else self.quaternions_xyzw[self.target_index]

    @property
    def stable_count(self) -> int:
        return int(self.stability.stable_mask.sum())

    @property
    def undecided_count(self) -> int:
        """Equilibria whose verdict rounding could decide (``core.verdicts``): never targets."""
        return int(self.stability.undecided_mask.sum())

    def values(self) -> dict[str, str]:
        """Return the classification's key/value strings (as DiagnosticStatus carries them)."""
        abc = getattr(self.solution, 'abc', None) or (math.nan, math.nan, math.nan)
        return {
            'equilibria_count': str(self.solution.count),
            'stable_count': str(self.stable_count),
            'undecided_count': str(self.undecided_count),
            'region': self.region,
            'a': f'{abc[0]:.9g}',
            'b': f'{abc[1]:.9g}',
            'c': f'{abc[2]:.9g}',
            'target_index': '' if self.target_index is None else str(self.target_index),
            'target_angle_deg': ''
            if self.target_angle_deg is None
            else f'{self.target_angle_deg:.6f}',
            'solve_time_us': f'{self.solve_time_us:.1f}',
            'degenerate': str(bool(self.solution.equilibria.degenerate.any())).lower(),
            'boundary_distance': f'{self.boundary_distance:.6g}',
            'status': self.solution.status.value,
            'events': ','.join(self.events),
            **self._margin_values(),
            **(self.confidence.values() if self.confidence is not None else EMPTY_VALUES),
            **(self.forecast.values() if self.forecast is not None else EMPTY_FORECAST_VALUES),
        }

    def _margin_values(self) -> dict[str, str]:
        if self.margin is None:
            return {
                'margin_nm': '',
                'margin_fold_nm': '',
                'margin_fold_abc': '',
                'margin_stability_nm': '',
            }
        m = self.margin.as_dict()
        fmt = {k: '' if v is None else f'{v:.6g}' for k, v in m.items()}
        return {
            'margin_nm': fmt['margin_nm'],
            'margin_fold_nm': fmt['fold_nm'],
            'margin_fold_abc': fmt['fold_abc'],
            'margin_stability_nm': fmt['stability_nm'],
        }


__all__ = ['BOUNDARY_SEARCH', 'NEAR_BOUNDARY', 'Advice', 'EngineConfig', 'Level']
