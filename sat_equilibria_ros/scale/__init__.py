# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
Scale-out of the core's batch kernels on Dask (DESIGN.md, *Scale-out*).

Monte Carlo over uncertain inputs and atlases of parameter space. Imports only ``core``; the CLI
imports this layer lazily.  Results go to Parquet (samples) and Zarr (grids).
"""

#: the scale-out's modules (imported on use: dask, pyarrow and zarr load with them)
__all__ = ['atlas', 'cluster', 'montecarlo', 'plots']
