# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The managed (lifecycle) advisor ``equilibrium_advisor_lifecycle``, for flight-like use.

Managed the way robot_localization and nav2 do it: the same topics and behaviour as
``ros/node.py``, driven through lifecycle_msgs/srv/ChangeState (``<node>/change_state``).

* unconfigured — the parameters are declared (set them now: a file, ``-p``, a client);
* configure — validate the parameters (FAILURE with the reason if they are not usable), open
  the log, create the publishers, subscriptions and timers; inputs are received, gated and
  logged from now on (the state stays current), but nothing is solved or published;
* activate — publish: the inputs in force are solved at once, and every accepted change after;
* deactivate — the target is withdrawn first (NO TARGET, latched, with a classification
  ``inactive``), then the publishers stop; inputs keep being taken, nothing is solved
  (activate again solves what is in force then);
* cleanup / shutdown — everything made by configure is destroyed and the log finished
  cleanly (footer, summary, metadata.yaml); shutting down from active withdraws the target
  first (NO TARGET); an error in a transition is handled the same way.

/diagnostics comes in every state, unconfigured included (a plain publisher, not a lifecycle
one): ``<node>: lifecycle`` says the state (ERROR after a failed configure, with the reason,
until a configure succeeds) and every status sent before keeps coming (``publishing.py``).
"""

from __future__ import annotations

import sys

from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn

from .node import run
from .wiring import AdvisorWiring
from ..advisor.events import Lifecycle
from ..advisor.parameters import NODE_NAME


class LifecycleAdvisor(AdvisorWiring, LifecycleNode):
    """The managed advisor (module docstring)."""

    def __init__(self, **kwargs) -> None:
        LifecycleNode.__init__(self, NODE_NAME, **kwargs)
        self._state_now = (
            ''  # the state a transition is going to, for the statuses it sends at once
        )
        self._declare()

    @property
    def lifecycle_state(self) -> str:
        return self._state_now or self._state_machine.current_state[1]

    def _say_state(self, state: str) -> None:
        """
        Publish /diagnostics at once with ``state``.

        ``state`` is the transition's outcome (rclpy still reports the transition state while
        its callback runs).
        """
        self._state_now = state
        try:
            self._publish_health(event=True)
        finally:
            self._state_now = ''

    def _make_publisher(self, msg_type, topic, qos):
        from .qos import overridable

        return self.create_lifecycle_publisher(
            msg_type, topic, qos, qos_overriding_options=overridable()
        )

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        try:
            self._build(active=False)
        except (ValueError, TypeError) as err:
            self.get_logger().error(f'configure failed: {err}')
            self._teardown()
            self.configure_error = str(err)
            self.configure_failures += 1
            self._say_state('unconfigured')
            return TransitionCallbackReturn.FAILURE
        self.configure_error = ''
        self._say_state('inactive')
        return super().on_configure(state)

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        result = super().on_activate(state)  # enables the lifecycle publishers
        self._run(Lifecycle('activate', self._now_ns()))  # the inputs in force decided at once
        self._say_state('active')
        return result

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._run(
            Lifecycle('deactivate', self._now_ns())
        )  # NO TARGET while the publishers still publish
        self._say_state('inactive')
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._teardown()
        self._say_state('unconfigured')
        return super().on_cleanup(state)

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.withdraw_before_exit()  # from active: NO TARGET first (the publishers still publish)
        self._teardown()
        self._say_state('finalized')
        return super().on_shutdown(state)

    def on_error(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.withdraw_before_exit('advisor error (lifecycle): no target')
        self._teardown()
        self._say_state('unconfigured')
        return TransitionCallbackReturn.SUCCESS


def main(argv: list[str] | None = None) -> int:
    """Console script ``equilibrium_advisor_lifecycle``."""
    return run(LifecycleAdvisor, argv, prog='equilibrium_advisor_lifecycle')


if __name__ == '__main__':
    sys.exit(main())
