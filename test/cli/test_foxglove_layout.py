# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``sat-equilibria foxglove-layout`` (issue 20.5).

The layout for a namespace, the shipped config/foxglove_layout.json equal to the one generated for
the root namespace, and the diagnostics panel preselected on the advisor's classification status.
"""

from __future__ import annotations

import io
import json
from pathlib import Path

from msg_adapters.markers import VALUE_NAMES
import pytest
from sat_equilibria_ros.cli import main
from sat_equilibria_ros.cli.foxglove import layout, layout_json

SHIPPED = Path(__file__).resolve().parents[2] / 'config' / 'foxglove_layout.json'


def test_the_shipped_layout_is_the_generated_one_for_the_root_namespace():
    assert SHIPPED.read_text(encoding='utf-8') == layout_json('/'), (
        'regenerate: sat-equilibria foxglove-layout > config/foxglove_layout.json'
    )


def _topics(doc: dict) -> set[str]:
    panels = doc['configById']
    out = set(panels['3D!advice']['topics'])
    out |= {
        p['value'].split('.')[0]
        for k, v in panels.items()
        if k.startswith('Plot!')
        for p in v['paths']
    }
    out.add(panels['DiagnosticStatusPanel!advisor']['topicToRender'])
    return out


@pytest.mark.parametrize('given', ['/sat1', 'sat1', '/sat1/'])
def test_a_namespace_puts_every_topic_under_it_but_diagnostics(capsys, given):
    assert main(['foxglove-layout', '--namespace', given]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert _topics(doc) == {'/sat1/equilibria_markers', '/sat1/advice_values', '/diagnostics'}
    diag = doc['configById']['DiagnosticStatusPanel!advisor']
    # Foxglove's DiagnosticStatusPanel config: the status of this hardware id and name
    assert diag['selectedHardwareId'] == '/sat1/equilibrium_advisor'
    assert diag['selectedName'] == '/sat1/equilibrium_advisor: classification'
    for k, panel in doc['configById'].items():
        if k.startswith('Plot!'):
            for p in panel['paths']:  # each label is the value at that index of advice_values
                assert p['value'] == f'/sat1/advice_values.data[{VALUE_NAMES.index(p["label"])}]'


def test_the_root_layout_selects_the_root_advisor_and_a_hardware_id_can_be_given():
    root = layout('/')
    assert (
        root['configById']['DiagnosticStatusPanel!advisor']['selectedName']
        == '/equilibrium_advisor: classification'
    )
    assert _topics(root) == {'/equilibria_markers', '/advice_values', '/diagnostics'}
    named = layout('/sat1', hardware_id='microsat-A')['configById'][
        'DiagnosticStatusPanel!advisor'
    ]
    assert named['selectedHardwareId'] == 'microsat-A'
    assert named['selectedName'] == '/sat1/equilibrium_advisor: classification'


def test_a_namespace_that_is_not_one_is_refused_in_one_line():
    with pytest.raises(SystemExit) as exit_info:
        main(['foxglove-layout', '--namespace', '/a b'])
    assert exit_info.value.code == 2


def test_the_layout_goes_to_the_output_given():
    out = io.StringIO()
    from argparse import Namespace

    from sat_equilibria_ros.cli import foxglove

    assert (
        foxglove.run(Namespace(namespace='/', hardware_id='', orbital_frame='orbital'), out) == 0
    )
    assert out.getvalue() == SHIPPED.read_text(encoding='utf-8')
