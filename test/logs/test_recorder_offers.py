# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Offered QoS that comes after a topic is registered (issue 20.2).

A topic registered with ``qos=None`` gets its channel at its first message in each file, carrying
the offers known then; later offers go to the next file's channel; metadata.yaml says what the
latest channel says, as ``bagdir.write_metadata`` does.
"""

from __future__ import annotations

from geometry_msgs.msg import Vector3Stamped
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sat_equilibria_ros.logs import bagdir
from sat_equilibria_ros.logs.bag import list_topics
from sat_equilibria_ros.logs.recorder import McapRecorder
import yaml

RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
BEST_EFFORT = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)


def _offers(channel) -> list[str]:
    return [
        p['reliability'] for p in yaml.safe_load(channel.metadata['offered_qos_profiles'] or '[]')
    ]


def _meta(directory) -> dict[str, list[str]]:
    info = yaml.safe_load((directory / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    return {
        t['topic_metadata']['name']: [
            p['reliability'] for p in t['topic_metadata']['offered_qos_profiles']
        ]
        for t in info['topics_with_message_count']
    }


def test_offers_known_at_the_first_message_are_the_channels(tmp_path):
    rec = McapRecorder(tmp_path / 'b', max_file_mb=0.01)
    rec.add_topic('/torque', Vector3Stamped, None)
    rec.add_topic('/silent', Vector3Stamped, None)
    rec.set_offered_qos('/torque', [RELIABLE])
    rec.write('/torque', Vector3Stamped(), 1)
    rec.set_offered_qos('/torque', [RELIABLE, BEST_EFFORT])  # a second publisher joins
    n = len(rec.files)
    t = 2
    while len(rec.files) == n:  # until the next file
        rec.write('/torque', Vector3Stamped(), t)
        t += 1
    rec.close()
    first, *_, last = rec.files
    assert _offers({c.topic: c for c in list_topics(first)}['/torque']) == ['reliable']
    assert _offers({c.topic: c for c in list_topics(last)}['/torque']) == [
        'reliable',
        'best_effort',
    ]
    assert _offers({c.topic: c for c in list_topics(last)}['/silent']) == []  # listed, no offer
    recorded = _meta(rec.directory)
    assert recorded['/torque'] == ['reliable', 'best_effort'] and recorded['/silent'] == []
    bagdir.write_metadata(rec.directory)
    assert _meta(rec.directory) == recorded
