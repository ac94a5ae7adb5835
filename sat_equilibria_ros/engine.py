"""The advisory computation, free of ROS: inputs → equilibria, stability, target, verdict.

The node and the offline replay both call ``AdvisorEngine.advise``, so a recorded log
re-solved with the current code gives what the node would publish now.
Units: inertia kg·m² and torque N·m in body axes, mean motion rad/s, damping N·m·s.
"""

from __future__ import annotations

import enum
import math
import time
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from .advisor import TargetTracker
from .errors import InputError, SolverError
from .margins import Margin, equilibrium_margin
from .attitude import quaternions_xyzw, rotation_angle
from .model import Spacecraft
from .regions import boundary_distance, region_label
from .solve import DimensionalSolution, Status, solve_dimensional
from .stability import StabilityBatch, Verdict, assess_batch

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
    #: given); else a ``libration.TidalEnvironment`` (libration point; gyrostat solver, seed 001)
    environment: object = None


@dataclass(frozen=True, eq=False)
class Advice:
    """Everything the node publishes for one set of inputs."""

    solution: DimensionalSolution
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

    def values(self) -> dict[str, str]:
        """The classification's key/values (strings, as DiagnosticStatus carries them)."""
        abc = getattr(self.solution, "abc", None) or (math.nan, math.nan, math.nan)
        return {
            "equilibria_count": str(self.solution.count),
            "stable_count": str(self.stable_count),
            "region": self.region,
            "a": f"{abc[0]:.9g}", "b": f"{abc[1]:.9g}", "c": f"{abc[2]:.9g}",
            "target_index": "" if self.target_index is None else str(self.target_index),
            "target_angle_deg": "" if self.target_angle_deg is None else f"{self.target_angle_deg:.6f}",
            "solve_time_us": f"{self.solve_time_us:.1f}",
            "degenerate": str(bool(self.solution.equilibria.degenerate.any())).lower(),
            "boundary_distance": f"{self.boundary_distance:.6g}",
            "status": self.solution.status.value,
            "events": ",".join(self.events),
            **self._margin_values(),
        }

    def _margin_values(self) -> dict[str, str]:
        if self.margin is None:
            return {"margin_nm": "", "margin_fold_nm": "", "margin_fold_abc": "", "margin_stability_nm": ""}
        m = self.margin.as_dict()
        fmt = {k: "" if v is None else f"{v:.6g}" for k, v in m.items()}
        return {"margin_nm": fmt["margin_nm"], "margin_fold_nm": fmt["fold_nm"],
                "margin_fold_abc": fmt["fold_abc"], "margin_stability_nm": fmt["stability_nm"]}


