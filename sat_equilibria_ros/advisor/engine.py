# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The advisory computation, free of ROS: inputs → equilibria, stability, target, verdict.

The node and the offline replay both call ``AdvisorEngine.advise`` (through
``state.AdvisorState``), so a recorded log re-solved with the current code gives what the
node would publish now.  What it returns (``Advice``, ``Level``, ``EngineConfig``) is
``advisor.advice``'s, re-exported here.
Units: inertia kg·m² and torque N·m in body axes, mean motion rad/s, damping N·m·s.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import math
import time

import numpy as np

from .advice import Advice, BOUNDARY_SEARCH, EngineConfig, Level
from .confidence import applicable, Confidence, confidence_steps
from .confidence_job import ConfidenceJob, same_target, with_confidence
from .tracking import nearest_stable, TargetTracker
from .verdict import verdict
from ..core.attitude import rotation_angle
from ..core.environment import TidalEnvironment
from ..core.margins import equilibrium_margin, Margin
from ..core.model import Spacecraft
from ..core.regions import boundary_distance, region_label
from ..core.solve import DimensionalSolution, EquilibriumSolution, solve_dimensional, Status
from ..core.stability import assess_batch, StabilityBatch
from ..errors import SolverError


@dataclass(frozen=True, eq=False)
class _Solved:
    """The last solve, reused for an attitude-only update (same inputs, same configuration)."""

    key: tuple[bytes, bytes, bytes | None]
    config: EngineConfig
    solution: EquilibriumSolution
    dcm: np.ndarray
    stability: StabilityBatch


@dataclass(frozen=True, eq=False)
class _Boundary:
    """The last boundary search: where, what it found, with which configuration."""

    abc: np.ndarray
    distance: float
    config: EngineConfig


@dataclass(frozen=True, eq=False)
class _ConfidenceMemo:
    """The last confidence and what it depends on."""

    inertia: bytes
    config: EngineConfig
    target_dcm: np.ndarray | None
    torque: np.ndarray
    confidence: Confidence


@dataclass(frozen=True, eq=False)
class _MarginMemo:
    """The last target margin and what it depends on."""

    inertia: bytes
    config: EngineConfig
    target_dcm: np.ndarray
    torque: np.ndarray
    margin: Margin


