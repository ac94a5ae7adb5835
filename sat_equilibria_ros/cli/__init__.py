# Copyright 2026 sat_equilibria_ros developers
# SPDX-License-Identifier: Apache-2.0
"""
``sat-equilibria``: command-line access to the solver (also ``python -m sat_equilibria_ros``).

Frames and units of every output: DCM rows = orbital axes X, Y, Z in body axes
(v_orbital = dcm · v_body); quaternion of the same rotation, Hamilton, x y z w, w ≥ 0;
pitch/yaw/roll = α, β, γ of table (1.1) of seed 000, degrees.

Exit codes: 0 done; 1 done, but some recorded messages could not be decoded (skipped);
2 bad input (a one-line message; for ``--abc-csv`` every good row is still answered and
each bad row reported by line); 3 a solver failure (never reported as "no equilibria").


The subcommands live one group per module (``solve``, ``maps``, ``gyrostat_map``, ``libration``,
``logs``, ``demo``, ``uncertainty``, ``atlas``, ``forecast``), each with ``add_arguments`` and
``run``; ``main`` dispatches through ``COMMANDS``.  Nothing here imports rclpy or dask at module
level: ``solve`` never loads ROS.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
import sys
from typing import NoReturn
import warnings

from . import (
    atlas,
    demo,
    forecast,
    foxglove,
    gyrostat_map,
    libration,
    logs,
    maps,
    solve,
    uncertainty,
)
from .common import NEGATIVE_NUMBER
from ..errors import RecorderError, SatEquilibriaError, SolverError

#: subcommand → the module that runs it
COMMANDS = {
    'solve': solve,
    'demo': demo,
    'replay': logs,
    'report': logs,
    'recover': logs,
    'libration': libration,
    'map': maps,
    'torque-map': maps,
    'gyrostat-map': gyrostat_map,
    'uncertainty': uncertainty,
    'atlas': atlas,
    'forecast': forecast,
    'foxglove-layout': foxglove,
}


class Parser(argparse.ArgumentParser):
    """argparse with its errors on one line (no usage block), as every error of this command."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f'{self.prog}: error: {message} (--help shows the usage)\n')


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog='sat-equilibria',
        description='Attitude equilibria of a satellite on a circular orbit under gravity-gradient'
        ' and constant torque (seed 000).',
    )
    sub = parser.add_subparsers(dest='command', required=True)
    for module in dict.fromkeys(COMMANDS.values()):  # each module once, in order
        module.add_arguments(sub)
    for p in (parser, *sub.choices.values()):
        p._negative_number_matcher = NEGATIVE_NUMBER
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    if not sys.warnoptions:
        # Python's own warnings (numpy's RuntimeWarning of an overflow in an intermediate that the
        # code then handles, matplotlib's UserWarning) are no message for a user of this command:
        # what matters is said by the command itself, on one line.  -W or PYTHONWARNINGS shows
        # them.
        warnings.simplefilter('ignore')
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return COMMANDS[args.command].run(args, sys.stdout)
    except (SolverError, RecorderError) as err:  # not the input's fault: a failure, said as one
        parser.exit(3 if isinstance(err, SolverError) else 1, f'sat-equilibria: error: {err}\n')
    except (
        SatEquilibriaError
    ) as err:  # bad input of any kind (UsageError, InputError, LogError, ...)
        parser.exit(2, f'sat-equilibria: error: {err}\n')
    except OverflowError as err:  # a value so large that a derived quantity overflows
        parser.exit(2, f'sat-equilibria: error: a value is out of range ({err})\n')
    except BrokenPipeError:  # (an OSError) the reader of stdout went away: nothing left to say
        return 0
    except KeyboardInterrupt:  # Ctrl-C: one line and the shell's status for SIGINT, no traceback
        parser.exit(130, 'sat-equilibria: interrupted\n')
    except OSError as err:  # an output path that cannot be written, a file that cannot be read
        parser.exit(2, f'sat-equilibria: error: {err.strerror or err}: {err.filename or ""}\n')
    except (
        MemoryError
    ):  # beyond the estimates that refuse a run up front (check_run_size, ...): still one line
        parser.exit(
            2,
            'sat-equilibria: error: out of memory: ask for a smaller run (fewer samples or points,'
            ' a smaller --chunk)\n',
        )


__all__ = ['COMMANDS', 'Parser', 'build_parser', 'main']
