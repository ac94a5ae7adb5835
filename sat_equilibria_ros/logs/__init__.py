# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
The rosbag2 log format, nothing of the advisor.

Bag directories and their metadata (``bagdir``), MCAP files (``mcap_file``, ``bag``), CDR
(``cdr``), message definitions (``definitions``), the readers (``reading``), the recorder
(``recorder``) and the checks of untrusted input (``untrusted``).
"""

#: the modules of the log format (imported on use)
__all__ = ['bag', 'bagdir', 'cdr', 'definitions', 'mcap_file', 'reading', 'recorder', 'untrusted']
