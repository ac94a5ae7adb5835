"""``sat-equilibria``: command-line access to the solver (also ``python -m sat_equilibria_ros``).

Frames and units of every output: DCM rows = orbital axes X, Y, Z in body axes
(v_orbital = dcm · v_body); quaternion of the same rotation, Hamilton, x y z w, w ≥ 0;
pitch/yaw/roll = α, β, γ of table (1.1) of seed 000, degrees.

Exit codes: 0 done; 1 done, but some recorded messages could not be decoded (skipped);
2 bad input (a one-line message; for ``--abc-csv`` every good row is still answered and
each bad row reported by line); 3 a solver failure (never reported as "no equilibria").
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import re
import sys
from pathlib import Path
from dataclasses import dataclass
from typing import BinaryIO, Iterator, Sequence, TextIO

import numpy as np

from .attitude import dcm_from_quaternion_xyzw, pitch_yaw_roll, quaternions_xyzw
from .environment import MU_EARTH, CircularOrbit
from .errors import InvalidInertia, LogError, RecorderError, SatEquilibriaError, SolverError, UsageError
from .model import Spacecraft
from .solve import EquilibriumSet, Status, solve, solve_dimensional
from .solve.dimensional import DimensionalSolution

#: argparse only takes "-1" and "-.5" for negative numbers; torques are written "-5e-7".
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")
#: Rows of --abc-csv solved together before their attitudes are converted in one call.
CSV_CHUNK = 2048


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="sat-equilibria",
        description="Attitude equilibria of a satellite on a circular orbit under gravity-gradient "
                    "and constant torque (seed 000).")
    sub = parser.add_subparsers(dest="command", required=True)

    s = sub.add_parser("solve", help="all equilibria for one torque, or a CSV sweep",
                       description="All equilibria. Give --abc, or --abc-csv, or an inertia, a torque and an orbit.")
    src = s.add_mutually_exclusive_group(required=True)
    src.add_argument("--abc", nargs=3, type=_finite, metavar=("A", "B", "C"),
                     help="dimensionless torque of seed 000 §2 (principal axes)")
    src.add_argument("--abc-csv", metavar="FILE", help="CSV with columns a,b,c ('-' = stdin); one result per row")
    src.add_argument("--inertia", nargs=3, type=_finite, metavar=("I1", "I2", "I3"),
                     help="principal moments about body x, y, z, kg·m²")
    src.add_argument("--inertia-tensor", nargs=6, type=_finite, metavar=("IXX", "IYY", "IZZ", "IXY", "IXZ", "IYZ"),
                     help="inertia tensor entries in body axes, kg·m² (geometry_msgs/Inertia convention)")
    s.add_argument("--torque", nargs=3, type=_finite, metavar=("TX", "TY", "TZ"), help="body-frame torque, N·m")
    rate = s.add_mutually_exclusive_group()
    rate.add_argument("--mean-motion", type=_finite, metavar="W0", help="orbital rate ω0, rad/s")
    rate.add_argument("--altitude", type=_finite, metavar="H", help="circular orbit altitude above the equator radius, m")
    s.add_argument("--mu", type=_finite, default=MU_EARTH, help="gravitational parameter, m³/s² (default: Earth)")
    s.add_argument("--rotor-momentum", nargs=3, type=_finite, metavar=("HX", "HY", "HZ"),
                   help="gyrostat: constant rotor momentum, N·m·s, body axes (seed 001; certified homotopy)")
    s.add_argument("--libration-point", choices=["L1", "L2", "L3", "L4", "L5"],
                   help="centre of mass at this libration point of two primaries (seed 001) instead of a "
                        "circular orbit about one body; --mean-motion is the primaries' orbital rate")
    s.add_argument("--mass-ratio", type=_finite, default=None, metavar="MU",
                   help="primaries' mass ratio μ = m2/(m1+m2) (default Earth–Moon 0.012150584)")
    s.add_argument("--damping", type=_finite, metavar="D",
                   help="scalar damper on the rate relative to the orbital frame, N·m·s (≥ 0): adds the "
                        "stability of every equilibrium and the nearest stable target (dimensional entry)")
    s.add_argument("--attitude", nargs=4, type=_finite, metavar=("QX", "QY", "QZ", "QW"),
                   help="current attitude, Hamilton x y z w, body → orbital (default: identity); with --damping")
    out = s.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="one JSON object")
    out.add_argument("--jsonl", action="store_true", help="one JSON object per line (with --abc-csv)")

    d = sub.add_parser("demo", help="the ground-simulation graph: advisor, disturbance source, simulated spacecraft",
                       description="Runs the advisor node, a drifting disturbance torque and a simulated spacecraft "
                                   "on simulated time, logs to MCAP, writes the review report, prints a summary.")
    d.add_argument("--config", type=Path, help="parameter file (default config/microsat_500km.yaml)")
    d.add_argument("--out", type=Path, default=Path("out/demo"), help="output directory (default out/demo)")
    d.add_argument("--orbits", type=float, default=12.0, help="simulated orbits (default 12)")

    r = sub.add_parser("replay", help="re-solve a recorded log offline, or republish its inputs")
    r.add_argument("logs", nargs="+", type=Path, metavar="IN.mcap")
    r.add_argument("--out", type=Path, metavar="OUT", help="write inputs and new outputs to OUT_<stamp>_0.mcap")
    r.add_argument("--publish", action="store_true", help="republish the recorded inputs on their topics")
    r.add_argument("--rate", type=_finite, default=1.0, help="with --publish: speed-up factor (default 1)")
    r.add_argument("--namespace", default="", help="with --publish: namespace of the republished topics")

    lib = sub.add_parser("libration", help="seed 001 inverse problem: the rotor momentum that makes an attitude an "
                                          "equilibrium at a libration point",
                         description="Given the body direction to point along the x axis (L1–L3: at the "
                                     "primaries) or along β′ (L4, L5), and ν0 (kg·m²), the orientations and the "
                                     "required gyrostatic momentum k (N·m·s, body axes), both signs of λ0.")
    src2 = lib.add_mutually_exclusive_group(required=True)
    src2.add_argument("--inertia", nargs=3, type=_finite, metavar=("I1", "I2", "I3"))
    src2.add_argument("--inertia-tensor", nargs=6, type=_finite, metavar=("IXX", "IYY", "IZZ", "IXY", "IXZ", "IYZ"))
    lib.add_argument("--direction", nargs=3, type=_finite, required=True, metavar=("DX", "DY", "DZ"),
                     help="body direction (body axes) to align")
    lib.add_argument("--nu0", type=_finite, required=True, help="ν0 of seed 001 (2.4), kg·m²")
    lib.add_argument("--point", choices=["L1", "L2", "L3", "L4", "L5"], default="L1")
    lib.add_argument("--mass-ratio", type=_finite, default=None, metavar="MU")
    lib.add_argument("--mean-motion", type=_finite, default=None, metavar="W0",
                     help="primaries' orbital rate, rad/s (default: Earth–Moon)")
    lib.add_argument("--circular", action="store_true", help="a circular orbit about one body instead (h = 1)")
    lib.add_argument("--json", action="store_true")

    mp = sub.add_parser("map", help="regions of the (b, c) plane at fixed a, like Figs. 1–8 of seed 000")
    mp.add_argument("--a", type=_finite, required=True, help="the fixed dimensionless a")
    mp.add_argument("--extent", type=_finite, default=2.0, help="half-width of the square (default 2)")
    mp.add_argument("--resolution", type=int, default=801, help="grid points per side (default 801)")
    mp.add_argument("--out", type=Path, default=Path("map.png"))

    tm = sub.add_parser("torque-map", help="regions over two body torque components (N·m) of a spacecraft")
    src3 = tm.add_mutually_exclusive_group(required=True)
    src3.add_argument("--inertia", nargs=3, type=_finite, metavar=("I1", "I2", "I3"))
    src3.add_argument("--inertia-tensor", nargs=6, type=_finite, metavar=("IXX", "IYY", "IZZ", "IXY", "IXZ", "IYZ"))
    rate3 = tm.add_mutually_exclusive_group(required=True)
    rate3.add_argument("--mean-motion", type=_finite, metavar="W0")
    rate3.add_argument("--altitude", type=_finite, metavar="H")
    tm.add_argument("--mu", type=_finite, default=MU_EARTH)
    tm.add_argument("--torque", nargs=3, type=_finite, default=[0.0, 0.0, 0.0], metavar=("TX", "TY", "TZ"),
                    help="body torque, N·m; the two swept components are replaced")
    tm.add_argument("--axes", nargs=2, choices=["x", "y", "z"], default=["x", "y"],
                    help="swept body components: horizontal, vertical (default x y)")
    tm.add_argument("--extent-nm", type=_finite, required=True, help="half-width of the swept square, N·m")
    tm.add_argument("--resolution", type=int, default=401)
    tm.add_argument("--out", type=Path, default=Path("torque_map.png"))

    rep = sub.add_parser("report", help="timeline picture and text summary of a recorded log")
    rep.add_argument("logs", nargs="+", type=Path, metavar="LOG.mcap")
    rep.add_argument("--out", type=Path, default=Path("report.png"), help="PNG path (summary beside it, .txt)")

    rec = sub.add_parser("recover", help="finish an MCAP file cut off by a crash (kill -9)")
    rec.add_argument("log", type=Path, metavar="IN.mcap")
    rec.add_argument("out", type=Path, metavar="OUT.mcap")
    for p in (parser, *sub.choices.values()):
        p._negative_number_matcher = _NEGATIVE_NUMBER  # noqa: SLF001 (argparse has no public hook)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "solve":
            return _cmd_solve(args, sys.stdout)
        if args.command == "demo":
            from .demo import main as demo_main

            return demo_main(args.config, args.out, args.orbits)
        if args.command in ("replay", "report", "recover"):
            return _cmd_log(args, sys.stdout)
        if args.command == "libration":
            return _cmd_libration(args, sys.stdout)
        if args.command in ("map", "torque-map"):
            return _cmd_map(args, sys.stdout)
    except (SolverError, RecorderError) as err:  # not the input's fault: a failure, said as one
        parser.exit(3 if isinstance(err, SolverError) else 1, f"sat-equilibria: error: {err}\n")
    except SatEquilibriaError as err:  # bad input of any kind (UsageError, InputError, LogError, ...)
        parser.exit(2, f"sat-equilibria: error: {err}\n")
    except BrokenPipeError:
        return 0
    return 0


def _cmd_solve(args: argparse.Namespace, out: TextIO) -> int:
    dimensional = args.inertia is not None or args.inertia_tensor is not None
    gyrostat = args.rotor_momentum is not None or args.libration_point is not None
    if gyrostat:
        return _solve_gyrostat(args, out)
    if args.mass_ratio is not None:
        raise UsageError("--mass-ratio goes with --libration-point")
    if dimensional:
        if args.torque is None:
            raise UsageError("--inertia/--inertia-tensor needs --torque TX TY TZ")
        if args.mean_motion is None and args.altitude is None:
            raise UsageError("--inertia/--inertia-tensor needs --mean-motion W0 or --altitude H")
    elif args.torque is not None or args.mean_motion is not None or args.altitude is not None:
        raise UsageError("--torque, --mean-motion and --altitude go with --inertia or --inertia-tensor, not with --abc/--abc-csv")
    if args.jsonl and args.abc_csv is None:
        raise UsageError("--jsonl goes with --abc-csv (use --json for one result)")
    if args.damping is not None and not dimensional:
        raise UsageError("--damping needs the spacecraft: use --inertia/--inertia-tensor with --torque "
                         "(stability depends on the moments, not only on a, b, c)")
    if args.damping is not None and args.damping < 0:
        raise UsageError("--damping must be ≥ 0 N·m·s")
    if args.attitude is not None and args.damping is None:
        raise UsageError("--attitude goes with --damping (it selects the nearest stable equilibrium)")
    if args.attitude is not None and not math.isclose(float(np.linalg.norm(args.attitude)), 1.0, abs_tol=1e-3):
        raise UsageError("--attitude must be a unit quaternion (x y z w)")

    if args.abc_csv is not None:
        return _solve_csv(args.abc_csv, out, jsonl=args.jsonl)
    if args.abc is not None:
        eq = solve(*args.abc)
        record = equilibrium_record(eq)
        _emit(record, out, args.json, eq, header=f"a = {eq.a:.6g}, b = {eq.b:.6g}, c = {eq.c:.6g}  (principal axes)")
        return 0
    try:
        sc = (Spacecraft.from_principal(*args.inertia) if args.inertia is not None
              else Spacecraft.from_tensor(*args.inertia_tensor))
        orbit = (CircularOrbit(args.mean_motion) if args.mean_motion is not None
                 else CircularOrbit.from_altitude(args.altitude, mu=args.mu))
    except (InvalidInertia, ValueError) as err:
        raise UsageError(str(err)) from None
    sol = solve_dimensional(sc, args.torque, orbit)
    record = dimensional_record(sol)
    header = _dimensional_header(sol)
    verdicts = None
    if args.damping is not None:
        attitude = None if args.attitude is None else dcm_from_quaternion_xyzw(np.array(args.attitude))
        verdicts, target_line = _add_stability(record, sol, args.damping, attitude)
        header += "\n" + target_line
    _emit(record, out, args.json, sol.equilibria, header=header, verdicts=verdicts)
    return 0


def _spacecraft_of(args: argparse.Namespace) -> Spacecraft:
    try:
        return (Spacecraft.from_principal(*args.inertia) if args.inertia is not None
                else Spacecraft.from_tensor(*args.inertia_tensor))
    except (InvalidInertia, ValueError) as err:
        raise UsageError(str(err)) from None


def _solve_gyrostat(args: argparse.Namespace, out: TextIO) -> int:
    """``solve --rotor-momentum … [--libration-point Lk --mass-ratio MU]`` (seed 001)."""
    from .gyrostat import assess_gyrostat, solve_gyrostat
    from .libration import MEAN_MOTION_EARTH_MOON, MU_EARTH_MOON, environment

    if args.inertia is None and args.inertia_tensor is None:
        raise UsageError("--rotor-momentum/--libration-point need --inertia or --inertia-tensor")
    if args.damping is not None and args.damping < 0:
        raise UsageError("--damping must be ≥ 0 N·m·s")
    if args.attitude is not None:
        raise UsageError("--attitude is not supported with --rotor-momentum yet")
    sc = _spacecraft_of(args)
    try:
        if args.libration_point is not None:
            if args.altitude is not None:
                raise UsageError("--altitude is for a circular orbit; give --mean-motion of the primaries")
            mu = MU_EARTH_MOON if args.mass_ratio is None else args.mass_ratio
            w0 = args.mean_motion if args.mean_motion is not None else MEAN_MOTION_EARTH_MOON
            env = environment("libration", mean_motion=w0, point=args.libration_point, mass_ratio=mu)
        else:
            if args.mass_ratio is not None:
                raise UsageError("--mass-ratio goes with --libration-point")
            if args.mean_motion is None and args.altitude is None:
                raise UsageError("--rotor-momentum on a circular orbit needs --mean-motion W0 or --altitude H")
            orbit = (CircularOrbit(args.mean_motion) if args.mean_motion is not None
                     else CircularOrbit.from_altitude(args.altitude, mu=args.mu))
            env = environment("circular", mean_motion=orbit.mean_motion)
    except ValueError as err:
        raise UsageError(str(err)) from None
    k = args.rotor_momentum if args.rotor_momentum is not None else (0.0, 0.0, 0.0)
    sol = solve_gyrostat(sc, k, env, args.torque)
    record = sol.to_dict()
    verdicts = None
    if args.damping is not None:
        results = assess_gyrostat(sol, args.damping)
        for item, res in zip(record["equilibria"], results):
            item["stability"] = res
        verdicts = [r["verdict"] for r in results]
        record["stable_count"] = sum(v == "asymptotically_stable" for v in verdicts)
    where = env.to_dict()
    where = f"libration point {where.get('point')}" if where.get("kind") == "libration" else "circular orbit"
    header = (f"gyrostat, rotor momentum {list(k)} N·m·s, {where}: "
              f"{sol.message}" + ("" if sol.report.certified or sol.report.real_complete
                                   else "  [NOT certified complete]"))
    _emit(record, out, args.json, sol.equilibria, header=header, verdicts=verdicts)
    if sol.status is Status.INCOMPLETE:  # a solver failure, not "no equilibria": say so in the exit code
        sys.stderr.write(f"sat-equilibria: error: {sol.message}\n")
        return 3
    return 0


def _cmd_map(args: argparse.Namespace, out: TextIO) -> int:
    from .maps import draw_map, draw_torque_map

    if not 11 <= args.resolution <= 5001:
        raise UsageError("--resolution must be between 11 and 5001")
    if args.command == "map":
        if not args.extent > 0:
            raise UsageError("--extent must be positive")
        regions = draw_map(args.a, str(args.out), extent=args.extent, resolution=args.resolution)
    else:
        sc = _spacecraft_of(args)
        try:
            w0 = (args.mean_motion if args.mean_motion is not None
                  else CircularOrbit.from_altitude(args.altitude, mu=args.mu).mean_motion)
            axes = tuple("xyz".index(a) for a in args.axes)
            regions = draw_torque_map(sc, w0, args.torque, axes=axes, extent_nm=args.extent_nm,
                                      out_png=str(args.out), resolution=args.resolution)
        except ValueError as err:
            raise UsageError(str(err)) from None
    summary = ", ".join(f"{n} region(s) with {count}" for count, n in sorted(regions.items(), reverse=True) if n)
    out.write(f"{args.out}: {summary or 'no region'}\n")
    return 0


def _cmd_libration(args: argparse.Namespace, out: TextIO) -> int:
    from .gyrostat import libration_inverse
    from .libration import MU_EARTH_MOON

    sc = _spacecraft_of(args)
    if not np.linalg.norm(args.direction) > 0:
        raise UsageError("--direction must be a nonzero vector")
    inertia = sc.inertia
    try:
        record = libration_inverse(inertia, np.asarray(args.direction) / np.linalg.norm(args.direction), args.nu0,
                                   point=args.point, mass_ratio=MU_EARTH_MOON if args.mass_ratio is None
                                   else args.mass_ratio, mean_motion=args.mean_motion, circular=args.circular)
    except ValueError as err:
        raise UsageError(str(err)) from None
    if args.json:
        json.dump(record, out, default=float)
        out.write("\n")
        return 0
    sols = record.get("solutions", [])
    out.write(f"{'circular orbit' if args.circular else args.point}: {len(sols)} solution(s)\n")
    for i, item in enumerate(sols):
        q = item.get("quaternion_xyzw")
        k = item.get("rotor_momentum_nms")
        out.write(f"  #{i}: q = {np.round(q, 6).tolist()}  k = {np.round(k, 9).tolist()} N·m·s  "
                  f"torque residual {item.get('torque_residual_nm', float('nan')):.2e} N·m\n")
    return 0


def _add_stability(record: dict, sol: DimensionalSolution, damping: float,
                   attitude: np.ndarray | None) -> tuple[list[str], str]:
    """Stability of each isolated equilibrium and the nearest stable target, into ``record``."""
    from .advisor import nearest_stable
    from .stability import assess_batch

    dcms = sol.equilibria.dcm if sol.status is Status.ISOLATED else np.empty((0, 3, 3))
    batch = assess_batch(dcms, damping, inertia=sol.spacecraft.inertia, mean_motion=sol.mean_motion,
                         quadruples=sol.equilibria.quadruples)
    from .margins import equilibrium_margin

    for i, (item, res) in enumerate(zip(record["equilibria"], batch.results())):
        item["margin"] = equilibrium_margin(sol, i, damping, res.max_real_part).as_dict()
        item["stability"] = {
            "verdict": res.verdict.value,
            "max_real_part_per_s": res.max_real_part,
            "max_real_part_per_w0": res.max_real_part_normalized,
            "eigenvalues_per_w0": [[float(e.real), float(e.imag)] for e in res.eigenvalues_normalized],
            "charpoly_undamped": res.charpoly.tolist(),
        }
    reference = np.eye(3) if attitude is None else attitude
    index, angle = nearest_stable(dcms, batch.stable_mask, reference)
    record.update({"damping_nms": damping, "stable_count": int(batch.stable_mask.sum()),
                   "target_index": index, "target_angle_deg": None if index is None else math.degrees(angle),
                   "target_reference": "attitude" if attitude is not None else "identity"})
    if index is None:
        line = f"damping {damping:g} N·m·s: no asymptotically stable equilibrium — no target"
    else:
        line = (f"damping {damping:g} N·m·s: {record['stable_count']} asymptotically stable; target #{index}, "
                f"{math.degrees(angle):.3f}° from the {record['target_reference']}")
    return [v.value for v in batch.verdicts], line


def _emit(record: dict, out: TextIO, as_json: bool, eq: EquilibriumSet, header: str,
          verdicts: list[str] | None = None) -> None:
    if as_json:
        json.dump(record, out)
        out.write("\n")
    else:
        out.write(header + "\n")
        out.write(format_table(eq, verdicts) + "\n")


def equilibrium_record(eq: EquilibriumSet, quaternions: np.ndarray | None = None,
                       angles: np.ndarray | None = None) -> dict:
    """The JSON object of one solve: a, b, c, count and the equilibria with their attitudes."""
    q = eq.quaternions_xyzw if quaternions is None else quaternions
    pyr = eq.pitch_yaw_roll if angles is None else angles
    deg = np.degrees(pyr)
    return {
        "a": eq.a, "b": eq.b, "c": eq.c, "count": eq.count, "frame": eq.frame,
        "equilibria": [
            {"dcm": eq.dcm[i].tolist(), "quaternion_xyzw": q[i].tolist(),
             "pitch_yaw_roll_deg": deg[i].tolist(), "residual": float(eq.residual[i]),
             "degenerate": bool(eq.degenerate[i])}
            for i in range(eq.count)
        ],
    }


def dimensional_record(sol: DimensionalSolution) -> dict:
    eq = sol.equilibria
    record = equilibrium_record(eq)
    a, b, c = sol.abc if sol.abc is not None else (None, None, None)
    record.update({
        "a": a, "b": b, "c": c, "count": sol.count, "status": sol.status.value, "message": sol.message,
        "principal_moments": sol.spacecraft.principal_moments.tolist(),
        "body_from_principal": sol.spacecraft.body_from_principal.tolist(),
        "torque_body_nm": sol.torque_body.tolist(), "mean_motion": sol.mean_motion,
    })
    for item, res in zip(record["equilibria"], sol.torque_residual):
        item["torque_residual_nm"] = float(res)
    return record


def _dimensional_header(sol: DimensionalSolution) -> str:
    A, B, C = sol.spacecraft.principal_moments
    lines = [f"principal moments A, B, C = {A:.6g}, {B:.6g}, {C:.6g} kg·m²;  ω0 = {sol.mean_motion:.6g} rad/s"]
    if sol.abc is not None:
        lines.append("a = {:.6g}, b = {:.6g}, c = {:.6g}".format(*sol.abc))
    lines.append(f"{sol.status.value}: {sol.message}  (attitudes of the body frame)")
    return "\n".join(lines)


def format_table(eq: EquilibriumSet, verdicts: list[str] | None = None) -> str:
    """A readable table: quaternion, pitch/yaw/roll in degrees, residual, flags (degenerate, verdict)."""
    if eq.count == 0:
        return "no equilibria"
    q, deg = eq.quaternions_xyzw, np.degrees(eq.pitch_yaw_roll)
    rows = [f"{'#':>3}  {'qx':>9} {'qy':>9} {'qz':>9} {'qw':>9}   {'pitch':>8} {'yaw':>8} {'roll':>8}   {'residual':>9}  flag"]
    for i in range(eq.count):
        flag = " ".join(f for f in ("degenerate" if eq.degenerate[i] else "",
                                    verdicts[i] if verdicts and i < len(verdicts) else "") if f)
        rows.append(f"{i:>3}  {q[i, 0]:9.5f} {q[i, 1]:9.5f} {q[i, 2]:9.5f} {q[i, 3]:9.5f}   "
                    f"{deg[i, 0]:8.3f} {deg[i, 1]:8.3f} {deg[i, 2]:8.3f}   {eq.residual[i]:9.2e}  {flag}")
    return "\n".join(rows)


@dataclass
class _CsvRows:
    """Rows of an ``--abc-csv`` stream: the good ones as (line, (a, b, c)); each bad one is
    reported on stderr with its line number and counted (the good rows go on)."""

    bad: int = 0

    def read(self, stream: BinaryIO, err: TextIO) -> Iterator[tuple[int, tuple[float, float, float]]]:
        header: list[str] | None = None
        for line_no, raw in enumerate(stream, start=1):
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError as exc:
                self._bad(err, line_no, f"not UTF-8 text ({exc.reason} at byte {exc.start})")
                continue
            if line_no == 1:
                text = text.removeprefix("\ufeff")  # a byte-order mark is not part of the header
            if not text.strip():
                continue
            try:
                fields = next(csv.reader([text]))
            except csv.Error as exc:
                self._bad(err, line_no, f"not CSV ({exc})")
                continue
            if header is None:
                header = [f.strip().lower() for f in fields]
                if not {"a", "b", "c"} <= set(header):
                    raise UsageError(f"--abc-csv line {line_no}: the header must name the columns a,b,c "
                                     f"(got {fields})")
                continue
            if len(fields) != len(header):
                self._bad(err, line_no, f"{len(fields)} values for the {len(header)} columns {','.join(header)}")
                continue
            row = dict(zip(header, fields))
            try:
                values = tuple(float(row[k]) for k in ("a", "b", "c"))
            except ValueError:
                self._bad(err, line_no, f"a, b, c must be numbers, got {[row[k] for k in 'abc']}")
                continue
            if not all(math.isfinite(v) for v in values):
                self._bad(err, line_no, f"a, b, c must be finite, got {list(values)}")
                continue
            yield line_no, values  # type: ignore[misc]
        if header is None:
            raise UsageError("--abc-csv: no header line with columns a,b,c")

    def _bad(self, err: TextIO, line_no: int, reason: str) -> None:
        self.bad += 1
        err.write(f"sat-equilibria: --abc-csv line {line_no}: {reason}\n")


def _solve_csv(path: str, out: TextIO, jsonl: bool) -> int:
    """One result per good row, in order, written as the rows are read (chunks of CSV_CHUNK);
    exit code 2 at the end if any row was bad."""
    try:
        stream = sys.stdin.buffer if path == "-" else open(path, "rb")
    except OSError as err:
        raise UsageError(f"cannot read --abc-csv {path}: {err.strerror}") from None
    rows = _CsvRows()
    with stream:
        if not jsonl:
            out.write(f"{'line':>6} {'a':>12} {'b':>12} {'c':>12} {'count':>6}\n")
        chunk: list[EquilibriumSet] = []
        lines: list[int] = []
        for line, abc in rows.read(stream, sys.stderr):
            chunk.append(solve(*abc))
            lines.append(line)
            if len(chunk) == CSV_CHUNK:
                _write_chunk(chunk, lines, out, jsonl)
                chunk, lines = [], []
        _write_chunk(chunk, lines, out, jsonl)
    if rows.bad:
        out.flush()
        sys.stderr.write(f"sat-equilibria: error: --abc-csv: {rows.bad} bad row(s) (reported above by line); "
                         f"the good rows were answered\n")
        return 2
    return 0


def _write_chunk(chunk: list[EquilibriumSet], lines: list[int], out: TextIO, jsonl: bool) -> None:
    if not chunk:
        return
    if not jsonl:
        out.write("".join(f"{ln:>6} {e.a:12.6g} {e.b:12.6g} {e.c:12.6g} {e.count:>6}\n" for ln, e in zip(lines, chunk)))
        return
    dcm = np.concatenate([e.dcm for e in chunk])
    q, pyr = quaternions_xyzw(dcm), pitch_yaw_roll(dcm)
    start = 0
    parts = []
    for e in chunk:
        stop = start + e.count
        parts.append(json.dumps(equilibrium_record(e, q[start:stop], pyr[start:stop])))
        start = stop
    out.write("\n".join(parts) + "\n")


def default_config() -> Path:
    """config/microsat_500km.yaml of the source tree, or of the installed share directory."""
    name = "microsat_500km.yaml"
    for base in (Path(__file__).resolve().parents[1] / "config",
                 Path(sys.prefix) / "share" / "sat_equilibria_ros" / "config"):
        if (base / name).is_file():
            return base / name
    raise UsageError(f"cannot find the default parameter file {name}")


def _warn(text: str) -> None:
    sys.stderr.write(f"sat-equilibria: warning: {text}\n")


def _cmd_log(args: argparse.Namespace, out: TextIO) -> int:
    """replay / report / recover.  A file that is not a readable MCAP: one line and exit 2;
    undecodable messages (skipped): a warning and exit 1; a readable log with nothing to do
    (no advisor inputs), or one cut off: a warning."""
    paths = args.logs if hasattr(args, "logs") else [args.log]
    for p in paths:
        if not p.is_file():
            raise UsageError(f"no such log: {p}")
    try:
        return _run_log_command(args, paths, out)
    except LogError as err:
        raise UsageError(str(err)) from None
    except FileExistsError as err:
        raise UsageError(f"{err.filename} exists: give a new output path") from None


def _run_log_command(args: argparse.Namespace, paths: list[Path], out: TextIO) -> int:
    if args.command == "recover":
        from .bag import recover, scan

        before = scan(args.log)
        n = recover(args.log, args.out)
        out.write(f"{args.log}: {'complete' if before.complete else 'incomplete (' + before.reason + ')'}; "
                  f"recovered {n} messages into {args.out}\n")
        if n == 0:
            _warn(f"{args.log}: no message could be recovered")
        return 0
    if args.command == "report":
        from .report import summary_text, timeline, write_report

        tl = timeline(paths)
        write_report(paths, args.out, tl)
        out.write(summary_text(tl) + f"\nreport: {args.out} (summary: {args.out.with_suffix('.txt')})\n")
        return _log_verdict(tl.problems, sum(tl.inputs.values()), paths)
    from .replay import ReadProblems, publish, replay_offline

    if args.publish:
        if args.out is not None:
            raise UsageError("--publish and --out do not go together")
        if not args.rate > 0:
            raise UsageError("--rate must be positive")
        problems = ReadProblems()
        sent = publish(paths, rate=args.rate, namespace=args.namespace, log=lambda s: out.write(s + "\n"),
                       problems=problems)
        return _log_verdict(problems, sent, paths)
    report = replay_offline(paths, args.out)
    out.write(report.text() + "\n")
    return _log_verdict(report.problems, report.inputs, paths)


def _log_verdict(problems, inputs: int, paths: list[Path]) -> int:
    for text in problems.warnings():
        _warn(text)
    if inputs == 0:
        _warn(f"nothing to do: no advisor inputs (disturbance_torque, inertia, attitude, rotor_momentum) in "
              f"{', '.join(map(str, paths))}")
    return 1 if problems.undecodable else 0
