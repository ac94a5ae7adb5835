# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Review of recorded advisor runs.

``replay`` (the recorded inputs through the node's own decision loop, compared decision by
decision), ``report`` (timeline and figure), ``reading`` (the advisor's topics in a log). Above
``logs/`` (the format) and ``advisor/`` (the loop).
"""

__all__ = ['reading', 'replay', 'report']