class AdvisorEngine:
    """Stateful only through the target tracker (hysteresis, continuity)."""

    def __init__(self, config: EngineConfig) -> None:
        self.config = config
        self.tracker = TargetTracker(hysteresis_rad=math.radians(config.hysteresis_deg))
        self._cache = None  # (inputs key, (solution, dcms, stability)) of the last advice
        self._boundary_cache = None  # (abc, distance, config) of the last boundary search
        self._margin_cache = None  # (key, target DCM, torque, config, Margin) of the last margin

    def reconfigure(self, config: EngineConfig) -> None:
        self.config = config
        self.tracker.hysteresis_rad = math.radians(config.hysteresis_deg)

    @staticmethod
    def spacecraft(inertia: np.ndarray) -> Spacecraft:
        """Validate an inertia tensor (raises ``InvalidInertia``, a ValueError, with a reason)."""
        return Spacecraft(inertia)

    def _gyrostat_mode(self, rotor_momentum: np.ndarray | None) -> bool:
        return self.config.environment is not None or (rotor_momentum is not None and bool(np.any(rotor_momentum)))

    def check_inputs(self, spacecraft: Spacecraft, torque: np.ndarray, rotor_momentum: np.ndarray | None = None) -> None:
        """Raise ``InputError`` unless these inputs give finite derived quantities (the
        dimensionless torque, or the gyrostat's reduced κ and τ): cheap, no solve — what the
        input gate checks before an input may replace the one in force."""
        if self._gyrostat_mode(rotor_momentum):
            from .gyrostat import reduced_parameters
            from .libration import TidalEnvironment

            env = self.config.environment or TidalEnvironment.circular(self.config.mean_motion)
            reduced_parameters(spacecraft, np.zeros(3) if rotor_momentum is None else rotor_momentum, env, torque)
        elif not spacecraft.equal_moments():
            spacecraft.dimensionless_torque(torque, self.config.mean_motion)

    def advise(self, spacecraft: Spacecraft, torque: np.ndarray, attitude_dcm: np.ndarray | None,
               rotor_momentum: np.ndarray | None = None) -> Advice:
        """The advice for these inputs (target chosen, classification without the slower parts:
        see ``complete``).  Raises ``InputError`` for inputs that cannot be used and
        ``SolverError`` when a solver fails on usable ones."""
        t0 = time.perf_counter()
        # the config object itself (not its value: it may hold arrays) keys the cache
        key = (spacecraft.inertia.tobytes(), np.asarray(torque, float).tobytes(),
               None if rotor_momentum is None else np.asarray(rotor_momentum, float).tobytes(), id(self.config))
        if self._cache is not None and self._cache[0] == key and self._cache[2] is self.config:
            sol, dcms, stab = self._cache[1]  # an attitude-only update: same equilibria
        elif self._gyrostat_mode(rotor_momentum):
            sol, dcms, stab = self._gyrostat(spacecraft, torque, rotor_momentum)
        else:
            sol = solve_dimensional(spacecraft, torque, self.config.mean_motion)
            # a continuum's members are representatives, not targets: advise on isolated ones only
            dcms = sol.equilibria.dcm if sol.status is Status.ISOLATED else np.empty((0, 3, 3))
            stab = assess_batch(dcms, self.config.damping, inertia=spacecraft.inertia, mean_motion=sol.mean_motion,
                                quadruples=sol.equilibria.quadruples)
        self._cache = (key, (sol, dcms, stab), self.config)
        stable = stab.stable_mask
        update = self.tracker.update(dcms, stable, attitude_dcm)
        index = update.index
        angle = None if math.isnan(update.angle_rad) else math.degrees(update.angle_rad)
        elapsed_us = (time.perf_counter() - t0) * 1e6
        distance = math.nan  # filled in by ``complete`` (not needed for the target)
        degenerate = bool(sol.equilibria.degenerate.any())
        region = sol.status.value if sol.status is not Status.ISOLATED else region_label(sol.count, degenerate)
        level, message = self._verdict(sol, int(stable.sum()), index, distance, degenerate)
        return Advice(sol, dcms, stab, index, angle, level, message, region, distance, elapsed_us, update.events,
                      config=self.config)

    def _gyrostat(self, spacecraft: Spacecraft, torque: np.ndarray, rotor_momentum: np.ndarray | None):
        """Seed 001 path: every equilibrium of the gyrostat (certified homotopy; for large rotor
        momentum a proof that the real equilibria found are all of them) and its stability."""
        from .gyrostat import assess_gyrostat, solve_gyrostat
        from .libration import TidalEnvironment

        env = self.config.environment or TidalEnvironment.circular(self.config.mean_motion)
        k = np.zeros(3) if rotor_momentum is None else rotor_momentum
        sol = solve_gyrostat(spacecraft, k, env, torque)
        if sol.status is not Status.ISOLATED:  # none, or not proved complete: nothing to advise on
            return sol, np.empty((0, 3, 3)), assess_batch(np.empty((0, 3, 3)), inertia=spacecraft.inertia,
                                                          mean_motion=env.mean_motion)
        results = assess_gyrostat(sol, self.config.damping) if sol.count else []
        ev = np.array([[complex(*e) for e in r["eigenvalues_normalized"]] for r in results]).reshape(-1, 6)
        mr = np.array([r["max_real_part_normalized"] for r in results])
        verdicts = tuple(Verdict(r["verdict"]) for r in results)
        stab = StabilityBatch(env.mean_motion, ev, mr, verdicts, np.empty((0, 6, 6)))
        return sol, sol.equilibria.dcm, stab

    def complete(self, advice: Advice, margin: bool = True, reuse_margin: bool = False) -> Advice:
        """The advice with what the target does not need: the distance to the nearest region
        boundary (``regions.boundary_distance`` up to ``BOUNDARY_SEARCH``; ∞ beyond, NaN beyond
        the existence bound), the verdict that depends on it, and the target's torque margins
        (``margins.equilibrium_margin``; ``margin=False`` skips them).  Milliseconds: the node
        publishes the target first.  Everything uses the configuration the advice was made
        with.  ``reuse_margin``: keep the last margin when nothing it depends on has changed
        (same configuration and inertia, the same target, the torque moved by less than 5 %
        of the fold margin — which is 1-Lipschitz in the torque); the caller decides how old
        it may be.  A margin that cannot be computed is None; the rest is still completed."""
        cfg = advice.config or self.config
        sol = advice.solution
        abc = getattr(sol, "abc", None)  # None: equal moments (no dimensionless form) or a gyrostat
        if abc is not None:
            distance = self._boundary_distance(abc, cfg)
        else:
            distance = 0.0 if isinstance(sol, DimensionalSolution) else math.nan
            margin = margin and isinstance(sol, DimensionalSolution)
        degenerate = bool(sol.equilibria.degenerate.any())
        level, message = self._verdict(sol, advice.stable_count, advice.target_index, distance, degenerate, cfg)
        value = None
        if margin and advice.target_index is not None:
            i = advice.target_index
            key = (id(cfg), sol.spacecraft.inertia.tobytes())
            cached = self._margin_cache
            if (reuse_margin and cached is not None and cached[0] == key and cached[3] is cfg
                    and float(rotation_angle(cached[1], advice.dcm[i])) < 1e-2
                    and np.linalg.norm(sol.torque_body - cached[2]) < 0.05 * _finite_or(cached[4].fold_nm, 0.0)):
                value = cached[4]
            else:
                try:
                    value = equilibrium_margin(sol, i, cfg.damping,
                                               float(advice.stability.max_real_part_normalized[i]) * sol.mean_motion)
                    self._margin_cache = (key, advice.dcm[i], sol.torque_body.copy(), cfg, value)
                except (ArithmeticError, ValueError, np.linalg.LinAlgError):
                    value = None  # advisory: never lose the classification for it
        return replace(advice, boundary_distance=distance, level=level, message=message, margin=value)

    def _boundary_distance(self, abc, cfg: EngineConfig) -> float:
        """``regions.boundary_distance``, reused while it cannot matter: the distance to a
        set is 1-Lipschitz, so after a move δ the true value lies within d_cached ± δ.  It
        is recomputed when δ exceeds a quarter of the cached value (the reported number is
        then within 25 %) or when the true distance could fall below the WARN threshold."""
        p = np.asarray(abc, dtype=float)
        cache = self._boundary_cache
        if cache is not None and cache[2] is cfg:
            delta = math.dist(p, cache[0])  # (hypot: no overflow for a torque far beyond the bound)
            d = cache[1]
            # the sampled part of d is an upper bound good to a factor 2 (shell radii double):
            # d/2 − δ is a lower bound of the true distance after the move
            if math.isinf(d):
                if delta <= 0.25 * BOUNDARY_SEARCH and 0.5 * BOUNDARY_SEARCH - delta >= cfg.near_boundary:
                    return d
            elif math.isfinite(d) and delta <= 0.25 * d and 0.5 * d - delta >= cfg.near_boundary:
                return d
        d = boundary_distance(*p, near=cfg.near_boundary, limit=BOUNDARY_SEARCH)
        self._boundary_cache = (p, d, cfg) if not math.isnan(d) else None
        return d

    def _verdict(self, sol: DimensionalSolution, n_stable: int, index: int | None, distance: float,
                 degenerate: bool, cfg: EngineConfig | None = None) -> tuple[Level, str]:
        cfg = cfg or self.config
        if sol.status is Status.INCOMPLETE:
            return Level.ERROR, f"solver failed: {sol.message}; no target"
        if sol.status is not Status.ISOLATED:
            return Level.ERROR, f"{sol.status.value}: {sol.message}"
        if sol.count == 0:
            return Level.ERROR, f"no equilibrium exists: {sol.message}; no new target"
        base = f"{sol.count} equilibria, {n_stable} asymptotically stable"
        if n_stable == 0:
            return Level.WARN, base + "; no stable equilibrium with this damping: no target"
        if degenerate or distance < cfg.near_boundary:  # (nan: not yet known)
            return Level.WARN, base + f"; near a region boundary (distance {distance:.3g} in a, b, c)"
        return Level.OK, base + f"; target #{index}"


