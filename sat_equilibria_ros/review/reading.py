# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The advisor's topics in a recorded log.

Which messages are its inputs and outputs, and the parameters it recorded at start.
"""

from __future__ import annotations

from collections.abc import Iterable
import json
from pathlib import Path

from ..advisor.parameters import (
    CLOCK_JUMPS_METADATA,
    DECIDED_AT_PUBLISH,
    defaults,
    PARAMETERS_METADATA,
)
from ..errors import LogError
from ..logs.bag import BagMessage, read_metadata
from ..logs.reading import read_logs, ReadProblems

INPUTS = ('disturbance_torque', 'inertia', 'attitude', 'rotor_momentum')
OUTPUTS = ('target_attitude', 'equilibria', 'classification')
#: topic leaf → the message type the advisor uses on it (a log may hold other nodes' topics)
ADVISOR_TYPES = {
    'disturbance_torque': 'geometry_msgs/msg/Vector3Stamped',
    'inertia': 'geometry_msgs/msg/InertiaStamped',
    'attitude': 'geometry_msgs/msg/QuaternionStamped',
    'rotor_momentum': 'geometry_msgs/msg/Vector3Stamped',
    'target_attitude': 'geometry_msgs/msg/QuaternionStamped',
    'equilibria': 'geometry_msgs/msg/PoseArray',
    'classification': 'diagnostic_msgs/msg/DiagnosticStatus',
}
PARAMETER_EVENT_TYPE = 'rcl_interfaces/msg/ParameterEvent'
#: the type of the node's record of a clock jump (``advisor.parameters.CLOCK_JUMPS_TOPIC``)
CLOCK_TYPE = 'rosgraph_msgs/msg/Clock'


def advisor_kind(
    m: BagMessage, names: Iterable[str], problems: ReadProblems | None = None
) -> str | None:
    """
    Return the advisor topic a recorded message is on.

    That is its topic's last name, if one of ``names``, with the advisor's type on it; a message
    on such a name with another type is noted in ``problems`` and is not the advisor's.
    """
    leaf = leaf_kind(m.topic, names)
    if leaf is None or m.msg is None:
        return None
    if m.type_name != ADVISOR_TYPES[leaf]:
        if problems is not None:
            problems.foreign.append(f'{m.topic} carries {m.type_name}, not {ADVISOR_TYPES[leaf]}')
        return None
    return leaf


def leaf_kind(topic: str, names: Iterable[str]) -> str | None:
    """Return the last name of ``topic`` if it is one of ``names`` (namespaces, remaps aside)."""
    leaf = topic.rsplit('/', 1)[-1]
    return leaf if leaf in names else None


#: the node's own keys in its recorded parameters (beside the parameters)
_RECORDED_KEYS = ('__node', '__managed', DECIDED_AT_PUBLISH, CLOCK_JUMPS_METADATA)


def recorded_parameters(files: list[Path]) -> dict[str, object]:
    """
    Return the node's parameters recorded at start (defaults for anything missing).

    ``LogError`` for recorded values that are not JSON or not of the parameter's type.
    """
    params: dict[str, object] = dict(defaults())
    meta = read_metadata(files[0]).get(PARAMETERS_METADATA, {})
    for key, text in meta.items():
        if key not in params and key not in _RECORDED_KEYS:
            continue  # a parameter this version does not have
        try:
            value = json.loads(text)
        except ValueError:
            raise LogError(
                f'{files[0]}: recorded parameter {key} is not JSON: {text[:80]!r}'
            ) from None
        want = bool if key in ('__managed', DECIDED_AT_PUBLISH) else type(params.get(key, ''))
        if want is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, want):
            raise LogError(
                f'{files[0]}: recorded parameter {key} = {value!r} is not a {want.__name__}'
            )
        params[key] = value
    return params


__all__ = [
    'ADVISOR_TYPES',
    'INPUTS',
    'OUTPUTS',
    'PARAMETER_EVENT_TYPE',
    'ReadProblems',
    'advisor_kind',
    'leaf_kind',
    'read_logs',
    'recorded_parameters',
]
