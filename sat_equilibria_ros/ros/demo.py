# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The ground-simulation demo.

Advisor node + disturbance source + simulated spacecraft, one process, no ``ros2``/launch,
simulated time on ``/clock``.

The disturbance torque ramps slowly across a region boundary (24 → 16 equilibria), the
spacecraft integrates the full attitude dynamics (gravity gradient, that torque, its damper)
and publishes ``attitude``; the advisor re-solves and publishes its target.  Everything is
recorded to MCAP; at the end a review report is written and a summary printed: what changed
when, and whether the spacecraft settled at the advised target.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from scipy.spatial.transform import Rotation
import yaml

from .demo_nodes import DisturbanceSource, SimulatedSpacecraft, stamp
from .demo_summary import close_graph, DemoSummary, finish, note_changes, note_forecast
from .node import EquilibriumAdvisor
from .qos import CLOCK_QOS
from ..core.attitude import rotation_angle
from ..core.dynamics import SpacecraftSimulator
from ..core.environment import CircularOrbit, MU_EARTH
from ..core.model import Spacecraft

# The demo rotates its log at 1 MB (the shipped file says 64 MB) so that its recording is a
# multi-file bag directory, the form a long flight recording takes.
DEMO_MAX_FILE_MB = 1.0


def run_demo(
    config: Path,
    out_dir: Path,
    orbits: float = 12.0,
    step_s: float = 60.0,
    report: bool = True,
    log=print,
    max_file_mb: float = DEMO_MAX_FILE_MB,
) -> DemoSummary:
    """
    Run the graph for ``orbits`` orbits of simulated time in steps of ``step_s`` seconds.

    The advisor records to the bag directory ``out_dir/advisor/``, rotating at ``max_file_mb``.
    """
    t_wall = time.perf_counter()
    params = yaml.safe_load(Path(config).read_text())
    adv_p = advisor_parameters(params)
    sc_p = params['simulated_spacecraft']['ros__parameters']
    ds_p = params['disturbance_source']['ros__parameters']
    orbit = CircularOrbit.from_altitude(
        adv_p['orbit']['altitude_m'], mu=adv_p['orbit'].get('mu', MU_EARTH)
    )
    period = orbit.period_s
    out_dir.mkdir(parents=True, exist_ok=True)
    prefix = out_dir / 'advisor'

    args = [
        'demo',
        '--ros-args',
        '--params-file',
        str(config),
        '-p',
        'use_sim_time:=true',
        '-p',
        'equilibrium_advisor:mcap.enabled:=true',
        '-p',
        f'equilibrium_advisor:mcap.path:={prefix}',
        '-p',
        f'equilibrium_advisor:mcap.max_file_mb:={max_file_mb}',
        '-p',
        f'equilibrium_advisor:stale_timeout_s:={10 * step_s}',
        # one simulated minute per step: a forecast every 10 simulated minutes is plenty
        '-p',
        'equilibrium_advisor:forecast.period_s:=600.0',
    ]
    context = rclpy.context.Context()
    rclpy.init(args=args, context=context)
    executor = SingleThreadedExecutor(context=context)
    summary = DemoSummary(orbits=orbits)
    advisor = None
    try:
        advisor = EquilibriumAdvisor(context=context)
        J = Spacecraft.from_tensor(*sc_p['inertia_tensor']).inertia
        R0 = Rotation.from_euler(
            'YZX', sc_p['initial_pitch_yaw_roll_deg'], degrees=True
        ).as_matrix()
        sim = SpacecraftSimulator(J, orbit.mean_motion, sc_p['damping'], initial_dcm=R0)
        body, orbital = adv_p['body_frame_id'], adv_p['orbital_frame_id']
        source = DisturbanceSource(
            ds_p['torque_nm'],
            ds_p['torque_end_nm'],
            ds_p['ramp_orbits'] * period,
            body,
            context=context,
        )
        craft = SimulatedSpacecraft(sim, J, body, orbital, context=context)
        clock_node = Node('demo_clock', context=context)
        clock_pub = clock_node.create_publisher(Clock, '/clock', CLOCK_QOS)
        for n in (advisor, source, craft, clock_node):
            executor.add_node(n)

        def spin_until(predicate, what: str, timeout: float = 10.0) -> None:
            deadline = time.monotonic() + timeout
            while not predicate():
                if time.monotonic() > deadline:
                    raise TimeoutError(f'demo graph did not deliver {what} within {timeout} s')
                executor.spin_once(timeout_sec=0.01)

        n_steps = int(round(orbits * period / step_s))
        last: dict = {'count': None, 'stable': None, 'level': None}
        seen = 0
        for k in range(n_steps + 1):
            t = k * step_s
            clock_pub.publish(Clock(clock=stamp(t)))
            if k % 10 == 0:
                craft.publish_inertia(t)
            source.publish(t)
            spin_until(lambda: craft.torque_stamp >= t, 'the torque')
            craft.publish_attitude()
            # the advisor answers the step's inputs (stamped t) with a classification stamped t
            spin_until(
                lambda: craft.classified_stamp_ns >= int(round(t * 1e9)), 'the classification'
            )
            for _ in range(3):  # and whatever else is already on its way
                executor.spin_once(timeout_sec=0.0)
            for values in craft.classifications[seen:]:
                note_changes(summary, last, values, t / period)
                note_forecast(summary, values, t / period, period)
            seen = len(craft.classifications)
            if k < n_steps:
                sim.step(craft.torque, step_s)
        spin_until(lambda: craft.target_stamp >= 0, 'a target', timeout=5.0)
        # let the latest target arrive
        for _ in range(20):
            executor.spin_once(timeout_sec=0.01)
        if craft.target is not None:
            summary.final_angle_deg = math.degrees(float(rotation_angle(sim.R, craft.target)))
        counts = [
            v['equilibria_count'] for v in craft.classifications if v.get('equilibria_count')
        ]
        summary.final_count = int(counts[-1]) if counts else None
    finally:
        close_graph(summary, advisor, executor, context)
    return finish(summary, out_dir, report, t_wall)


