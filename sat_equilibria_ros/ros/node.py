# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
ROS 2 node ``equilibrium_advisor``: thin wiring around ``engine.AdvisorEngine``.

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
  losses), ``<node>: recording``, ``<node>: classification`` (the advice's level and
  key/values, for rqt_robot_monitor and diagnostic_aggregator), ``<node>: input`` and
  ``<node>: solver`` (ERROR for a hold time after a rejected input / a solver failure, then
  OK with the counts) and, for the managed node, ``<node>: lifecycle``: every status ever
  sent is sent again at 1 Hz on the steady clock (it runs without /clock too) for as long as
  the node runs, in every lifecycle state, so that no monitor sees one go stale; rejected
  inputs, solver failures and classifications also at once (``ros/publishing.py``).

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

import gc
import re
import signal
import sys
import threading

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from .qos import DIAGNOSTICS_QOS, INPUT_QOS, LATCHED_QOS, PUBLISHER_QOS
from .wiring import AdvisorWiring, descriptor
from ..advisor.parameters import NODE_NAME

__all__ = [
    'DIAGNOSTICS_QOS',
    'INPUT_QOS',
    'LATCHED_QOS',
    'NODE_NAME',
    'PUBLISHER_QOS',
    'EquilibriumAdvisor',
    'descriptor',
    'main',
    'run',
]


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


def spin_guarded(
    node, executor: SingleThreadedExecutor | None = None, stop: threading.Event | None = None
) -> None:
    """
    Spin until ``stop`` is set or the context shuts down.

    An exception raised by a callback that is not ours (rclpy's own /clock handler rejects a
    negative time, for instance) is logged, not fatal — the node never dies on a message.
    """
    executor = executor or SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    try:
        while node.context.ok() and not (stop is not None and stop.is_set()):
            try:
                executor.spin_once(timeout_sec=0.25)
            except (KeyboardInterrupt, ExternalShutdownException):
                raise
            except Exception as err:
                node.get_logger().error(
                    f'a callback raised {err!r}; the node goes on', throttle_duration_sec=5.0
                )
    finally:
        executor.remove_node(node)
        executor.shutdown(timeout_sec=0.5)


def start_line(node, argv: list[str]) -> str:
    """
    Return the one INFO line at start.

    name, namespace, parameter files, where the log goes (and, for the managed node, its state and
    where configure will record).
    """
    files = [argv[i + 1] for i, a in enumerate(argv[:-1]) if a == '--params-file']
    recorder = getattr(node, 'recorder', None)
    if recorder is not None:
        log = str(recorder.directory)
    elif getattr(node, 'recording_error', ''):
        log = node.recording_error
    elif not node.get_parameter('mcap.enabled').value:
        log = 'recording off (mcap.enabled false)'
    else:
        log = f'{node.log_path()} (opened at configure)'
    state = (
        'active'
        if getattr(node, 'active', False)
        else 'unconfigured (lifecycle: configure, then activate)'
    )
    return (
        f'started {node.get_fully_qualified_name()} (namespace {node.get_namespace()}), '
        f'parameters from {", ".join(files) or "defaults and -p"}, log {log}; {state}'
    )


def _own_args(argv: list[str]) -> list[str]:
    """Return the arguments before ``--ros-args`` (those after it, up to ``--``, are ROS's)."""
    out, ros = [], False
    for a in argv[1:]:
        if a == '--ros-args':
            ros = True
        elif a == '--' and ros:
            ros = False
        elif not ros:
            out.append(a)
    return out


