# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Bags as rosbag2 writes them (issue 20.2).

An input's ``offered_qos_profiles`` are what its publishers offered (not the advisor's best-effort
subscription), in the MCAP channel and in metadata.yaml alike (``bagdir.write_metadata`` rebuilds
the same), so that ``ros2 bag play`` — ``Rosbag2QoS::adapt_offer_to_recorded_offers`` — offers a
reliable publisher's profile again.
"""

from __future__ import annotations

import numpy as np
from sat_equilibria_ros.logs import bagdir
from sat_equilibria_ros.logs.bag import list_topics
from sat_equilibria_ros.ros.qos import INPUT_QOS
import yaml

from ..ros_harness import Harness

J = np.array([[10.2, 0.05, -0.03], [0.05, 11.5, 0.02], [-0.03, 0.02, 1.8]])
T = np.array([-3.6e-6, 2.0e-7, 1.0e-8])

COMPATIBILITY = (
    'reliability',
    'durability',
    'deadline',
    'liveliness',
    'liveliness_lease_duration',
)


def played_offer(profiles: list[dict]) -> dict | None:
    """
    rosbag2 Jazzy's player.

    The recorded offers' common profile when they agree on every compatibility policy (history and
    lifespan excluded), else its default (None here).
    """
    if not profiles:
        return None
    first = profiles[0]
    return first if all(all(p[k] == first[k] for k in COMPATIBILITY) for p in profiles) else None


def topics_of(meta_path) -> dict[str, dict]:
    info = yaml.safe_load(meta_path.read_text())['rosbag2_bagfile_information']
    return {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}


def test_a_reliable_publisher_is_recorded_reliable_in_the_channel_and_metadata(tmp_path):
    assert INPUT_QOS.reliability.short_key == 'best_effort'  # what the advisor subscribes with
    bag = tmp_path / 'bag'
    h = Harness({'damping': 5e-3, 'mcap.enabled': True, 'mcap.path': str(bag)})
    try:
        h.send_inertia(J, 1.0)
        h.send_torque(T, 2.0)
        assert h.spin_until(lambda: h.received['target_attitude'], timeout=15)
    finally:
        h.close()
    files = bagdir.bag_files(bag)
    assert files
    channels = {t.topic: t for f in files for t in list_topics(f)}
    for topic in ('/disturbance_torque', '/inertia'):
        offered = yaml.safe_load(channels[topic].metadata['offered_qos_profiles'])
        assert [p['reliability'] for p in offered] == ['reliable'], (
            offered
        )  # the harness's publisher
        assert offered[0]['durability'] == 'volatile'
        assert played_offer(offered)['reliability'] == 'reliable'
    recorded = topics_of(bag / 'metadata.yaml')
    for topic in ('/disturbance_torque', '/inertia'):
        offered = recorded[topic]['topic_metadata']['offered_qos_profiles']
        assert [p['reliability'] for p in offered] == ['reliable']
    # a topic nobody published: no offer (rosbag2's player then uses its default, reliable)
    assert recorded['/rotor_momentum']['topic_metadata']['offered_qos_profiles'] == []
    # outputs: the advisor's own publishers' profiles (latched)
    assert (
        recorded['/target_attitude']['topic_metadata']['offered_qos_profiles'][0]['durability']
        == 'transient_local'
    )
    # metadata.yaml as bagdir.write_metadata rebuilds it from the files: the same topics and QoS
    written = (bag / 'metadata.yaml').read_text()
    bagdir.write_metadata(bag)
    assert topics_of(bag / 'metadata.yaml') == recorded, 'recorder and write_metadata disagree'
    assert yaml.safe_load(written) == yaml.safe_load((bag / 'metadata.yaml').read_text())
