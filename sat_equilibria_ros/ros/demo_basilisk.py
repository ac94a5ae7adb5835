# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``scripts/demo --plant basilisk``.

The demo's story (the leak drifts across the 24 → 16 boundary, the advisor re-targets) with the
spacecraft flown in Basilisk by the ``basilisk_plant`` node; one process, simulated time on the
plant's ``/clock``.

The plant slews to each new target with Basilisk's FSW modules and switches its controller
off on arrival; the summary says how long the last passive hold lasted and how far from the
advised target it went.  The advisor records to a bag directory as in the embedded demo.
"""

from __future__ import annotations

import math
from pathlib import Path
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor
import yaml

from .basilisk_plant import BasiliskPlant
from .demo import DEMO_MAX_FILE_MB
from .demo_summary import close_graph, DemoSummary, finish, note_changes
from .node import EquilibriumAdvisor
from ..core.attitude import rotation_angle

#: the Done-when of issue 19: after control is off the spacecraft stays this close to the
#: target ...
HOLD_LIMIT_DEG = 0.05
#: ... for at least this many orbits
HOLD_MIN_ORBITS = 3.0


def default_plant_config() -> Path:
    """config/basilisk_plant.yaml next to the advisor's default parameter file."""
    from .demo import default_config

    return default_config().parent / 'basilisk_plant.yaml'


def run_demo_basilisk(
    config: Path,
    out_dir: Path,
    orbits: float = 12.0,
    plant_config: Path | None = None,
    report: bool = True,
    max_file_mb: float = DEMO_MAX_FILE_MB,
    domain_id: int | None = None,
) -> DemoSummary:
    """
    Advisor + Basilisk plant for ``orbits`` orbits in lockstep (one output period at a time).

    The advisor records to ``out_dir/advisor/``. ``domain_id``: the ROS domain (default
    $ROS_DOMAIN_ID): the plant publishes /clock, which another graph on the domain would hear.
    """
    t_wall = time.perf_counter()
    plant_config = plant_config or default_plant_config()
    plant_p = next(
        v['ros__parameters']
        for k, v in yaml.safe_load(plant_config.read_text()).items()
        if k.endswith('basilisk_plant')
    )
    step_s = float(plant_p.get('output_period_s', 60.0))
    out_dir.mkdir(parents=True, exist_ok=True)
    prefix = out_dir / 'advisor'
    args = [
        'demo',
        '--ros-args',
        '--params-file',
        str(config),
        '--params-file',
        str(plant_config),
        '-p',
        'equilibrium_advisor:use_sim_time:=true',
        '-p',
        'equilibrium_advisor:mcap.enabled:=true',
        '-p',
        f'equilibrium_advisor:mcap.path:={prefix}',
        '-p',
        f'equilibrium_advisor:mcap.max_file_mb:={max_file_mb}',
        '-p',
        f'equilibrium_advisor:stale_timeout_s:={10 * step_s}',
    ]
    context = rclpy.context.Context()
    rclpy.init(args=args, context=context, domain_id=domain_id)
    executor = SingleThreadedExecutor(context=context)
    summary = DemoSummary(orbits=orbits, plant='basilisk')
    advisor = None
    try:
        advisor = EquilibriumAdvisor(context=context)
        plant = BasiliskPlant(drive=False, context=context)
        summary.basilisk_version = plant.basilisk_version
        for n in (advisor, plant):
            executor.add_node(n)

        def spin_until(predicate, what: str, timeout: float = 20.0) -> None:
            deadline = time.monotonic() + timeout
            while not predicate():
                if time.monotonic() > deadline:
                    raise TimeoutError(f'demo graph did not deliver {what} within {timeout} s')
                executor.spin_once(timeout_sec=0.01)

        spin_until(
            lambda: plant.pub_torque.get_subscription_count() > 0, "the advisor's subscriptions"
        )
        plant.publish_outputs()  # (again: the first went out before the advisor listened)
        n_steps = int(round(orbits * plant.period_s / step_s))
        last: dict = {'count': None, 'stable': None, 'level': None}
        seen = 0
        for k in range(n_steps + 1):
            ns = plant.last_output_ns
            spin_until(lambda: plant.classified_stamp_ns >= ns, 'the classification')
            for _ in range(3):  # and the target, already on its way
                executor.spin_once(timeout_sec=0.0)
            for values in plant.classifications[seen:]:
                note_changes(summary, last, values, plant.t / plant.period_s)
            seen = len(plant.classifications)
            if k < n_steps:
                plant.advance()
        for _ in range(20):
            executor.spin_once(timeout_sec=0.01)
        if plant.target is not None:
            summary.final_angle_deg = math.degrees(
                float(rotation_angle(plant.scenario.dcm, plant.target))
            )
        counts = [
            v['equilibria_count'] for v in plant.classifications if v.get('equilibria_count')
        ]
        summary.final_count = int(counts[-1]) if counts else None
        summary.slews = plant.slews
        summary.hold_orbits = plant.hold_s / plant.period_s
        summary.hold_max_deg = (
            math.degrees(plant.hold_max_rad) if plant.switched_off_s is not None else None
        )
        summary.real_time_factor = plant.real_time_factor
    finally:
        close_graph(summary, advisor, executor, context)
    return finish(summary, out_dir, report, t_wall)
