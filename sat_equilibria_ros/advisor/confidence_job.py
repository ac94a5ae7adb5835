# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The confidence of one advice as a job the loop steps (``ConfidenceJob``), and its effect.

``with_confidence``: the advice carrying its Monte Carlo confidence (``advisor.confidence``),
WARN when the target is likely to lose its stability under the inputs' uncertainty.
"""

from __future__ import annotations

from collections.abc import Callable, Generator
from dataclasses import replace

import numpy as np

from .advice import Advice, Level
from .confidence import Confidence, ConfidenceConfig
from ..core.attitude import rotation_angle


class ConfidenceJob:
    """
    The confidence of one advice, computed a step at a time.

    ``step``: None while it runs, then the advice with it.  A step that fails ends the job with
    the advice unchanged: the confidence is advisory, the classification is never lost for it.
    """

    def __init__(
        self,
        advice: Advice,
        conf: ConfidenceConfig,
        steps: Generator[None, None, Confidence],
        remember: Callable[[Confidence], None],
    ) -> None:
        self.advice, self.conf, self._steps, self._remember = advice, conf, steps, remember

    def step(self) -> Advice | None:
        try:
            next(self._steps)
            return None
        except StopIteration as done:
            self._remember(done.value)
            return with_confidence(self.advice, done.value, self.conf)
        except (ArithmeticError, ValueError, np.linalg.LinAlgError):
            return self.advice


def with_confidence(advice: Advice, confidence: Confidence, conf: ConfidenceConfig) -> Advice:
    """
    Return the advice carrying ``confidence``.

    WARN (if it was OK) when p_target_stable is below ``conf.warn_below``.
    """
    level, message = advice.level, advice.message
    if (
        confidence.p_target_stable is not None
        and confidence.p_target_stable[0] < conf.warn_below
        and level is Level.OK
    ):
        p, lo, hi = confidence.p_target_stable
        level = Level.WARN
        message += (
            f'; P(target stays asymptotically stable) = {p:.3f} [{lo:.3f}, {hi:.3f}] < '
            f'{conf.warn_below:g} under the input uncertainty'
        )
    return replace(advice, level=level, message=message, confidence=confidence)


def same_target(a: np.ndarray | None, b: np.ndarray | None) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return float(rotation_angle(a, b)) < 1e-2


__all__ = ['ConfidenceJob', 'same_target', 'with_confidence']
