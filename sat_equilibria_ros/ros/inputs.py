# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The advisor's inputs, as the wiring takes them (a mixin of ``wiring.AdvisorWiring``).

Raw subscriptions whose messages wait in an inbox until the next executor turn; then each is logged
at that turn's time and the newest of each topic goes to the loop (the older ones superseded:
counted, logged, not decided on — the replay conflates the same way); losses between publisher and
node counted from the publication sequence numbers and the RMW's message-lost events.  A node
behind its inputs offers the loop at most the newest ``events.TURN_MAX`` of a topic in one turn:
the older ones are *shed* — logged and counted (``shed:<topic>`` on /diagnostics), neither gated
nor decided on; the replay sheds the inputs logged at one time the same way.

The log records an input topic as rosbag2 does: ``offered_qos_profiles`` = the profiles its
publishers offer (``get_publishers_info_by_topic``; every publisher seen, also one that has
left), not this node's subscription QoS — so ``ros2 bag play`` offers what they offered
(``Rosbag2QoS::adapt_offer_to_recorded_offers``: their common profile; rosbag2's default,
reliable, for mixed ones).  They are looked up at subscription, when a publisher matches
(the subscription's matched event), before a topic's first message is logged, and once a
period; the topic's channel in each log file is written at its first message there, with
the offers known then.
"""

from __future__ import annotations

from collections import Counter

from msg_adapters import input_event, INPUT_TYPES
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.serialization import deserialize_message

from ._mixin import NodeMixin
from .qos import fresh, INPUT_QOS, overridable
from ..advisor.events import Continue, Input, newest
from ..advisor.events import Inputs as InputBatch

#: Inputs queued per topic between two executor turns, at most (beyond: the oldest dropped,
#: counted lost).
INBOX_MAX = 10_000


class Inputs(NodeMixin):
    """Inputs of ``AdvisorWiring`` (uses its loop, recorder and guard condition)."""

    lost: Counter[str]

    def _subscribe(self, msg_type, kind: str) -> None:
        name = self.resolve_topic_name(kind)

        def callback(data: bytes, info, _name=name, _kind=kind) -> None:
            try:
                self._count_gap(_name, info)
            except Exception as err:
                self.get_logger().error(
                    f'loss accounting failed on {_name}: {err!r}', throttle_duration_sec=10.0
                )
            queued = self._inbox.setdefault(_name, (_kind, []))[1]
            self._queue(_name, queued, data)
            self._drain(_name, queued)
            self._work_guard.trigger()

        def on_lost(info, _name=name) -> None:
            self.lost[_name] += int(info.total_count_change)

        def on_matched(info, _name=name) -> None:
            self._update_offers(_name)

        # (rclpy hands a two-argument callback the MessageInfo too; its annotation has only the
        # one-argument form)
        sub = self.create_subscription(
            msg_type,
            kind,
            callback,  # type: ignore[arg-type]
            fresh(INPUT_QOS),
            raw=True,
            event_callbacks=SubscriptionEventCallbacks(message_lost=on_lost, matched=on_matched),
            qos_overriding_options=overridable(),
        )
        self._entities.append(sub)
        self._input_subscriptions[name] = sub
        self._offers.setdefault(name, {})
        self._register_topic(name, msg_type, None)  # offered QoS: the publishers' (below)
        self._update_offers(name)

    def _queue(self, topic: str, queued: list[bytes], data: bytes) -> None:
        if len(queued) >= INBOX_MAX:  # (far behind: the oldest is neither handled nor logged)
            del queued[0]
            self.lost[topic] += 1
        queued.append(data)

    def _drain(self, topic: str, queued: list[bytes]) -> None:
        """
        Take what else is already waiting on the subscription, here and now.

        At kHz rates one executor wake-up per message costs more than the message (rclpy's own
        take, as its executor does it; each message still counted and, at the next turn, logged).
        """
        sub = self._input_subscriptions.get(topic)
        if sub is None:
            return
        for _ in range(INBOX_MAX):
            with sub.handle:
                taken = sub.handle.take_message(sub.msg_type, sub.raw)
            if taken is None:
                return
            data, info = taken
            try:
                self._count_gap(topic, info)
            except Exception:
                pass  # (said once by the callback's own accounting)
            self._queue(topic, queued, data)

    def _update_offers(self, topic: str | None = None) -> None:
        """
        Note the QoS of every publisher of ``topic`` (None: of every input) not seen before.

        Then give the recorder the list (rosbag2's ``offered_qos_profiles``).  Never raises.
        """
        for name in [topic] if topic is not None else list(self._input_subscriptions):
            try:
                known = self._offers.setdefault(name, {})
                fresh_ones = {
                    bytes(info.endpoint_gid): info.qos_profile
                    for info in self.get_publishers_info_by_topic(name)
                    if bytes(info.endpoint_gid) not in known
                }
                if fresh_ones:
                    known.update(fresh_ones)
                    self._push_offers(name)
            except Exception as err:
                self.get_logger().error(
                    f'publisher QoS of {name} unknown: {err!r}', throttle_duration_sec=10.0
                )

    def _push_offers(self, name: str) -> None:
        if self.recorder is not None and self._offers.get(name):
            self.recorder.set_offered_qos(name, list(self._offers[name].values()))

    def _count_gap(self, topic: str, info: dict) -> None:
        """
        Count the inputs lost between the publisher and this node.

        Gaps in the publication sequence numbers (counted while the topic has exactly one
        publisher), besides the RMW's event.
        """
        seq = info.get('publication_sequence_number') if isinstance(info, dict) else None
        if seq is None:
            return
        if self._input_subscriptions[topic].get_publisher_count() != 1:
            self._sequence.pop(
                topic, None
            )  # several writers interleave their numbers: not countable
            return
        last = self._sequence.get(topic)
        self._sequence[topic] = seq
        if last is not None and seq > last + 1:
            self.lost[topic] += seq - last - 1

    def _on_work(self) -> None:
        """
        Once per executor turn.

        The inputs queued since the last turn are logged (at this turn's time, in order) and go
        to the loop as one batch per topic (``Inputs``; at most the newest ``events.TURN_MAX``,
        the older ones shed: logged and counted only): each through the gate, one decision on the
        state they leave — the older ones *superseded* (gated, counted, logged; a replay groups a
        topic's messages logged at one time the same way); then one step of the latest
        decision's follow-up.
        """
        try:
            inbox = self._inbox
            self._inbox = {}
            for topic, (kind, queued) in inbox.items():
                now = self._now_ns()
                if not self._offers.get(topic):  # (a message before its publisher's matched event)
                    self._update_offers(topic)
                batch = []
                for data in queued:
                    self._record(topic, data, now)
                kept, shed = newest(queued)  # (a node behind its inputs: the newest TURN_MAX)
                for data in kept:
                    try:
                        msg = deserialize_message(data, INPUT_TYPES[kind])
                    except Exception as err:
                        batch.append(
                            Input(kind, None, '', 0, now, topic, invalid=f'undecodable: {err!r}')
                        )
                        continue
                    batch.append(input_event(kind, msg, now, topic))
                self._run(InputBatch(tuple(batch), shed=shed, topic=topic))
            if self.loop is not None and self.loop.wants_continue and not self._inbox:
                self._run(Continue(self._now_ns(), steps=1))
        except Exception as err:
            self.get_logger().error(
                f'input processing failed: {err!r}', throttle_duration_sec=10.0
            )
