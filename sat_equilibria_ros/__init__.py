"""sat_equilibria_ros: attitude equilibria under gravity-gradient and constant torque.

The physics core (``model``, ``environment``, ``solve``, ``attitude``) imports no ROS
module; only the node, the recorder and ``msg_adapters`` do.
"""

__version__ = "0.1.0"
