# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
How sure is the advice.

Gaussian uncertainty of torque, inertia, orbital rate and damping (``model``), the region and the
target's fate per sample (``evaluate``), probabilities with Wilson intervals from mergeable tallies
(``summary``), the fold margin in sigma (``margin``).
"""

#: the modules of the uncertainty analysis (imported on use)
__all__ = ['evaluate', 'margin', 'model', 'run', 'summary']
