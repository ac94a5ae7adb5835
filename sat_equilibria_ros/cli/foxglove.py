# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``sat-equilibria foxglove-layout``: a Foxglove layout for the advisor in a namespace.

    sat-equilibria foxglove-layout --namespace /sat1 > layout.json

prints the layout (Foxglove: Layouts → Import from file) of config/foxglove_layout.json, which
is this command's output for the root namespace (a test keeps them equal): the markers in 3D
in the orbital frame, the dimensionless torque, the equilibrium counts and the attitude to the
target plotted from ``advice_values`` (by their names in ``msg_adapters.markers.VALUE_NAMES``),
and the diagnostics panel on /diagnostics preselected on the advisor's classification
(``selectedHardwareId`` / ``selectedName``: the status ``<node>: classification`` of hardware
id ``diagnostics.hardware_id``, by default the node's full name).
"""

from __future__ import annotations

import argparse
import json
import re
from typing import Any, TextIO

from ..errors import UsageError

#: the orbital frame of the shipped parameter file (``orbital_frame_id``)
ORBITAL_FRAME = 'orbital'
_NAMESPACE = re.compile(r'(/[A-Za-z_][A-Za-z0-9_]*)*')


def add_arguments(sub) -> None:
    f = sub.add_parser(
        'foxglove-layout',
        help='print a Foxglove layout (JSON) for the advisor in a namespace',
        description="Prints the Foxglove layout for the advisor's topics under NAMESPACE "
        '(config/foxglove_layout.json is the one for the root namespace).',
    )
    f.add_argument(
        '--namespace', default='/', help="the advisor's namespace, e.g. /sat1 (default /)"
    )
    f.add_argument(
        '--hardware-id',
        default='',
        help="the advisor's diagnostics.hardware_id if set (default: the node's full name)",
    )
    f.add_argument(
        '--orbital-frame',
        default=ORBITAL_FRAME,
        help=f'orbital_frame_id (default {ORBITAL_FRAME})',
    )


def normalized_namespace(namespace: str) -> str:
    """
    Return the normalized form of a ROS namespace.

    '' for the root; '/sat1' for 'sat1', '/sat1' or '/sat1/'; UsageError if not a ROS namespace.
    """
    ns = '/' + namespace.strip().strip('/') if namespace.strip().strip('/') else ''
    if not _NAMESPACE.fullmatch(ns):
        raise UsageError(f'--namespace {namespace!r} is not a ROS namespace (e.g. /sat1)')
    return ns


def layout(
    namespace: str = '/', hardware_id: str = '', orbital_frame: str = ORBITAL_FRAME
) -> dict[str, Any]:
    """Return the layout as a JSON-ready dict."""
    from msg_adapters.markers import VALUE_NAMES

    from ..advisor.parameters import NODE_NAME

    if not orbital_frame.strip():
        raise UsageError('--orbital-frame must not be empty')
    ns = normalized_namespace(namespace)
    node = f'{ns}/{NODE_NAME}'

    def plot(title: str, names: tuple[str, ...]) -> dict[str, Any]:
        return {
            'foxglovePanelTitle': title,
            'paths': [
                {
                    'value': f'{ns}/advice_values.data[{VALUE_NAMES.index(n)}]',
                    'label': n,
                    'enabled': True,
                    'timestampMethod': 'receiveTime',
                }
                for n in names
            ],
            'showLegend': True,
            'legendDisplay': 'floating',
            'xAxisVal': 'timestamp',
        }

    return {
        'configById': {
            '3D!advice': {
                'foxglovePanelTitle': 'Equilibria in the orbital frame'
                ' (target large, at the origin)',
                'followTf': orbital_frame,
                'followMode': 'follow-none',
                'cameraState': {
                    'perspective': True,
                    'distance': 14,
                    'phi': 60,
                    'thetaOffset': 45,
                    'target': [0, 0, 0],
                    'targetOffset': [0, 0, 0],
                    'targetOrientation': [0, 0, 0, 1],
                    'fovy': 45,
                    'near': 0.1,
                    'far': 500,
                },
                'scene': {'enableStats': False},
                'topics': {f'{ns}/equilibria_markers': {'visible': True}},
                'layers': {
                    'grid': {
                        'layerId': 'foxglove.Grid',
                        'instanceId': 'grid',
                        'label': 'Orbit plane (orbital X-Z)',
                        'visible': True,
                        'frameId': orbital_frame,
                        'size': 12,
                        'divisions': 12,
                        'lineWidth': 1,
                        'color': '#248eff',
                        'position': [0, 0, 0],
                        'rotation': [90, 0, 0],
                        'order': 1,
                    }
                },
            },
            'Plot!abc': plot('Dimensionless torque a, b, c', ('a', 'b', 'c')),
            'Plot!count': plot(
                'Equilibria: all and asymptotically stable', ('equilibria_count', 'stable_count')
            ),
            'Plot!angle': plot('Attitude to the target, deg', ('target_angle_deg',)),
            'DiagnosticStatusPanel!advisor': {
                # (absolute: the advisor publishes /diagnostics in any namespace)
                'topicToRender': '/diagnostics',
                'selectedHardwareId': hardware_id or node,
                'selectedName': f'{node}: classification',
                'collapsedSections': [],
            },
        },
        'globalVariables': {},
        'userNodes': {},
        'linkedGlobalVariables': [],
        'playbackConfig': {'speed': 1},
        'layout': {
            'first': '3D!advice',
            'second': {
                'first': {
                    'first': 'Plot!abc',
                    'second': 'Plot!count',
                    'direction': 'column',
                    'splitPercentage': 50,
                },
                'second': {
                    'first': 'Plot!angle',
                    'second': 'DiagnosticStatusPanel!advisor',
                    'direction': 'column',
                    'splitPercentage': 50,
                },
                'direction': 'column',
                'splitPercentage': 55,
            },
            'direction': 'row',
            'splitPercentage': 55,
        },
    }


def layout_json(
    namespace: str = '/', hardware_id: str = '', orbital_frame: str = ORBITAL_FRAME
) -> str:
    """Return the layout as config/foxglove_layout.json holds it (2-space indent, end newline)."""
    return (
        json.dumps(layout(namespace, hardware_id, orbital_frame), indent=2, ensure_ascii=False)
        + '\n'
    )


def run(args: argparse.Namespace, out: TextIO) -> int:
    out.write(layout_json(args.namespace, args.hardware_id, args.orbital_frame))
    return 0
