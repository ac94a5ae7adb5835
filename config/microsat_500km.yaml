# A boom-stabilized 50 kg-class microsatellite on a 500 km circular orbit.
# Usable with: ros2 run sat_equilibria_ros equilibrium_advisor --ros-args --params-file config/microsat_500km.yaml
# (also under a namespace: -r __ns:=/sat1).  Units: m, m^3/s^2, N*m*s, Hz, s, deg, MB.
# Frames: body = the inertia/torque frame.
#
# Keyed /** so that the file applies whatever namespace the advisor runs in (a key
# `equilibrium_advisor:` would not match /sat1/equilibrium_advisor).  To give two advisors
# in one file different values, key each by its full name: `/sat1/equilibrium_advisor:`.
/**:
  ros__parameters:
    orbit:
      altitude_m: 500000.0
      mu: 3.986004418e+14
    damping: 5.0e-3            # N*m*s, the rate damper on the motion relative to the orbital frame
    orbital_frame_id: orbital
    body_frame_id: base_link
    max_rate_hz: 10.0
    stale_timeout_s: 5.0
    hysteresis_deg: 2.0
    mcap:
      enabled: true
      # a bag directory (DIR/DIR_0.mcap ..., metadata.yaml); empty: under the ROS home,
      # $ROS_HOME (default ~/.ros)/sat_equilibria_ros/advisor (sat1_advisor under /sat1);
      # the start line says where.  A taken directory is never overwritten (DIR_<UTC stamp>).
      path: ""
      flush_period_s: 1.0
      max_file_mb: 64.0
    # QoS of any topic can be set here too (read at start).  Keys are RESOLVED topic names:
    # under the namespace /sat1 write /sat1/disturbance_torque (an override that matches no
    # topic is reported at start).  E.g. a reliable torque input, and an inertia published
    # once, latched (reliable, transient-local) before the advisor starts — a best-effort,
    # volatile reader (the default, which accepts every publisher) gets no history:
    # qos_overrides:
    #   /disturbance_torque:
    #     subscription:
    #       reliability: reliable
    #   /inertia:
    #     subscription:
    #       reliability: reliable
    #       durability: transient_local

# The demo's simulated spacecraft and disturbance source (same body frame); read by the demo
# itself (scripts/demo), not by the advisor.
simulated_spacecraft:
  ros__parameters:
    # ixx iyy izz ixy ixz iyz, kg*m^2 (geometry_msgs/Inertia entries); boom along body z
    inertia_tensor: [10.2, 11.5, 1.8, 0.05, -0.03, 0.02]
    damping: 5.0e-3                            # N*m*s, the damper the advisor is told about
    initial_pitch_yaw_roll_deg: [12.0, -8.0, 10.0]
disturbance_source:
  ros__parameters:
    # a slowly growing propellant leak, body axes, N*m: ramps from torque_nm to
    # torque_end_nm over ramp_orbits, then holds (crosses the 24 -> 16 boundary)
    torque_nm: [-3.6e-6, 2.0e-7, 1.0e-8]
    torque_end_nm: [-1.2e-5, 2.0e-7, 1.0e-8]
    ramp_orbits: 8.0