class AdvisorEngine:
    """
    Inputs → advice, stateful only through the target tracker and three memos.

    The tracker keeps the hysteresis and continuity; the three memos (the last solve, boundary
    search and margin) never change an answer.
    """

    def __init__(self, config: EngineConfig) -> None:
        self.config = config
        self.tracker = TargetTracker(hysteresis_rad=math.radians(config.hysteresis_deg))
        self._solved: _Solved | None = None
        self._boundary: _Boundary | None = None
        self._margin: _MarginMemo | None = None
        self._confidence: _ConfidenceMemo | None = None
        self._env_cache: tuple[EngineConfig, TidalEnvironment] | None = None

    def reconfigure(self, config: EngineConfig) -> None:
        self.config = config
        self.tracker.hysteresis_rad = math.radians(config.hysteresis_deg)

    @staticmethod
    def spacecraft(inertia: np.ndarray) -> Spacecraft:
        """Validate an inertia tensor (raises ``InvalidInertia``, a ValueError, with a reason)."""
        return Spacecraft(inertia)

    def _environment(self) -> TidalEnvironment:
        """
        Return the gyrostat's environment.

        The configured one, or the circular orbit of the mean motion (built once per
        configuration).
        """
        cfg = self.config
        if cfg.environment is not None:
            return cfg.environment
        cached = self._env_cache
        if cached is None or cached[0] is not cfg:
            cached = (cfg, TidalEnvironment.circular(cfg.mean_motion))
            self._env_cache = cached
        return cached[1]

    def _gyrostat_mode(self, rotor_momentum: np.ndarray | None) -> bool:
        return self.config.environment is not None or (
            rotor_momentum is not None and bool(np.any(rotor_momentum))
        )

    def check_inputs(
        self, spacecraft: Spacecraft, torque: np.ndarray, rotor_momentum: np.ndarray | None = None
    ) -> None:
        """
        Raise ``InputError`` unless these inputs give finite derived quantities.

        The quantities are the dimensionless torque, or the gyrostat's reduced κ and τ: cheap,
        no solve — what the input gate checks before an input may replace the one in force.
        """
        if self._gyrostat_mode(rotor_momentum):
            from ..core.gyrostat import reduced_parameters

            env = self._environment()
            reduced_parameters(
                spacecraft, np.zeros(3) if rotor_momentum is None else rotor_momentum, env, torque
            )
        elif not spacecraft.equal_moments():
            spacecraft.dimensionless_torque(torque, self.config.mean_motion)

    def advise(
        self,
        spacecraft: Spacecraft,
        torque: np.ndarray,
        attitude_dcm: np.ndarray | None,
        rotor_momentum: np.ndarray | None = None,
    ) -> Advice:
        """
        Return the advice for these inputs: target chosen, classification without the slower parts.

        For the slower parts see ``complete``.  Raises ``InputError`` for inputs that cannot be
        used and ``SolverError`` when a solver fails on usable ones.
        """
        t0 = time.perf_counter()
        key = (
            spacecraft.inertia.tobytes(),
            np.asarray(torque, float).tobytes(),
            None if rotor_momentum is None else np.asarray(rotor_momentum, float).tobytes(),
        )
        solved = (
            self._solved
        )  # the configuration object itself (it may hold arrays) must be the same
        if solved is not None and solved.key == key and solved.config is self.config:
            sol, dcms, stab = (
                solved.solution,
                solved.dcm,
                solved.stability,
            )  # an attitude-only update
        elif self._gyrostat_mode(rotor_momentum):
            sol, dcms, stab = self._gyrostat(spacecraft, torque, rotor_momentum)
        else:
            sol = solve_dimensional(spacecraft, torque, self.config.mean_motion)
            dcms, stab = self.stability(sol)
        self._solved = _Solved(key, self.config, sol, dcms, stab)
        stable = stab.stable_mask
        update = self.tracker.update(dcms, stable, attitude_dcm)
        index = update.index
        angle = None if math.isnan(update.angle_rad) else math.degrees(update.angle_rad)
        elapsed_us = (time.perf_counter() - t0) * 1e6
        distance = math.nan  # filled in by ``complete`` (not needed for the target)
        degenerate = bool(sol.equilibria.degenerate.any())
        region = (
            sol.status.value
            if sol.status is not Status.ISOLATED
            else region_label(sol.count, degenerate)
        )
        level, message = verdict(
            sol,
            int(stable.sum()),
            index,
            distance,
            degenerate,
            self.config,
            undecided=int(stab.undecided_mask.sum()),
        )
        return Advice(
            sol,
            dcms,
            stab,
            index,
            angle,
            level,
            message,
            region,
            distance,
            elapsed_us,
            update.events,
            config=self.config,
        )

    def stability(self, sol: EquilibriumSolution) -> tuple[np.ndarray, StabilityBatch]:
        """
        Return (the equilibria advised on, their stability with this configuration's damping).

        A continuum's members are representatives, not targets — isolated equilibria only.
        """
        dcms = sol.equilibria.dcm if sol.status is Status.ISOLATED else np.empty((0, 3, 3))
        return dcms, assess_batch(
            dcms,
            self.config.damping,
            inertia=sol.spacecraft.inertia,
            mean_motion=sol.mean_motion,
            quadruples=sol.equilibria.quadruples,
            torque=sol.torque_body,
        )

    def first_target(
        self, sol: DimensionalSolution, attitude_dcm: np.ndarray | None = None
    ) -> tuple[np.ndarray, StabilityBatch, int | None, float]:
        """
        Return what a node starting on ``sol`` would advise.

        (equilibria, stability, the index of the asymptotically stable equilibrium nearest
        ``attitude_dcm`` (the identity without one) or None, its angle in rad) — the command line's
        ``solve --damping`` uses it.
        """
        dcms, stab = self.stability(sol)
        reference = np.eye(3) if attitude_dcm is None else attitude_dcm
        index, angle = nearest_stable(dcms, stab.stable_mask, reference)
        return dcms, stab, index, angle

    def _gyrostat(
        self, spacecraft: Spacecraft, torque: np.ndarray, rotor_momentum: np.ndarray | None
    ) -> tuple[EquilibriumSolution, np.ndarray, StabilityBatch]:
        """
        Seed 001 path.

        Every equilibrium of the gyrostat (certified homotopy, continued from the previous solve;
        for large rotor momentum a proof that the real equilibria found are all of them) and its
        stability.
        """
        from ..core.gyrostat import assess_gyrostat, GyrostatSolution, solve_gyrostat

        env = self._environment()
        k = np.zeros(3) if rotor_momentum is None else rotor_momentum
        # continue from the last solve (the inputs move a little between messages; every
        # answer is certified on its own, the warm start only makes it faster)
        last = self._solved.solution if self._solved is not None else None
        sol = solve_gyrostat(
            spacecraft,
            k,
            env,
            torque,
            warm_from=last if isinstance(last, GyrostatSolution) else None,
        )
        if sol.status is Status.INCOMPLETE:  # a solver failure, never "no equilibria"
            raise SolverError(sol.message)
        if sol.status is not Status.ISOLATED:  # none: nothing to advise on
            return (
                sol,
                np.empty((0, 3, 3)),
                assess_batch(
                    np.empty((0, 3, 3)), inertia=spacecraft.inertia, mean_motion=env.mean_motion
                ),
            )
        return sol, sol.equilibria.dcm, assess_gyrostat(sol, self.config.damping)

    def complete(
        self,
        advice: Advice,
        margin: bool = True,
        reuse_margin: bool = False,
        confidence: bool = True,
    ) -> Advice:
        """
        Return the advice with what the target does not need.

        The distance to the nearest region boundary (``regions.boundary_distance`` up to
        ``BOUNDARY_SEARCH``; ∞ beyond, NaN beyond the existence bound), the verdict that depends on
        it, and the target's torque margins (``margins.equilibrium_margin``; ``margin=False`` skips
        them). Milliseconds: the node publishes the target first.  Everything uses the
        configuration the advice was made with.  ``reuse_margin``: keep the last margin when
        nothing it depends on has changed (same configuration and inertia, the same target, the
        torque moved by less than 5 % of the fold margin — which is 1-Lipschitz in the torque); the
        caller decides how old it may be.  A margin that cannot be computed is None; the rest is
        still completed. ``confidence``: also the inputs' uncertainty, at once (``confidence_job``
        does it in steps, for the node).
        """
        cfg = advice.config or self.config
        sol = advice.solution
        abc = getattr(
            sol, 'abc', None
        )  # None: equal moments (no dimensionless form) or a gyrostat
        if abc is not None:
            distance = self._boundary_distance(abc, cfg)
        else:
            distance = 0.0 if isinstance(sol, DimensionalSolution) else math.nan
            margin = margin and isinstance(sol, DimensionalSolution)
        degenerate = bool(sol.equilibria.degenerate.any())
        level, message = verdict(
            sol,
            advice.stable_count,
            advice.target_index,
            distance,
            degenerate,
            cfg,
            undecided=advice.undecided_count,
        )
        value = None
        # (margin: a DimensionalSolution's only — abc is one's — the isinstance says it to the
        # types)
        if margin and advice.target_index is not None and isinstance(sol, DimensionalSolution):
            i = advice.target_index
            inertia = sol.spacecraft.inertia.tobytes()
            memo = self._margin
            if (
                reuse_margin
                and memo is not None
                and memo.inertia == inertia
                and memo.config is cfg
                and float(rotation_angle(memo.target_dcm, advice.dcm[i])) < 1e-2
                and math.dist(sol.torque_body, memo.torque)
                < 0.05 * _finite_or(memo.margin.fold_nm, 0.0)
            ):
                value = memo.margin
            else:
                try:
                    value = equilibrium_margin(
                        sol,
                        i,
                        cfg.damping,
                        float(advice.stability.max_real_part_normalized[i]) * sol.mean_motion,
                    )
                    self._margin = _MarginMemo(
                        inertia, cfg, advice.dcm[i], sol.torque_body.copy(), value
                    )
                except (ArithmeticError, ValueError, np.linalg.LinAlgError):
                    value = None  # advisory: never lose the classification for it
        done = replace(
            advice, boundary_distance=distance, level=level, message=message, margin=value
        )
        if not (margin and confidence):
            return done
        job = self.confidence_job(done, reuse_margin)
        while isinstance(job, ConfidenceJob):
            job = job.step() or job
        return job

    def confidence_job(self, advice: Advice, reuse: bool = False) -> Advice | ConfidenceJob:
        """
        Return the completed ``advice`` with its confidence under the inputs' uncertainty.

        The advice itself when none is asked for (or applicable: seed 000 only) or when the last
        one still holds (``reuse``: the same configuration, inertia and target, the torque within 5
        % of its smallest nonzero sigma); else a :class:`ConfidenceJob` to step.
        """
        cfg = advice.config or self.config
        conf = cfg.confidence
        sol = advice.solution
        if conf is None or not conf.enabled or cfg.environment is not None or not applicable(sol):
            return advice
        target = None if advice.target_index is None else advice.dcm[advice.target_index]
        inertia = sol.spacecraft.inertia.tobytes()
        memo = self._confidence
        sigmas = [s for s in conf.torque_sigma_nm if s > 0]
        tol = 0.05 * min(sigmas) if sigmas else 0.0
        if (
            reuse
            and memo is not None
            and memo.config is cfg
            and memo.inertia == inertia
            and same_target(memo.target_dcm, target)
            and math.dist(sol.torque_body, memo.torque) <= tol
        ):
            return with_confidence(advice, memo.confidence, conf)
        steps = confidence_steps(
            sol, advice.stability.stable_mask, advice.target_index, cfg.damping, conf
        )

        def remember(value: Confidence) -> None:
            self._confidence = _ConfidenceMemo(
                inertia,
                cfg,
                None if target is None else target.copy(),
                sol.torque_body.copy(),
                value,
            )

        return ConfidenceJob(advice, conf, steps, remember)

    def _boundary_distance(self, abc: tuple[float, float, float], cfg: EngineConfig) -> float:
        """
        ``regions.boundary_distance``, reused while it cannot matter.

        The distance to a set is 1-Lipschitz, so after a move δ the true value lies within d_cached
        ± δ. It is recomputed when δ exceeds a quarter of the cached value (the reported number is
        then within 25 %) or when the true distance could fall below the WARN threshold.
        """
        p = np.asarray(abc, dtype=float)
        memo = self._boundary
        if memo is not None and memo.config is cfg:
            delta = math.dist(
                p, memo.abc
            )  # (hypot: no overflow for a torque far beyond the bound)
            d = memo.distance
            # the sampled part of d is an upper bound good to a factor 2 (shell radii double):
            # d/2 − δ is a lower bound of the true distance after the move
            if math.isinf(d):
                if (
                    delta <= 0.25 * BOUNDARY_SEARCH
                    and 0.5 * BOUNDARY_SEARCH - delta >= cfg.near_boundary
                ):
                    return d
            elif math.isfinite(d) and delta <= 0.25 * d and 0.5 * d - delta >= cfg.near_boundary:
                return d
        d = boundary_distance(
            float(p[0]), float(p[1]), float(p[2]), near=cfg.near_boundary, limit=BOUNDARY_SEARCH
        )
        self._boundary = _Boundary(p, d, cfg) if not math.isnan(d) else None
        return d


def _finite_or(value: float, default: float) -> float:
    return value if math.isfinite(value) else default


__all__ = [
    'BOUNDARY_SEARCH',
    'Advice',
    'AdvisorEngine',
    'ConfidenceJob',
    'EngineConfig',
    'Level',
    'with_confidence',
]
