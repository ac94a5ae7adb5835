# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Issue 17 item 4.

An infinite number is written the same way in every output of the node — ``inf`` in the
classification's key/values (strings), IEEE inf in ``advice_values``; ``""`` and NaN only for "no
value".
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest
from sat_equilibria_ros.advisor.confidence import Confidence, number_text


def test_number_text_keeps_inf_apart_from_none():
    assert number_text(math.inf) == 'inf' and number_text(-math.inf) == '-inf'
    assert number_text(math.nan) == ''
    assert number_text(1.5) == '1.5'
    assert float(number_text(math.inf)) == math.inf


def _confidence(margin_sigma: float) -> Confidence:
    return Confidence(
        p_region=(1.0, 0.998, 1.0),
        p_target_stable=(1.0, 0.998, 1.0),
        margin_sigma=margin_sigma,
        samples=2000,
        usable=2000,
        elapsed_ms=3.0,
        partial=False,
    )


def test_an_infinite_margin_is_inf_in_the_classification_and_in_advice_values():
    values = _confidence(math.inf).values()
    assert values['margin_sigma'] == 'inf'  # was "": read as "no value"
    assert _confidence(math.nan).values()['margin_sigma'] == ''
    pytest.importorskip('std_msgs')
    try:  # (every outbound message is built in msg_adapters; the markers lived in ros/ before)
        from msg_adapters.markers import advice_values, VALUE_NAMES
    except ImportError:
        from sat_equilibria_ros.ros.markers import advice_values, VALUE_NAMES

    advice = SimpleNamespace(
        solution=SimpleNamespace(abc=(0.1, 0.2, 0.3), count=24),
        stable_count=2,
        undecided_count=0,
        target_index=0,
        target_angle_deg=1.0,
        boundary_distance=0.5,
        margin=None,
        level=0,
        confidence=_confidence(math.inf),
    )
    data = list(advice_values(advice).data)
    number = data[VALUE_NAMES.index('margin_sigma')]
    assert number == math.inf == float(values['margin_sigma'])