@dataclass
class InputSlot:
    """The last accepted value of one input, its header stamp and its arrival time (ns)."""

    value: object = None
    stamp_ns: int | None = None
    received_ns: int | None = None


#: Default largest lead of an input's header stamp over the clock of the receiver, s.
FUTURE_TOLERANCE_S = 2.0


class AdvisorState:
    """Input gating shared by the node and the offline replay (no ROS).

    ``offer_*`` validate one input (frame id, stamp, values are already arrays; the input
    together with the others in force must give finite derived quantities — the
    dimensionless torque, the reduced rotor momentum), store it and say whether the advice
    must be recomputed; an ``InputError``/``ValueError`` rejects it and leaves the last good
    state untouched.  Stamps (ns, the header stamps) must not be older than the last
    accepted one of the same input, nor ahead of ``now_ns`` (the receiver's clock: ROS or
    simulated time) by more than ``future_tolerance_ns``; after the clock jumps back (a
    /clock reset, a bag looping) a last stamp that now lies in the future no longer blocks
    the input.  ``advise`` solves; if that fails, ``rollback`` restores the inputs of the
    last successful solve (a failing input never becomes the state).
    Torque: N·m, body axes.  Inertia: kg·m², body axes.  Attitude: DCM body → orbital.
    """

    REQUIRED = ("disturbance_torque", "inertia")

    def __init__(self, engine: AdvisorEngine, body_frame_id: str, orbital_frame_id: str,
                 future_tolerance_ns: int = int(FUTURE_TOLERANCE_S * 1e9)) -> None:
        self.engine = engine
        self.body_frame_id = body_frame_id
        self.orbital_frame_id = orbital_frame_id
        self.future_tolerance_ns = int(future_tolerance_ns)
        self.torque, self.inertia, self.attitude = InputSlot(), InputSlot(), InputSlot()
        self.rotor = InputSlot()  # optional gyrostat rotor momentum, N·m·s, body axes
        self.time_jumps = 0  # times a last stamp was found ahead of the clock (clock reset)
        self._good: dict[str, InputSlot] | None = None  # the inputs of the last successful solve

    @property
    def slots(self) -> dict[str, InputSlot]:
        """Input name (the topic's leaf) → slot."""
        return {"disturbance_torque": self.torque, "inertia": self.inertia, "attitude": self.attitude,
                "rotor_momentum": self.rotor}

    @property
    def ready(self) -> bool:
        """True once a valid torque and a valid inertia have arrived."""
        return self.torque.value is not None and self.inertia.value is not None

    @property
    def newest_stamp_ns(self) -> int:
        return max(s.stamp_ns for s in (self.torque, self.inertia, self.attitude, self.rotor) if s.stamp_ns is not None)

    def stale(self, now_ns: int, timeout_ns: int) -> list[str]:
        """Required inputs (torque, inertia) missing or received more than ``timeout_ns`` before
        ``now_ns`` (``timeout_ns`` ≤ 0: nothing is ever stale, only missing)."""
        out = []
        for name in self.REQUIRED:
            slot = self.slots[name]
            if slot.received_ns is None or (timeout_ns > 0 and now_ns - slot.received_ns > timeout_ns):
                out.append(name)
        return out

    def offer_torque(self, torque: np.ndarray, frame_id: str, stamp_ns: int, now_ns: int = 0) -> bool:
        self._frame(frame_id, self.body_frame_id, "body_frame_id")
        T = np.asarray(torque, dtype=float)
        if self.inertia.value is not None:
            self.engine.check_inputs(self.inertia.value, T, self.rotor.value)
        return self._store(self.torque, T, stamp_ns, now_ns)

    def offer_inertia(self, inertia: np.ndarray, frame_id: str, stamp_ns: int, now_ns: int = 0) -> bool:
        self._frame(frame_id, self.body_frame_id, "body_frame_id")
        sc = self.engine.spacecraft(inertia)
        if self.torque.value is not None:
            self.engine.check_inputs(sc, self.torque.value, self.rotor.value)
        return self._store(self.inertia, sc, stamp_ns, now_ns)

    def offer_attitude(self, dcm: np.ndarray, frame_id: str, stamp_ns: int, now_ns: int = 0) -> bool:
        self._frame(frame_id, self.orbital_frame_id, "orbital_frame_id")
        return self._store(self.attitude, np.asarray(dcm, dtype=float), stamp_ns, now_ns)

    def offer_rotor_momentum(self, momentum: np.ndarray, frame_id: str, stamp_ns: int, now_ns: int = 0) -> bool:
        self._frame(frame_id, self.body_frame_id, "body_frame_id")
        k = np.asarray(momentum, dtype=float)
        if self.inertia.value is not None and self.torque.value is not None:
            self.engine.check_inputs(self.inertia.value, self.torque.value, k)
        return self._store(self.rotor, k, stamp_ns, now_ns)

    def advise(self) -> Advice:
        """Solve with the inputs in force; on success they become the last good state."""
        advice = self.engine.advise(self.inertia.value, self.torque.value, self.attitude.value, self.rotor.value)
        self._good = {name: replace(slot) for name, slot in self.slots.items()}
        return advice

    def rollback(self) -> list[str]:
        """After a failed ``advise``: restore the inputs of the last successful solve (or none).
        Returns the names of the inputs that were put back."""
        changed = []
        for name, slot in self.slots.items():
            good = self._good.get(name, InputSlot()) if self._good is not None else InputSlot()
            if slot.stamp_ns != good.stamp_ns or slot.value is not good.value:
                changed.append(name)
            slot.value, slot.stamp_ns, slot.received_ns = good.value, good.stamp_ns, good.received_ns
        return changed

    @staticmethod
    def _frame(frame_id: str, want: str, parameter: str) -> None:
        if frame_id != want:
            raise InputError(f"frame_id {frame_id!r} is not {parameter} {want!r}")

    def _store(self, slot: InputSlot, value, stamp_ns: int, now_ns: int) -> bool:
        if stamp_ns > now_ns + self.future_tolerance_ns:
            raise InputError(f"stamp {stamp_ns / 1e9:.9f} s is {(stamp_ns - now_ns) / 1e9:.3g} s ahead of the clock "
                             f"({now_ns / 1e9:.9f} s; tolerance {self.future_tolerance_ns / 1e9:g} s)")
        if slot.stamp_ns is not None and stamp_ns < slot.stamp_ns:
            if slot.stamp_ns > now_ns + self.future_tolerance_ns:
                self.time_jumps += 1  # the clock went back (a reset): the old order no longer holds
            else:
                raise InputError(f"stamp {stamp_ns} ns is older than the last accepted {slot.stamp_ns} ns")
        changed = slot.value is None or not _same(slot.value, value)
        slot.value, slot.stamp_ns, slot.received_ns = value, stamp_ns, now_ns
        return changed and self.ready


def _same(a, b) -> bool:
    if isinstance(a, Spacecraft):
        return np.array_equal(a.inertia, b.inertia)
    return np.array_equal(a, b)


def _finite_or(value: float, default: float) -> float:
    return value if math.isfinite(value) else default


def engine_config(params: dict) -> EngineConfig:
    """EngineConfig from the node's parameter values (the node and the replay share it)."""
    from .environment import CircularOrbit

    w0 = params["orbit.mean_motion"] or CircularOrbit.from_altitude(params["orbit.altitude_m"],
                                                                     mu=params["orbit.mu"]).mean_motion
    environment = None
    if params.get("orbit.type", "circular") == "libration":
        from .libration import MEAN_MOTION_EARTH_MOON, TidalEnvironment

        w0 = params.get("libration.mean_motion") or MEAN_MOTION_EARTH_MOON
        environment = TidalEnvironment.libration(params["libration.point"], params["libration.mass_ratio"], w0)
    return EngineConfig(mean_motion=float(w0), damping=float(params["damping"]),
                        hysteresis_deg=float(params["hysteresis_deg"]), environment=environment)
