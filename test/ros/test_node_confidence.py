# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 12.6.

With the inputs' uncertainty set, the classification carries p_region, p_target_stable and
margin_sigma — the numbers an offline Monte Carlo of the core gives for the same model and seed —,
WARNs when p_target_stable is low, says when the time budget cut the run short, shows nothing
without uncertainty, and the values are recorded and replayed.
"""

from __future__ import annotations

import math

from msg_adapters.markers import VALUE_NAMES
import numpy as np
import pytest
from rclpy.parameter import Parameter
from sat_equilibria_ros.core.model import Spacecraft
from sat_equilibria_ros.core.uncertainty.margin import fold_margin_sigma
from sat_equilibria_ros.core.uncertainty.model import UncertaintyModel
from sat_equilibria_ros.core.uncertainty.run import make_job, monte_carlo
from sat_equilibria_ros.logs.bag import read_messages
from sat_equilibria_ros.review.replay import replay_offline

from .test_node import DAMPING, J, T, values, W0
from ..ros_harness import Harness

SIGMA = {
    'uncertainty.torque_sigma_x_nm': 1e-6,
    'uncertainty.torque_sigma_y_nm': 1e-6,
    'uncertainty.torque_sigma_z_nm': 1e-6,
    'uncertainty.moment_rel_sigma': 0.002,
    'uncertainty.misalignment_sigma_deg': 0.2,
    'uncertainty.samples': 1500,
    'uncertainty.seed': 7,
    'uncertainty.budget_ms': 20_000.0,
}


def classified(h: Harness) -> dict[str, str]:
    assert h.spin_until(
        lambda: any(values(s).get('p_region') for s in h.received['classification']), timeout=20
    )
    return values([s for s in h.received['classification'] if values(s).get('p_region')][-1])


def test_the_classification_carries_the_offline_monte_carlo_numbers(tmp_path):
    h = Harness(
        {'damping': DAMPING, **SIGMA, 'mcap.enabled': True, 'mcap.path': str(tmp_path / 'c')}
    )
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        v = classified(h)
        target = h.node.last_advice.dcm[h.node.last_advice.target_index]
    finally:
        h.close()
    model = UncertaintyModel(
        Spacecraft(J).inertia,
        T,
        W0,
        torque_cov_nm2=np.eye(3) * 1e-12,
        moment_rel_sigma=0.002,
        misalignment_sigma_rad=math.radians(0.2),
        damping=DAMPING,
    )
    # independent path: the core's own run (same seed, the node's chunks of 250), its report
    tally, rep = monte_carlo(make_job(model, 1500, seed=7, target_dcm=target, chunk=250))
    assert v['uncertainty_samples'] == '1500' and v['uncertainty_partial'] == 'false'
    assert float(v['p_region']) == pytest.approx(rep['p_region']['p'], abs=1e-6)
    assert float(v['p_region_low']) == pytest.approx(rep['p_region']['low'], abs=1e-6)
    assert float(v['p_target_stable']) == pytest.approx(rep['p_target_stable']['p'], abs=1e-6)
    assert float(v['margin_sigma']) == pytest.approx(fold_margin_sigma(model), rel=1e-6)
    assert 0.0 < float(v['p_target_stable']) < 1.0
    # recorded, with the plotted values, and replayed to the same numbers
    files = sorted((tmp_path / 'c').glob('*.mcap'))
    rec = [m.msg for f in files for m in read_messages(f) if m.topic == '/classification']
    assert any(values(s).get('p_target_stable') == v['p_target_stable'] for s in rec)
    plotted = [
        dict(zip(VALUE_NAMES, m.msg.data))
        for f in files
        for m in read_messages(f)
        if m.topic == '/advice_values'
    ][-1]
    assert plotted['p_target_stable'] == pytest.approx(float(v['p_target_stable']), abs=1e-6)
    report = replay_offline(files, tmp_path / 'replayed')
    again = [
        m.msg for f in report.out_files for m in read_messages(f) if m.topic == '/classification'
    ]
    assert values(again[-1])['p_target_stable'] == v['p_target_stable']


def test_a_low_probability_of_staying_stable_is_a_warning():
    h = Harness(
        {
            'damping': DAMPING,
            **SIGMA,
            'uncertainty.torque_sigma_x_nm': 4e-6,
            'uncertainty.samples': 500,
            'uncertainty.warn_below': 0.999,
        }
    )
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        v = classified(h)
        status = [s for s in h.received['classification'] if values(s).get('p_region')][-1]
        p = float(v['p_target_stable'])
        assert p < 0.999 and float(v['p_target_stable_low']) <= p <= float(
            v['p_target_stable_high']
        )
        assert (
            status.level == b'\x01' and 'P(target stays asymptotically stable)' in status.message
        )
        # the target itself is still given: the warning qualifies it
        assert v['target_index'] != ''
    finally:
        h.close()


def test_the_budget_cuts_the_run_short_and_says_so():
    h = Harness(
        {
            'damping': DAMPING,
            **SIGMA,
            'uncertainty.samples': 1_000_000,
            'uncertainty.budget_ms': 1.0,
        }
    )
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        v = classified(h)
        assert (
            v['uncertainty_partial'] == 'true' and 250 <= int(v['uncertainty_samples']) < 1_000_000
        )
    finally:
        h.close()


def test_without_uncertainty_there_is_no_probability_and_it_can_be_switched_on():
    h = Harness({'damping': DAMPING, 'max_rate_hz': 1000.0})
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: h.received['classification'])
        assert values(h.received['classification'][-1])['p_region'] == ''
        assert h.node.set_parameters([Parameter('uncertainty.torque_sigma_x_nm', value=1e-6)])[
            0
        ].successful
        v = classified(h)
        assert 0.0 < float(v['p_region']) <= 1.0
        assert (
            h.node.set_parameters([Parameter('uncertainty.samples', value=5)])[0].successful
            is False
        )  # < 10
    finally:
        h.close()


def test_an_input_during_the_monte_carlo_is_answered_before_it_ends():
    """
    The Monte Carlo runs a step per executor turn.

    A new torque gets its target while the previous advice's confidence is still being computed
    (200,000 samples: seconds).
    """
    h = Harness(
        {'damping': DAMPING, **SIGMA, 'uncertainty.samples': 200_000, 'max_rate_hz': 1000.0}
    )
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(
            lambda: h.received['target_attitude'] and h.node._confidence_job is not None
        )
        n = len(h.received['target_attitude'])
        h.send_torque(T * 1.001, 3.0)
        assert h.spin_until(lambda: len(h.received['target_attitude']) > n)
        assert h.received['target_attitude'][-1].header.stamp.sec == 3
        # the target did not wait for the confidence: none published yet when it came
        assert not any(values(s).get('p_region') for s in h.received['classification'])
        # (the new decision's follow-up reaches its Monte Carlo after its margins and forecast:
        # waited for, not sampled at the moment the target came)
        assert h.spin_until(lambda: h.node._confidence_job is not None)
    finally:
        h.close()
