# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The ROS 2 node and its tools.

The lifecycle node (``node``: ``EquilibriumAdvisor``, ``main``), its QoS (``qos``) and diagnostics
(``diagnostics``), the log player (``player``) and the demos (``demo``, ``demo_basilisk``,
``basilisk_bridge``, ``basilisk_plant``).
"""

#: the modules of the ROS layer (imported on use: rclpy loads with them)
__all__ = [
    'basilisk_bridge',
    'basilisk_plant',
    'demo',
    'demo_basilisk',
    'diagnostics',
    'node',
    'player',
    'qos',
]
