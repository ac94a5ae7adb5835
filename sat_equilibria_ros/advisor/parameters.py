# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The advisor's parameters as plain data: names, defaults, ranges, meaning (no ROS).

The node declares them from this table (``ros/node.py`` turns each entry into a ROS
parameter descriptor), the offline replay reads a log's recorded values against it, and
``engine_config`` maps values to the engine's configuration; ``check_parameters`` is the
one validation of a combination of values (the node refuses a set that fails it and keeps
the old values; the replay refuses a log whose recorded values fail it).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any

from .confidence import ConfidenceConfig
from .engine import EngineConfig
from .lead_time import ForecastConfig
from ..core.environment import check_mean_motion, CircularOrbit, MU_EARTH
from ..errors import InputError

#: The node's name, and the names its logs use.
NODE_NAME = 'equilibrium_advisor'
#: MCAP metadata record holding the node's parameters (JSON values) at recorder start.
PARAMETERS_METADATA = 'sat_equilibria_ros/parameters'
#: Recorded topic of the node's accepted parameter changes (rcl_interfaces/ParameterEvent).
PARAMETER_EVENTS_TOPIC = '/parameter_events'
#: the node's recorded-only topic (relative: under its namespace) of the clock readings its loop
#: re-based on after the ROS clock jumped back (rosgraph_msgs/Clock; ``review/replay.py``)
CLOCK_JUMPS_TOPIC = 'clock_jumps'
#: the parameters metadata's key of the name that topic resolved to in the node (remaps, its
#: namespace): in a log that has it, the clock jumps are that topic's records and nothing else
CLOCK_JUMPS_METADATA = '__clock_jumps_topic'
#: Key in ``PARAMETERS_METADATA`` (JSON true): the decisions' MCAP publish time is the loop's
#: clock reading when it decided (``advisor.events.event_time_ns``), which the replay then uses.
DECIDED_AT_PUBLISH = '__decided_at_publish_time'

Value = float | int | str | bool


@dataclass(frozen=True)
class ParameterSpec:
    """
    One parameter.

    Default (its type is the parameter's), meaning with units, the closed range of a number,
    read-only (fixed at start).
    """

    name: str
    default: Value
    description: str
    bounds: tuple[float, float] | None = None
    read_only: bool = False


def _p(
    name: str,
    default: Value,
    description: str,
    lo: float | None = None,
    hi: float | None = None,
    read_only: bool = False,
) -> tuple[str, ParameterSpec]:
    rng = None if lo is None or hi is None else (float(lo), float(hi))
    return name, ParameterSpec(name, default, description, rng, read_only)


