# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Choose a stable target equilibrium and keep it across updates (pure, no ROS).

DCMs follow ``sat_equilibria_ros.attitude``: rows = orbital X, Y, Z in body axes.  Angles
between attitudes are ``attitude.rotation_angle``.

``TargetTracker.update`` rules, in order:

1. The previous target is matched by continuity: the new equilibrium nearest to it (any
   stability), if within ``match_angle_rad``; list order is never used.  No match →
   event ``target_vanished``.  A match that is not stable → ``target_lost_stability``.
2. A matched, stable target is kept unless a current attitude is given and another stable
   equilibrium is closer to it by more than ``hysteresis_rad`` → ``switched``.
3. Otherwise (start, vanished, lost stability, after having none) the target is the stable
   equilibrium nearest to the current attitude, or, without one, to the previous target
   (to the identity at start); a change from a previous target reports ``switched``, a
   first target ``acquired``.
4. No stable equilibrium at all → no target (never an unstable one) and, on every such
   update, ``no_stable_equilibrium``.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np
from numpy.typing import ArrayLike

from ..core.attitude import rotation_angle

TARGET_VANISHED = 'target_vanished'
TARGET_LOST_STABILITY = 'target_lost_stability'
SWITCHED = 'switched'
ACQUIRED = 'acquired'
NO_STABLE_EQUILIBRIUM = 'no_stable_equilibrium'


def _stack(dcm: ArrayLike) -> np.ndarray:
    return np.asarray(dcm, dtype=float).reshape(-1, 3, 3)


def nearest_stable(
    equilibria_dcm: ArrayLike, stable_mask: ArrayLike, current_dcm: ArrayLike
) -> tuple[int | None, float]:
    """
    Return the stable equilibrium nearest ``current_dcm``.

    Returns (index, angle in rad); (None, inf) if none.
    """
    R = _stack(equilibria_dcm)
    mask = np.asarray(stable_mask, dtype=bool).reshape(-1)
    if mask.shape[0] != R.shape[0]:
        raise ValueError(f'{R.shape[0]} equilibria but {mask.shape[0]} stability flags')
    if not mask.any():
        return None, math.inf
    angles = np.where(mask, rotation_angle(R, np.asarray(current_dcm, dtype=float)), np.inf)
    i = int(np.argmin(angles))
    return i, float(angles[i])


@dataclass(frozen=True)
class TargetUpdate:
    """
    Outcome of one update.

    ``index`` into the new list (None: no target), its DCM, the angle from the current attitude
    (nan without one) and the events, in order.
    """

    index: int | None
    dcm: np.ndarray | None
    angle_rad: float
    events: tuple[str, ...]


class TargetTracker:
    """Stateful target selection with hysteresis over a stream of equilibrium sets."""

    def __init__(
        self,
        hysteresis_rad: float = math.radians(5.0),
        match_angle_rad: float = math.radians(10.0),
    ):
        if not (hysteresis_rad >= 0.0 and match_angle_rad > 0.0):
            raise ValueError('hysteresis must be ≥ 0 and the matching angle > 0')
        self.hysteresis_rad = float(hysteresis_rad)
        self.match_angle_rad = float(match_angle_rad)
        self._target: np.ndarray | None = None

    @property
    def target_dcm(self) -> np.ndarray | None:
        return None if self._target is None else self._target.copy()

    def reset(self) -> None:
        self._target = None

    def update(
        self,
        equilibria_dcm: ArrayLike,
        stable_mask: ArrayLike,
        current_dcm: ArrayLike | None = None,
    ) -> TargetUpdate:
        R = _stack(equilibria_dcm)
        mask = np.asarray(stable_mask, dtype=bool).reshape(-1)
        if mask.shape[0] != R.shape[0]:
            raise ValueError(f'{R.shape[0]} equilibria but {mask.shape[0]} stability flags')
        current = None if current_dcm is None else np.asarray(current_dcm, dtype=float)
        previous = self._target
        events: list[str] = []

        keep = None
        if previous is not None:
            if len(R):
                dist = rotation_angle(R, previous)
                j = int(np.argmin(dist))
                if dist[j] <= self.match_angle_rad:
                    if mask[j]:
                        keep = j
                    else:
                        events.append(TARGET_LOST_STABILITY)
                else:
                    events.append(TARGET_VANISHED)
            else:
                events.append(TARGET_VANISHED)

        if not mask.any():
            self._target = None
            events.append(NO_STABLE_EQUILIBRIUM)
            return TargetUpdate(None, None, math.nan, tuple(events))

        reference = (
            current if current is not None else (previous if previous is not None else np.eye(3))
        )
        best, best_angle = nearest_stable(R, mask, reference)
        assert best is not None  # (mask.any())
        if keep is not None:
            chosen = keep
            if current is not None and best != keep:
                keep_angle = float(rotation_angle(R[keep], current))
                if best_angle + self.hysteresis_rad < keep_angle:
                    chosen = best
                    events.append(SWITCHED)
        else:
            chosen = best
            events.append(SWITCHED if previous is not None else ACQUIRED)

        self._target = R[chosen].copy()
        angle = math.nan if current is None else float(rotation_angle(R[chosen], current))
        return TargetUpdate(int(chosen), R[chosen].copy(), angle, tuple(events))


__all__ = [
    'ACQUIRED',
    'NO_STABLE_EQUILIBRIUM',
    'SWITCHED',
    'TARGET_LOST_STABILITY',
    'TARGET_VANISHED',
    'TargetTracker',
    'TargetUpdate',
    'nearest_stable',
]
