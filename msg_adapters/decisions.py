# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The loop's decisions as the messages the node publishes (the node and the replay share it).

``decision_messages`` returns (topic leaf, message) pairs in publication order:

* a ``Decision`` with advice: ``equilibria`` (PoseArray), ``target_attitude`` (the target or
  NO TARGET), ``classification`` (DiagnosticStatus), ``advice_values``;
* a withdrawal (``Decision.why`` ≠ ``advice``): ``target_attitude`` NO TARGET, its
  ``classification``, ``equilibria_markers`` (the NO TARGET picture), ``advice_values``;
* a ``ClassificationUpdate``: ``equilibria_markers`` (when the picture changed),
  ``classification``, ``advice_values``.

Frames: every pose and quaternion in ``frame_id`` (the orbital frame), Hamilton x y z w,
body → orbital; stamps = the newest input stamp the decision used.
"""

from __future__ import annotations

from typing import Any

from . import advice_to_msgs, classification_msg, target_msg
from .markers import advice_values, equilibria_markers, withdrawn_markers, withdrawn_values


def decision_messages(
    output: Any, frame_id: str, node_name: str, hardware_id: str | None = None
) -> list[tuple[str, Any]]:
    """
    (topic leaf, message) of one ``advisor.events`` output (module docstring).

    Other outputs (rejections, solver failures: statuses on /diagnostics) give nothing here.
    """
    from sat_equilibria_ros.advisor.events import ClassificationUpdate, Decision

    if isinstance(output, Decision):
        status = classification_msg(
            int(output.level), output.message, output.values, node_name, hardware_id
        )
        if output.why == 'advice' and output.advice is not None:
            poses, target, _ = advice_to_msgs(output.advice, output.stamp_ns, frame_id, node_name)
            return [
                ('equilibria', poses),
                ('target_attitude', target),
                ('classification', status),
                ('advice_values', advice_values(output.advice)),
            ]
        return [
            ('target_attitude', target_msg(None, output.stamp_ns, frame_id)),
            ('classification', status),
            ('equilibria_markers', withdrawn_markers(output.stamp_ns, frame_id, output.message)),
            ('advice_values', withdrawn_values(output.values, int(output.level))),
        ]
    if isinstance(output, ClassificationUpdate):
        status = classification_msg(
            int(output.level), output.message, output.values, node_name, hardware_id
        )
        out: list[tuple[str, Any]] = []
        if output.markers:
            out.append(
                (
                    'equilibria_markers',
                    equilibria_markers(output.advice, output.stamp_ns, frame_id),
                )
            )
        return out + [('classification', status), ('advice_values', advice_values(output.advice))]
    return []


__all__ = ['decision_messages']