#: name → spec, in declaration order.  mcap.* are read-only: the recorder is opened at start-up.
PARAMETERS: dict[str, ParameterSpec] = dict(
    [
        _p(
            'orbit.mean_motion',
            0.0,
            'orbital rate ω0, rad/s; 0 = from orbit.altitude_m and orbit.mu',
            0.0,
            1.0,
        ),
        _p(
            'orbit.altitude_m',
            500e3,
            "circular orbit altitude above the Earth's equatorial radius, m",
            0.0,
            1e9,
        ),
        _p(
            'orbit.mu', MU_EARTH, 'gravitational parameter of the central body, m^3/s^2', 1.0, 1e22
        ),
        _p(
            'damping',
            0.0,
            'scalar damping on the rate relative to the orbital frame, N·m·s',
            0.0,
            1e6,
        ),
        _p('orbital_frame_id', 'orbital', 'frame of published attitudes (non-empty)'),
        _p('body_frame_id', 'base_link', 'frame required on torque and inertia inputs'),
        _p('orbit.type', 'circular', 'circular (about one body) | libration (seed 001)'),
        _p('libration.point', 'L1', 'libration point L1..L5 (orbit.type libration)'),
        _p(
            'libration.mass_ratio', 0.012150584, "primaries' mass ratio μ = m2/(m1+m2)", 1e-12, 0.5
        ),
        _p(
            'libration.mean_motion',
            0.0,
            "primaries' orbital rate, rad/s; 0 = Earth–Moon",
            0.0,
            1.0,
        ),
        _p('max_rate_hz', 10.0, 'maximum re-solve rate, Hz', 0.01, 1000.0),
        _p(
            'stale_timeout_s',
            5.0,
            'torque or inertia received longer ago than this are stale (0 = never), s',
            0.0,
            1e6,
        ),
        _p(
            'withdraw_when_stale',
            True,
            'withdraw the target (publish NO TARGET) while the torque or the inertia is stale',
        ),
        _p(
            'future_stamp_tolerance_s',
            2.0,
            "reject inputs stamped further than this ahead of the node's clock, s",
            0.0,
            1e6,
        ),
        _p(
            'hysteresis_deg',
            2.0,
            'switch target only if another is closer by more than this, deg',
            0.0,
            180.0,
        ),
        _p(
            'margin_period_s',
            1.0,
            "recompute the target's torque margins at most this often while the target stays "
            '(0 = every update), s',
            0.0,
            3600.0,
        ),
        _p(
            'diagnostics.hardware_id',
            '',
            "hardware_id of the advisor's /diagnostics statuses (empty: the node's full name)",
        ),
        # the inputs' uncertainty (all zero: off): the classification adds p_region,
        # p_target_stable and margin_sigma (advisor/confidence.py), refreshed at most every
        # margin_period_s
        _p(
            'uncertainty.torque_sigma_x_nm',
            0.0,
            'standard deviation of the torque estimate, body x, N·m',
            0.0,
            1e6,
        ),
        _p(
            'uncertainty.torque_sigma_y_nm',
            0.0,
            'standard deviation of the torque estimate, body y, N·m',
            0.0,
            1e6,
        ),
        _p(
            'uncertainty.torque_sigma_z_nm',
            0.0,
            'standard deviation of the torque estimate, body z, N·m',
            0.0,
            1e6,
        ),
        _p(
            'uncertainty.moment_rel_sigma',
            0.0,
            'relative standard deviation of the principal moments',
            0.0,
            0.5,
        ),
        _p(
            'uncertainty.misalignment_sigma_deg',
            0.0,
            "standard deviation of the principal axes' misalignment "
            '(each rotation component), deg',
            0.0,
            30.0,
        ),
        _p(
            'uncertainty.damping_sigma_nms',
            0.0,
            'standard deviation of the damping, N·m·s',
            0.0,
            1e6,
        ),
        _p('uncertainty.samples', 1000, 'Monte Carlo samples per refresh', 10, 1_000_000),
        _p(
            'uncertainty.budget_ms',
            50.0,
            'time budget per refresh (the fold margin, then whole chunks of 250 samples), ms',
            1.0,
            60_000.0,
        ),
        _p('uncertainty.warn_below', 0.95, 'WARN when p_target_stable is below this', 0.0, 1.0),
        _p(
            'uncertainty.seed',
            0,
            'seed of the samples (the same draws at every refresh)',
            0,
            2**31 - 1,
        ),
        # the lead time before the target vanishes (advisor/lead_time.py), from the torque's trend
        _p(
            'forecast.enabled',
            True,
            'forecast when the target vanishes, stops being stable or the region changes, from '
            "the torque's trend",
        ),
        _p(
            'forecast.window_s',
            1800.0,
            "the torque trend's window on the node's clock, s",
            1.0,
            1e8,
        ),
        _p('forecast.horizon_s', 86_400.0, 'how far ahead the forecast looks, s', 1.0, 1e9),
        _p(
            'forecast.warn_s',
            1800.0,
            'WARN when the target is forecast to be lost within this, s',
            0.0,
            1e9,
        ),
        _p(
            'forecast.period_s',
            120.0,
            'recompute the forecast at most this often while target and trend stay (reused, '
            'counted down, in between; a forecast takes up to forecast.budget_ms between two '
            'input turns), s',
            0.0,
            1e6,
        ),
        _p(
            'forecast.budget_ms',
            1000.0,
            "a cap on one forecast's wall time (its work is bounded by its grid and "
            'bisections, ~30-200 ms; a forecast cut by the cap is incomplete: not reused, '
            'and WARN if it could not rule out losing the target), ms',
            1.0,
            60_000.0,
        ),
        _p('mcap.enabled', False, 'record every input and output to MCAP', read_only=True),
        _p(
            'mcap.path',
            '',
            'bag directory DIR (DIR/DIR_0.mcap …, metadata.yaml; empty: '
            '$ROS_HOME/sat_equilibria_ros/[<namespace>_]advisor, ROS_HOME defaulting to ~/.ros;'
            ' an existing, non-empty DIR is not overwritten: DIR_<UTC stamp> instead)',
            read_only=True,
        ),
        _p('mcap.flush_period_s', 1.0, 'MCAP flush period, s', 0.01, 3600.0, read_only=True),
        _p(
            'mcap.max_file_mb',
            64.0,
            'rotate MCAP files at this size, MB',
            0.01,
            1e6,
            read_only=True,
        ),
    ]
)

POINTS = ('L1', 'L2', 'L3', 'L4', 'L5')


