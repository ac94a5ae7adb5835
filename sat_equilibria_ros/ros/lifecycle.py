"""The managed (lifecycle) advisor ``equilibrium_advisor_lifecycle``, for flight-like use as
robot_localization and nav2 do it: the same topics and behaviour as ``ros/node.py``, driven
through lifecycle_msgs/srv/ChangeState (``<node>/change_state``).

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
"""

from __future__ import annotations

import sys

from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn

from ..advisor.events import Lifecycle
from ..advisor.parameters import NODE_NAME
from .node import run
from .wiring import AdvisorWiring


class LifecycleAdvisor(AdvisorWiring, LifecycleNode):
    """The managed advisor (module docstring)."""

    def __init__(self, **kwargs) -> None:
        LifecycleNode.__init__(self, NODE_NAME, **kwargs)
        self._declare()

    def _make_publisher(self, msg_type, topic, qos):
        from .qos import overridable

        return self.create_lifecycle_publisher(msg_type, topic, qos, qos_overriding_options=overridable())

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        try:
            self._build(active=False)
        except (ValueError, TypeError) as err:
            self.get_logger().error(f"configure failed: {err}")
            self._teardown()
            return TransitionCallbackReturn.FAILURE
        return super().on_configure(state)

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        result = super().on_activate(state)  # enables the lifecycle publishers
        self._run(Lifecycle("activate", self._now_ns()))  # the inputs in force decided at once
        return result

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._run(Lifecycle("deactivate", self._now_ns()))  # NO TARGET while the publishers still publish
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        self._teardown()
        return super().on_cleanup(state)

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.withdraw_before_exit()  # from active: NO TARGET first (the publishers still publish)
        self._teardown()
        return super().on_shutdown(state)

    def on_error(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.withdraw_before_exit("advisor error (lifecycle): no target")
        self._teardown()
        return TransitionCallbackReturn.SUCCESS


def main(argv: list[str] | None = None) -> int:
    """Console script ``equilibrium_advisor_lifecycle``."""
    return run(LifecycleAdvisor, argv)


if __name__ == "__main__":
    sys.exit(main())