def usage(prog: str) -> str:
    """``--help``: how to run the node and every parameter (``advisor.parameters.PARAMETERS``)."""
    from ..advisor.parameters import PARAMETERS

    lines = [
        f'usage: {prog} [--help] [--ros-args [-r __ns:=/NAMESPACE] [--params-file FILE] '
        '[-p NAME:=VALUE] ...]',
        '',
        'The equilibrium advisor ('
        f'{"managed: configure, then activate" if "lifecycle" in prog else "plain"}'
        '): subscribes to disturbance_torque, inertia, attitude (and rotor_momentum), publishes',
        'target_attitude, equilibria, classification, equilibria_markers, advice_values '
        'and /diagnostics.',
        'Parameter files are keyed /** (config/microsat_500km.yaml); an integer is accepted '
        'for a double.',
        'A parameter or QoS override that is refused: one line on stderr, exit status 1.',
        'An empty mcap.path records under the ROS home: '
        '$ROS_HOME (default ~/.ros)/sat_equilibria_ros/advisor',
        '(<namespace>_advisor under a namespace).',
        '',
        'parameters (name  type  default  [range]  description):',
    ]
    for name, spec in PARAMETERS.items():
        kind = {bool: 'bool', float: 'double', int: 'integer', str: 'string'}[type(spec.default)]
        default = (
            "''"
            if spec.default == ''
            else str(spec.default).lower()
            if isinstance(spec.default, bool)
            else f'{spec.default:g}'
            if isinstance(spec.default, float)
            else str(spec.default)
        )
        rng = f'  [{spec.bounds[0]:g}, {spec.bounds[1]:g}]' if spec.bounds is not None else ''
        ro = ' (read-only: set at start)' if spec.read_only else ''
        lines.append(f'  {name}  {kind}  {default}{rng}  {spec.description}{ro}')
    lines += [
        '',
        'QoS of every topic: qos_overrides./<resolved topic>.<publisher|subscription>.'
        '<history|depth|reliability|durability> (read at start).',
    ]
    return '\n'.join(lines)


def _refusal(err: BaseException) -> str:
    """
    Return one line for a refused parameter or QoS override.

    It is rclpy's text with the parameter's name first: ``Invalid parameter value (V) for
    parameter. Reason: R: NAME`` becomes ``parameter NAME = V refused: R``.
    """
    text = ' '.join(str(err).split())
    m = re.fullmatch(
        r'Invalid parameter value \((.*)\) for parameter\. Reason: (.*): ([\w.]+)', text
    )
    if m:
        return f'parameter {m.group(3)} = {m.group(1)} refused: {m.group(2)}'
    m = re.fullmatch(r'(Trying to set parameter .*): ([\w.]+)', text)
    if m:
        return f'parameter {m.group(2)} refused: {m.group(1)}'
    return text


def run(node_factory, argv: list[str] | None = None, prog: str = '') -> int:
    """
    Spin one advisor until SIGINT/SIGTERM (or an external shutdown), then finish its log.

    SIGINT and SIGTERM only set a flag: the spin loop ends at its next wake-up (≤ 0.25 s),
    outside any callback; the target is withdrawn (NO TARGET, acknowledged or a second),
    and the log is finished before the node is destroyed and the context shut down.
    (rclpy's default handling raises KeyboardInterrupt asynchronously wherever the main
    thread happens to be: inside an MCAP write, whose message is then lost and whose writer
    state is left half-updated, or between a lock's acquire and the ``with`` block that
    would release it (CPython cannot guarantee that ``with`` exits on an asynchronous
    exception) — the recorder's lock stays held and ``close`` waits for it forever: the node
    alive after SIGINT, its file without footer.)  A parameter or QoS override that stops
    the node from starting is one line on stderr and exit status 1; ``--help`` (before
    ``--ros-args``) prints the usage and the parameters and exits 0 without starting ROS.
    """
    args = list(argv if argv is not None else sys.argv)
    prog = prog or NODE_NAME
    if {'-h', '--help'} & set(_own_args(args)):
        print(usage(prog))
        return 0
    from rclpy.exceptions import ParameterException
    from rclpy.qos_overriding_options import InvalidQosOverridesError

    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as err:  # malformed --ros-args (rcl's parser)
        print(f'{prog}: cannot start: {_refusal(err)}', file=sys.stderr)
        return 1
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    node = None
    try:
        try:
            node = node_factory()
        except (
            ParameterException,
            InvalidQosOverridesError,
            ValueError,
            TypeError,
            RuntimeError,
        ) as err:
            print(
                f'{prog}: cannot start: {_refusal(err)}', file=sys.stderr
            )  # a refused parameter or QoS override
            return 1
        node.get_logger().info(start_line(node, args))
        # the start-up's objects (modules, rclpy, numpy, scipy: ~60k) are never garbage: frozen,
        # the collector's full passes of a long run never scan them again (one such pass took
        # 40-50 ms, inside an executor turn, while kHz inputs waited)
        gc.collect()  # (the start-up's garbage freed first, not frozen with it)
        gc.freeze()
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
                print(f'{NODE_NAME}: closing the MCAP log failed: {err!r}', file=sys.stderr)
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main(argv: list[str] | None = None) -> int:
    """
    Run the console script ``equilibrium_advisor``.

    It is what ``ros2 run sat_equilibria_ros equilibrium_advisor`` starts.
    """
    return run(EquilibriumAdvisor, argv)


if __name__ == '__main__':
    sys.exit(main())