def defaults() -> dict[str, Value]:
    return {name: spec.default for name, spec in PARAMETERS.items()}


def check_parameters(p: dict[str, Any]) -> None:
    """
    Raise ``InputError`` with the reason when a combination of values is not usable.

    types, ranges, non-empty frames, the orbit and the libration point (the node declares the
    ranges to ROS as well; this is the check the replay makes of a log's recorded values).
    """
    for name, spec in PARAMETERS.items():
        value = p[name]
        want = type(spec.default)
        if want is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, want) or (want is int and isinstance(value, bool)):
            raise InputError(f'{name} must be a {want.__name__}, got {value!r}')
        if (
            spec.bounds is not None
            and isinstance(value, (int, float))
            and not spec.bounds[0] <= value <= spec.bounds[1]
        ):
            raise InputError(
                f'{name} = {value!r} is outside [{spec.bounds[0]:g}, {spec.bounds[1]:g}]'
            )
    for name in ('orbital_frame_id', 'body_frame_id'):
        if not str(p[name]).strip():
            raise InputError(f'{name} must not be empty')
    if p['orbit.type'] not in ('circular', 'libration'):
        raise InputError("orbit.type must be 'circular' or 'libration'")
    if p['libration.point'] not in POINTS:
        raise InputError('libration.point must be one of L1..L5')
    if p['orbit.mean_motion'] == 0.0:
        CircularOrbit.from_altitude(p['orbit.altitude_m'], mu=p['orbit.mu'])
    elif not (math.isfinite(p['orbit.mean_motion']) and p['orbit.mean_motion'] > 0.0):
        raise InputError('orbit.mean_motion must be positive (or 0 to use the altitude)')
    check_mean_motion(
        engine_config(p).mean_motion
    )  # the rate in force (an ω0² that underflows: no)


def engine_config(params: dict[str, Any]) -> EngineConfig:
    """Build the EngineConfig from parameter values (the node and the replay share it)."""
    w0 = (
        params['orbit.mean_motion']
        or CircularOrbit.from_altitude(
            params['orbit.altitude_m'], mu=params['orbit.mu']
        ).mean_motion
    )
    environment = None
    if params.get('orbit.type', 'circular') == 'libration':
        from ..core.environment import TidalEnvironment
        from ..core.libration import MEAN_MOTION_EARTH_MOON

        w0 = params.get('libration.mean_motion') or MEAN_MOTION_EARTH_MOON
        environment = TidalEnvironment.libration(
            params['libration.point'], params['libration.mass_ratio'], w0
        )
    sx, sy, sz = (float(params.get(f'uncertainty.torque_sigma_{k}_nm', 0.0)) for k in 'xyz')
    confidence = ConfidenceConfig(
        torque_sigma_nm=(sx, sy, sz),
        moment_rel_sigma=float(params.get('uncertainty.moment_rel_sigma', 0.0)),
        misalignment_sigma_deg=float(params.get('uncertainty.misalignment_sigma_deg', 0.0)),
        damping_sigma_nms=float(params.get('uncertainty.damping_sigma_nms', 0.0)),
        samples=int(params.get('uncertainty.samples', 1000)),
        budget_ms=float(params.get('uncertainty.budget_ms', 50.0)),
        warn_below=float(params.get('uncertainty.warn_below', 0.95)),
        seed=int(params.get('uncertainty.seed', 0)),
    )
    fc = ForecastConfig(
        enabled=bool(params.get('forecast.enabled', True)),
        window_s=float(params.get('forecast.window_s', 1800.0)),
        horizon_s=float(params.get('forecast.horizon_s', 86_400.0)),
        warn_s=float(params.get('forecast.warn_s', 1800.0)),
        period_s=float(params.get('forecast.period_s', 120.0)),
        budget_ms=float(params.get('forecast.budget_ms', 1000.0)),
    )
    return EngineConfig(
        mean_motion=float(w0),
        damping=float(params['damping']),
        hysteresis_deg=float(params['hysteresis_deg']),
        environment=environment,
        confidence=confidence if confidence.enabled else None,
        forecast=fc if fc.enabled else None,
    )


__all__ = [
    'CLOCK_JUMPS_METADATA',
    'CLOCK_JUMPS_TOPIC',
    'DECIDED_AT_PUBLISH',
    'NODE_NAME',
    'PARAMETERS',
    'PARAMETERS_METADATA',
    'PARAMETER_EVENTS_TOPIC',
    'ParameterSpec',
    'check_parameters',
    'defaults',
    'engine_config',
]