def advisor_parameters(params: dict) -> dict:
    """
    Return the advisor's ``ros__parameters`` of a parameter file.

    They are keyed ``/**`` (any namespace) or by the node's name.
    """
    for key in ('/**', '/**/equilibrium_advisor', 'equilibrium_advisor', '/equilibrium_advisor'):
        if isinstance(params.get(key), dict) and 'ros__parameters' in params[key]:
            return params[key]['ros__parameters']
    raise KeyError(
        "no advisor parameters (a '/**:' or 'equilibrium_advisor:' section) in the parameter file"
    )


def default_config() -> Path:
    """
    Return config/microsat_500km.yaml of the source tree, else of the installed share directory.

    The share directory is found through the ament index, as in a colcon workspace, or under
    this Python prefix.
    """
    import sys

    from ..errors import UsageError

    name = 'microsat_500km.yaml'
    bases = [Path(__file__).resolve().parents[2] / 'config']
    try:
        from ament_index_python.packages import get_package_share_directory

        bases.append(Path(get_package_share_directory('sat_equilibria_ros')) / 'config')
    except Exception:  # not in an ament index (PackageNotFoundError, or no AMENT_PREFIX_PATH)
        pass
    bases.append(Path(sys.prefix) / 'share' / 'sat_equilibria_ros' / 'config')
    for base in bases:
        if (base / name).is_file():
            return base / name
    raise UsageError(f'cannot find the default parameter file {name}')


def main(
    config: Path | None = None,
    out_dir: Path | None = None,
    orbits: float = 12.0,
    plant: str = 'embedded',
) -> int:
    config = config or default_config()
    out_dir = out_dir or Path(os.environ.get('SAT_EQUILIBRIA_OUT') or 'out/demo')
    if plant == 'basilisk':
        from .demo_basilisk import run_demo_basilisk
        from ..sim import require_basilisk

        require_basilisk()  # one line if it cannot be imported (the CLI prints it)
        print(f'demo: {config} — advisor and the basilisk_plant node (Basilisk) on simulated time')
        s = run_demo_basilisk(config, out_dir, orbits=orbits)
    else:
        print(
            f'demo: {config} — advisor, disturbance source and simulated spacecraft '
            'on simulated time'
        )
        s = run_demo(config, out_dir, orbits=orbits)
    print('what changed when:')
    for e in s.events or ['(nothing changed)']:
        print(f'  {e}')
    if s.bag_dir is not None:
        print(
            f'MCAP bag: {s.bag_dir}/ ({len(s.mcap_files)} files and metadata.yaml; '
            f'ros2 bag info {s.bag_dir}, or sat-equilibria report {s.bag_dir})'
        )
    if s.report:
        print(f'review report: {s.report}')
    if s.forecast_made_at is not None and s.forecast_crossing is not None:
        band = (
            ''
            if s.forecast_low is None or s.forecast_high is None
            else f' [{s.forecast_low:.2f}, {s.forecast_high:.2f}]'
        )
        came = '' if s.crossing_at is None else f'; it happened at {s.crossing_at:.2f} orbits'
        print(
            f'lead time: at {s.forecast_made_at:.2f} orbits the forecast put the next region '
            f'change at {s.forecast_crossing:.2f} orbits{band}{came}'
        )
    angle = 'n/a' if s.final_angle_deg is None else f'{s.final_angle_deg:.3f}°'
    line = (
        f'after {s.orbits:g} orbits the spacecraft is {angle} from the advised target '
        f'({"settled at the target" if s.settled else "NOT settled"})'
    )
    if s.plant != 'basilisk':
        print(f'{line}; wall time {s.wall_s:.1f} s')
        return 0 if s.settled else 1
    hold = (
        'no passive hold'
        if s.hold_max_deg is None
        else (
            f'passive hold with control off {s.hold_orbits:.2f} orbits, '
            f'at most {s.hold_max_deg:.4f}° from the target'
        )
    )
    print(
        f'{line}; flown in Basilisk {s.basilisk_version} ({s.slews} slews; {hold}); '
        f'wall time {s.wall_s:.1f} s, '
        f'Basilisk {s.real_time_factor:.0f}× real time'
    )
    return 0 if s.settled and s.held else 1
