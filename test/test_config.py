# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The shipped files under config/.

The parameter file is usable by the advisor in any namespace, and the Foxglove layout shows what
the node publishes, where it publishes it.
"""

from __future__ import annotations

import json
from pathlib import Path
import re

from msg_adapters.markers import VALUE_NAMES
from sat_equilibria_ros.advisor.parameters import check_parameters, defaults
import yaml

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / 'config' / 'microsat_500km.yaml'
LAYOUT = ROOT / 'config' / 'foxglove_layout.json'


def flatten(d: dict, prefix: str = '') -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, f'{prefix}{k}.'))
        else:
            out[f'{prefix}{k}'] = v
    return out


def advisor_file_parameters() -> dict:
    return flatten(yaml.safe_load(CONFIG.read_text())['/**']['ros__parameters'])


def test_the_parameter_file_is_keyed_for_any_namespace_and_valid():
    params = advisor_file_parameters()
    unknown = set(params) - set(defaults())
    assert not unknown, f'not advisor parameters: {unknown}'
    check_parameters({**defaults(), **params})  # raises with the reason if unusable
    assert params['damping'] > 0  # with the shipped file the advisor has a stable target to give


def _panels(layout: dict):
    node = layout['layout']
    stack = [node]
    while stack:
        n = stack.pop()
        if isinstance(n, str):
            yield n
        else:
            stack += [n['first'], n['second']]


def test_the_foxglove_layout_shows_the_markers_on_the_orbital_frame_and_plots_the_values():
    layout = json.loads(LAYOUT.read_text())
    panels = set(_panels(layout))
    assert panels == set(layout['configById']), (
        'every panel in the tree is configured, and only those'
    )
    three_d = [layout['configById'][p] for p in panels if p.startswith('3D!')]
    assert len(three_d) == 1
    orbital = advisor_file_parameters()['orbital_frame_id']
    assert three_d[0]['followTf'] == orbital
    assert three_d[0]['topics']['/equilibria_markers']['visible'] is True
    plotted = {}
    for p in panels:
        if p.startswith('Plot!'):
            for path in layout['configById'][p]['paths']:
                m = re.fullmatch(r'/advice_values\.data\[(\d+)\]', path['value'])
                assert m, path['value']
                plotted[path['label']] = int(m.group(1))
    # each label is the value at that index of advice_values (markers.VALUE_NAMES)
    assert all(VALUE_NAMES[i] == label for label, i in plotted.items())
    assert {'a', 'b', 'c', 'equilibria_count', 'target_angle_deg'} <= set(plotted)
    assert any(p.startswith('DiagnosticStatusPanel!') for p in panels)
