# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
