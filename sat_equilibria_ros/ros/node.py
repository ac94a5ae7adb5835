"""ROS 2 node ``equilibrium_advisor``: thin wiring around ``engine.AdvisorEngine``.

Topics (relative names: they follow the namespace and remaps):

* in  ``disturbance_torque`` geometry_msgs/Vector3Stamped — N·m, body frame
  (``header.frame_id`` must be ``body_frame_id``);
* in  ``inertia``            geometry_msgs/InertiaStamped — kg·m², body frame (m, com ignored);
* in  ``attitude``           geometry_msgs/QuaternionStamped — current attitude, Hamilton
  x y z w, maps body vectors to orbital vectors (``header.frame_id`` = ``orbital_frame_id``);
* in  ``rotor_momentum``     geometry_msgs/Vector3Stamped — optional gyrostat rotor momentum,
  N·m·s, body frame (switches to the seed 001 solver);
* out ``target_attitude``    geometry_msgs/QuaternionStamped — same convention, reliable,
  transient-local, depth 1; stamp = newest input stamp used.  Every decision is published:
  a target, or the explicit NO TARGET (the all-zero quaternion, ``msg_adapters.is_no_target``)
  when there is none (no stable equilibrium, none at all, a solver failure, stale inputs), so
  that no subscriber, early or late, can take a withdrawn target for a current one;
* out ``equilibria``         geometry_msgs/PoseArray — every equilibrium orientation;
* out ``classification``     diagnostic_msgs/DiagnosticStatus — count, stability, region;
* out ``equilibria_markers`` visualization_msgs/MarkerArray — the advice in 3D (``markers.py``);
* out ``advice_values``      std_msgs/Float64MultiArray — the classification's numbers, for plots;
* out ``/diagnostics``       diagnostic_msgs/DiagnosticArray — ``<node>: health`` (inputs,
  losses), ``<node>: recording`` and ``<node>: classification`` (the advice's level and
  key/values, for rqt_robot_monitor and diagnostic_aggregator), 1 Hz on the steady clock (it
  runs without /clock too), and each rejected input and each classification at once.

Every publisher and subscription takes ``qos_overrides`` parameters (``ros/qos.py``); the
statuses carry ``diagnostics.hardware_id`` (default: the node's full name).  This module is
the plain node (``equilibrium_advisor``); ``ros/lifecycle.py`` the managed one
(``equilibrium_advisor_lifecycle``); both are ``ros/wiring.py``.

A message that cannot be used (non-finite, unphysical inertia, out-of-range derived
quantities, wrong frame, stamp older than the last accepted on its topic or ahead of the
node's clock by more than ``future_stamp_tolerance_s``) is rejected with a diagnostic on
``/diagnostics`` and counted; the last good state is kept (and the latched classification
keeps describing it).  A solver failure restores the inputs of the last successful solve,
withdraws the target and is an ERROR on /diagnostics and in the classification.  No
callback lets an exception escape.
"""


from __future__ import annotations

import signal
import sys
import threading

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from ..advisor.parameters import NODE_NAME
from .qos import DIAGNOSTICS_QOS, INPUT_QOS, LATCHED_QOS, PUBLISHER_QOS
from .wiring import AdvisorWiring, descriptor

__all__ = ["DIAGNOSTICS_QOS", "INPUT_QOS", "LATCHED_QOS", "NODE_NAME", "PUBLISHER_QOS", "EquilibriumAdvisor",
           "descriptor", "main", "run"]


class EquilibriumAdvisor(AdvisorWiring, Node):
    """The advisory node, active from construction; see the module docstring."""

    def __init__(self, **kwargs) -> None:
        Node.__init__(self, NODE_NAME, **kwargs)
        self._declare()
        try:
            self._build(active=True)
        except BaseException:
            self._teardown()  # a half-built node finishes its log (and says why it cannot start)
            self.destroy_node()
            raise


def spin_guarded(node, executor: SingleThreadedExecutor | None = None,
                 stop: threading.Event | None = None) -> None:
    """Spin until ``stop`` is set or the context shuts down; an exception raised by a callback
    that is not ours (rclpy's own /clock handler rejects a negative time, for instance) is
    logged, not fatal — the node never dies on a message."""
    executor = executor or SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    try:
        while node.context.ok() and not (stop is not None and stop.is_set()):
            try:
                executor.spin_once(timeout_sec=0.25)
            except (KeyboardInterrupt, ExternalShutdownException):
                raise
            except Exception as err:
                node.get_logger().error(f"a callback raised {err!r}; the node goes on", throttle_duration_sec=5.0)
    finally:
        executor.remove_node(node)
        executor.shutdown(timeout_sec=0.5)


def start_line(node, argv: list[str]) -> str:
    """The one INFO line at start: name, namespace, parameter files, where the log goes."""
    files = [argv[i + 1] for i, a in enumerate(argv[:-1]) if a == "--params-file"]
    recorder = getattr(node, "recorder", None)
    log = str(recorder.directory) if recorder is not None else (
        getattr(node, "recording_error", "") or "recording off (mcap.enabled false)")
    state = "active" if getattr(node, "active", False) else "unconfigured (lifecycle: configure, then activate)"
    return (f"started {node.get_fully_qualified_name()} (namespace {node.get_namespace()}), "
            f"parameters from {', '.join(files) or 'defaults and -p'}, log {log}; {state}")


def run(node_factory, argv: list[str] | None = None) -> int:
    """Spin one advisor until SIGINT/SIGTERM (or an external shutdown), then finish its log.

    SIGINT and SIGTERM only set a flag: the spin loop ends at its next wake-up (≤ 0.25 s),
    outside any callback; the target is withdrawn (NO TARGET, acknowledged or a second),
    and the log is finished before the node is destroyed and the context shut down.
    (rclpy's default handling raises KeyboardInterrupt asynchronously wherever the main
    thread happens to be: inside an MCAP write, whose message is then lost and whose writer
    state is left half-updated, or between a lock's acquire and the ``with`` block that
    would release it (CPython cannot guarantee that ``with`` exits on an asynchronous
    exception) — the recorder's lock stays held and ``close`` waits for it forever: the node
    alive after SIGINT, its file without footer.)  A parameter or QoS override that stops
    the node from starting is one line on stderr and exit status 1."""
    rclpy.init(args=argv if argv is not None else sys.argv, signal_handler_options=SignalHandlerOptions.NO)
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    node = None
    try:
        try:
            node = node_factory()
        except (ValueError, TypeError, RuntimeError) as err:  # bad parameters or QoS overrides
            print(f"{NODE_NAME}: cannot start: {err}", file=sys.stderr)
            return 1
        node.get_logger().info(start_line(node, argv if argv is not None else sys.argv))
        spin_guarded(node, stop=stop)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            if rclpy.ok():
                node.withdraw_before_exit()  # NO TARGET first: nobody keeps steering to it
            try:
                node.close()
            except Exception as err:
                print(f"{NODE_NAME}: closing the MCAP log failed: {err!r}", file=sys.stderr)
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main(argv: list[str] | None = None) -> int:
    """Console script ``equilibrium_advisor`` (``ros2 run sat_equilibria_ros equilibrium_advisor``)."""
    return run(EquilibriumAdvisor, argv)


if __name__ == "__main__":
    sys.exit(main())
