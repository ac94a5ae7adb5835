# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The advice in 3D and as numbers.

``equilibria_markers`` (visualization_msgs/MarkerArray) for RViz and Foxglove, and
``advice_values`` (std_msgs/Float64MultiArray) for plots.

Markers, all in ``orbital_frame_id`` (orbital frame: X along-track, Y orbit normal, Z
radial; metres are nominal display units): every equilibrium is drawn as the three body
axes it takes (arrows x red, y green, z blue, i.e. the columns of its DCM, since
v_orbital = R · v_body) at a slot on a ring in the orbital X–Z plane around the origin, with
a sphere coloured by its verdict (green asymptotically stable, amber marginal, red
unstable, grey undecided) and a text ``#i``; the target is drawn again, larger, at the origin
with a white ``TARGET #i``.  Each array starts with a DELETEALL, so a smaller set leaves
nothing stale.
"""

from __future__ import annotations

import math
from typing import Protocol, SupportsInt, TYPE_CHECKING

from builtin_interfaces.msg import Duration
from geometry_msgs.msg import Point, Pose, Quaternion, Vector3
import numpy as np
from sat_equilibria_ros.core.stability import Verdict
from std_msgs.msg import ColorRGBA, Float64MultiArray, MultiArrayDimension
from visualization_msgs.msg import Marker, MarkerArray

from . import ns_to_stamp

if TYPE_CHECKING:
    from sat_equilibria_ros.core.margins import Margin
    from sat_equilibria_ros.core.solve import EquilibriumSolution
    from sat_equilibria_ros.core.stability import StabilityBatch


class Advice(Protocol):
    """
    What the markers and values read of an advice.

    The advice is an ``advisor.engine.Advice``, which this package does not import: it takes
    the loop's event types only.
    """

    @property
    def solution(self) -> EquilibriumSolution: ...
    @property
    def dcm(self) -> np.ndarray: ...
    @property
    def stability(self) -> StabilityBatch: ...
    @property
    def target_index(self) -> int | None: ...
    @property
    def target_angle_deg(self) -> float | None: ...
    @property
    def boundary_distance(self) -> float: ...
    @property
    def margin(self) -> Margin | None: ...
    @property
    def level(self) -> SupportsInt: ...
    @property
    def stable_count(self) -> int: ...


#: radius of the ring of equilibria and the length of an axis arrow (display units)
RING_RADIUS = 4.0
ARROW = 0.8
TARGET_SCALE = 2.0
VERDICT_COLOURS = {
    Verdict.ASYMPTOTICALLY_STABLE: (0.1, 0.8, 0.2),
    Verdict.MARGINAL: (1.0, 0.7, 0.0),
    Verdict.UNSTABLE: (0.9, 0.1, 0.1),
    Verdict.UNDECIDED: (0.6, 0.6, 0.6),
}
AXIS_COLOURS = ((0.9, 0.2, 0.2), (0.2, 0.8, 0.2), (0.2, 0.4, 1.0))
#: the entries of ``advice_values.data``, in order (its layout's dim label lists them too)
VALUE_NAMES = (
    'a',
    'b',
    'c',
    'equilibria_count',
    'stable_count',
    'target_index',
    'target_angle_deg',
    'boundary_distance',
    'margin_nm',
    'level',
    'p_target_stable',
    'margin_sigma',
    'time_to_target_loss_s',
    'time_to_region_change_s',
)


def _colour(rgb, alpha: float = 1.0) -> ColorRGBA:
    return ColorRGBA(r=float(rgb[0]), g=float(rgb[1]), b=float(rgb[2]), a=float(alpha))


def _marker(
    kind: int,
    ns: str,
    ident: int,
    frame: str,
    stamp,
    pose: Pose,
    scale: Vector3,
    colour: ColorRGBA,
    **kw,
) -> Marker:
    m = Marker(
        type=kind,
        ns=ns,
        id=ident,
        action=Marker.ADD,
        pose=pose,
        scale=scale,
        color=colour,
        lifetime=Duration(),
        frame_locked=False,
        **kw,
    )
    m.header.frame_id, m.header.stamp = frame, stamp
    return m


def _axes(
    ns: str,
    base_id: int,
    frame: str,
    stamp,
    origin: np.ndarray,
    dcm: np.ndarray,
    length: float,
    alpha: float,
) -> list[Marker]:
    out = []
    for k in range(3):
        tip = origin + length * dcm[:, k]  # body axis k in orbital components: column k of R
        out.append(
            _marker(
                Marker.ARROW,
                ns,
                base_id + k,
                frame,
                stamp,
                Pose(orientation=Quaternion(w=1.0)),
                Vector3(x=0.06 * length, y=0.12 * length, z=0.15 * length),
                _colour(AXIS_COLOURS[k], alpha),
                points=[
                    Point(x=float(origin[0]), y=float(origin[1]), z=float(origin[2])),
                    Point(x=float(tip[0]), y=float(tip[1]), z=float(tip[2])),
                ],
            )
        )
    return out


def ring_position(i: int, n: int) -> np.ndarray:
    """Slot i of n on the ring in the orbital X–Z plane."""
    phi = 2.0 * math.pi * i / max(n, 1)
    return np.array([RING_RADIUS * math.cos(phi), 0.0, RING_RADIUS * math.sin(phi)])


def equilibria_markers(advice: Advice, stamp_ns: int, frame: str) -> MarkerArray:
    """Return the MarkerArray of an ``advisor.engine.Advice`` (module docstring)."""
    stamp = ns_to_stamp(stamp_ns)
    clear = Marker(action=Marker.DELETEALL)
    clear.header.frame_id, clear.header.stamp = frame, stamp
    markers = [clear]
    dcms = np.asarray(advice.dcm)
    n = len(dcms)
    verdicts = advice.stability.verdicts
    for i in range(n):
        p = ring_position(i, n)
        colour = VERDICT_COLOURS[verdicts[i]]
        stable = verdicts[i] is Verdict.ASYMPTOTICALLY_STABLE
        markers += _axes(
            'equilibria', 10 * i, frame, stamp, p, dcms[i], ARROW, 1.0 if stable else 0.45
        )
        sphere = Pose(
            position=Point(x=float(p[0]), y=float(p[1]), z=float(p[2])),
            orientation=Quaternion(w=1.0),
        )
        markers.append(
            _marker(
                Marker.SPHERE,
                'verdicts',
                i,
                frame,
                stamp,
                sphere,
                Vector3(x=0.25, y=0.25, z=0.25),
                _colour(colour),
            )
        )
        label = Pose(
            position=Point(x=float(p[0]), y=float(p[1]), z=float(p[2]) + 1.1),
            orientation=Quaternion(w=1.0),
        )
        markers.append(
            _marker(
                Marker.TEXT_VIEW_FACING,
                'labels',
                i,
                frame,
                stamp,
                label,
                Vector3(z=0.35),
                _colour(colour),
                text=f'#{i} {verdicts[i].value.replace("_", " ")}',
            )
        )
    if advice.target_index is not None:
        t = advice.target_index
        markers += _axes('target', 0, frame, stamp, np.zeros(3), dcms[t], TARGET_SCALE, 1.0)
        label = Pose(position=Point(z=TARGET_SCALE + 0.6), orientation=Quaternion(w=1.0))
        markers.append(
            _marker(
                Marker.TEXT_VIEW_FACING,
                'target_label',
                0,
                frame,
                stamp,
                label,
                Vector3(z=0.5),
                _colour((1.0, 1.0, 1.0)),
                text=_target_text(advice, t),
            )
        )
    return MarkerArray(markers=markers)


def _target_text(advice: Advice, index: int) -> str:
    """``TARGET #i``, and the lead time when there is one (``advisor.lead_time``)."""
    fc = getattr(advice, 'forecast', None)
    label = fc.label() if fc is not None else ''
    return f'TARGET #{index}' + (f' — {label}' if label else '')


