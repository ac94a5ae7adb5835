"""The advisor's inputs, as the wiring takes them (a mixin of ``wiring.AdvisorWiring``): raw
subscriptions whose messages wait in an inbox until the next executor turn; then each is
logged at that turn's time and the newest of each topic goes to the loop (the older ones
superseded: counted, logged, not decided on — the replay conflates the same way); losses
between publisher and node counted from the publication sequence numbers and the RMW's
message-lost events."""

from __future__ import annotations

from collections import Counter

from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.serialization import deserialize_message

from msg_adapters import INPUT_TYPES, input_event

from ..advisor.events import Continue, Input
from .qos import INPUT_QOS, fresh, overridable

#: Inputs queued per topic between two executor turns, at most (beyond: the oldest dropped, counted lost).
INBOX_MAX = 10_000


class Inputs:
    """Inputs of ``AdvisorWiring`` (uses its loop, recorder and guard condition)."""

    lost: Counter[str]

    def _subscribe(self, msg_type, kind: str) -> None:
        name = self.resolve_topic_name(kind)

        def callback(data: bytes, info, _name=name, _kind=kind) -> None:
            try:
                self._count_gap(_name, info)
            except Exception as err:
                self.get_logger().error(f"loss accounting failed on {_name}: {err!r}", throttle_duration_sec=10.0)
            queued = self._inbox.setdefault(_name, (_kind, []))[1]
            if len(queued) >= INBOX_MAX:  # (far behind: the oldest is neither handled nor logged)
                del queued[0]
                self.lost[_name] += 1
            queued.append(data)
            self._work_guard.trigger()

        def on_lost(info, _name=name) -> None:
            self.lost[_name] += int(info.total_count_change)

        sub = self.create_subscription(msg_type, kind, callback, fresh(INPUT_QOS), raw=True,
                                       event_callbacks=SubscriptionEventCallbacks(message_lost=on_lost),
                                       qos_overriding_options=overridable())
        self._entities.append(sub)
        self._input_subscriptions[name] = sub
        self._register_topic(name, msg_type, sub.qos_profile)

    def _count_gap(self, topic: str, info: dict) -> None:
        """Inputs lost between the publisher and this node: gaps in the publication sequence
        numbers (counted while the topic has exactly one publisher), besides the RMW's event."""
        seq = info.get("publication_sequence_number") if isinstance(info, dict) else None
        if seq is None:
            return
        if self._input_subscriptions[topic].get_publisher_count() != 1:
            self._sequence.pop(topic, None)  # several writers interleave their numbers: not countable
            return
        last = self._sequence.get(topic)
        self._sequence[topic] = seq
        if last is not None and seq > last + 1:
            self.lost[topic] += seq - last - 1

    def _on_work(self) -> None:
        """Once per executor turn: the inputs queued since the last turn are logged (at this
        turn's time, in order) and the newest of each topic goes to the loop — the older ones
        are *superseded* (counted, logged, not decided on; a replay groups a topic's messages
        logged at one time the same way); then one step of the latest decision's follow-up."""
        try:
            inbox = self._inbox
            self._inbox = {}
            for topic, (kind, queued) in inbox.items():
                now = self._now_ns()
                for data in queued:
                    self._record(topic, data, now)
                try:
                    msg = deserialize_message(queued[-1], INPUT_TYPES[kind])
                except Exception as err:
                    self._run(Input(kind, None, "", 0, now, topic, invalid=f"undecodable: {err!r}",
                                    superseded=len(queued) - 1))
                    continue
                self._run(input_event(kind, msg, now, topic, superseded=len(queued) - 1))
            if self.loop is not None and self.loop.wants_continue and not self._inbox:
                self._run(Continue(self._now_ns(), steps=1))
        except Exception as err:
            self.get_logger().error(f"input processing failed: {err!r}", throttle_duration_sec=10.0)
