"""sat_equilibria_ros: attitude equilibria under gravity-gradient and constant torque.

The tree is the architecture (each layer imports only the ones below it):

* ``core/``     — numpy/scipy physics: model, environment, attitude, libration, solve/,
  stability, dynamics, regions, margins, maps, gyrostat/ (seeds 000 and 001);
* ``advisor/``  — ROS-free decisions: the input gate (state), inputs → advice (engine),
  target tracking, the parameter table;
* ``logs/``     — MCAP recorder and reader (rosbag2 layout), offline replay, review report;
* ``ros/``      — rclpy wiring: the node, QoS, the demo graph, the log player;
* ``cli/``      — the ``sat-equilibria`` subcommands;
* ``msg_adapters`` (top level) — ROS messages ⇄ core types, the only module that knows both.

The public API below is the core's and the advisor's; importing it loads no ROS module.
"""

__version__ = "0.1.0"

from .advisor import Advice, AdvisorEngine, AdvisorState, EngineConfig, Level, TargetTracker
from .core.attitude import dcm_from_quaternion_xyzw, pitch_yaw_roll, quaternions_xyzw, rotation_angle
from .core.environment import CircularOrbit, TidalEnvironment
from .core.gyrostat import assess_gyrostat, libration_inverse, solve_gyrostat
from .core.margins import Margin, equilibrium_margin
from .core.model import Spacecraft
from .core.regions import boundary_distance, classify_batch, fold_distance
from .core.solve import DimensionalSolution, EquilibriumSet, Status, solve, solve_dimensional
from .core.stability import DampingModel, StabilityBatch, StabilityResult, Verdict, assess, assess_batch
from .errors import (
                     InputError,
                     InvalidDamping,
                     InvalidInertia,
                     LogError,
                     RecorderError,
                     SatEquilibriaError,
                     SolverError,
                     UsageError,
)

__all__ = ["Advice", "AdvisorEngine", "AdvisorState", "CircularOrbit", "DampingModel", "DimensionalSolution",
           "EngineConfig", "EquilibriumSet", "InputError", "InvalidDamping", "InvalidInertia", "Level", "LogError",
           "Margin", "RecorderError", "SatEquilibriaError", "SolverError", "Spacecraft", "StabilityBatch",
           "StabilityResult", "Status", "TargetTracker", "TidalEnvironment", "UsageError", "Verdict", "__version__",
           "assess", "assess_batch", "assess_gyrostat", "boundary_distance", "classify_batch",
           "dcm_from_quaternion_xyzw", "equilibrium_margin", "fold_distance", "libration_inverse", "pitch_yaw_roll",
           "quaternions_xyzw", "rotation_angle", "solve", "solve_dimensional", "solve_gyrostat"]