def advice_values(advice: Advice) -> Float64MultiArray:
    """Return the classification's numbers (``VALUE_NAMES``; NaN where there is none) for plots."""
    abc = getattr(advice.solution, 'abc', None) or (math.nan, math.nan, math.nan)
    margin = advice.margin.margin_nm if advice.margin is not None else math.nan
    data = [
        float(abc[0]),
        float(abc[1]),
        float(abc[2]),
        float(advice.solution.count),
        float(advice.stable_count),
        math.nan if advice.target_index is None else float(advice.target_index),
        math.nan if advice.target_angle_deg is None else float(advice.target_angle_deg),
        float(advice.boundary_distance),
        float(margin),
        float(int(advice.level)),
    ]
    conf = getattr(advice, 'confidence', None)
    p_stable = (
        conf.p_target_stable[0]
        if conf is not None and conf.p_target_stable is not None
        else math.nan
    )
    data += [float(p_stable), float(conf.margin_sigma) if conf is not None else math.nan]
    fc = getattr(advice, 'forecast', None)
    data += [
        _or_nan(None if fc is None else fc.time_to_target_loss_s),
        _or_nan(None if fc is None else fc.time_to_region_change_s),
    ]
    msg = Float64MultiArray(data=data)
    msg.layout.dim = [
        MultiArrayDimension(label=','.join(VALUE_NAMES), size=len(data), stride=len(data))
    ]
    return msg


def _or_nan(v: float | None) -> float:
    """Return a lead time for plotting: NaN for none within the horizon."""
    return math.nan if v is None else float(v)


def withdrawn_markers(stamp_ns: int, frame: str, reason: str) -> MarkerArray:
    """
    Return what a withdrawal shows (it replaces the latched advice).

    DELETEALL, then a text ``NO TARGET`` and the reason at the origin; no equilibrium, no
    highlighted target.
    """
    stamp = ns_to_stamp(stamp_ns)
    clear = Marker(action=Marker.DELETEALL)
    clear.header.frame_id, clear.header.stamp = frame, stamp
    label = Pose(position=Point(z=0.6), orientation=Quaternion(w=1.0))
    text = _marker(
        Marker.TEXT_VIEW_FACING,
        'target_label',
        0,
        frame,
        stamp,
        label,
        Vector3(z=0.5),
        _colour((1.0, 0.3, 0.3)),
        text=f'NO TARGET: {reason[:120]}',
    )
    return MarkerArray(markers=[clear, text])


def withdrawn_values(values: dict[str, str], level: int) -> Float64MultiArray:
    """
    ``advice_values`` of a withdrawal.

    The target's entries NaN, the level the withdrawal's; a, b, c and the counts as the
    withdrawal's classification states them (NaN if it does not).
    """

    def num(key: str) -> float:
        try:
            return float(values.get(key, 'nan') or 'nan')
        except ValueError:
            return math.nan

    data = [
        num('a'),
        num('b'),
        num('c'),
        num('equilibria_count'),
        num('stable_count'),
        math.nan,
        math.nan,
        num('boundary_distance'),
        math.nan,
        float(level),
        math.nan,
        num('margin_sigma'),
        math.nan,
        num('time_to_region_change_s'),
    ]
    msg = Float64MultiArray(data=data)
    msg.layout.dim = [
        MultiArrayDimension(label=','.join(VALUE_NAMES), size=len(data), stride=len(data))
    ]
    return msg


__all__ = [
    'VALUE_NAMES',
    'advice_values',
    'equilibria_markers',
    'ring_position',
    'withdrawn_markers',
    'withdrawn_values',
]
