# The Basilisk plant of the ground-simulation graph: the microsatellite of microsat_500km.yaml,
# flown in Basilisk (bsk 2.12.1).  Usable with:
#   ros2 run sat_equilibria_ros basilisk_plant --ros-args --params-file config/basilisk_plant.yaml
# next to an advisor on sim time (ros2 launch sat_equilibria_ros basilisk_sim.launch.py starts both).
# Keyed /**/basilisk_plant: applies in any namespace, to the plant only.  Units: m, m^3/s^2,
# kg*m^2, N*m, N*m*s, s, deg.  Orbit, inertia and damping are the advisor's (microsat_500km.yaml).
/**/basilisk_plant:
  ros__parameters:
    orbit:
      altitude_m: 500000.0
      mu: 3.986004418e+14
      body_radius_m: 6378137.0
      inclination_deg: 51.6
    inertia_tensor: [10.2, 11.5, 1.8, 0.05, -0.03, 0.02]   # ixx iyy izz ixy ixz iyz, body axes
    damping: 5.0e-3
    initial_pitch_yaw_roll_deg: [12.0, -8.0, 10.0]
    # the slowly growing propellant leak (body axes): torque_nm -> torque_end_nm over
    # ramp_orbits, then constant; crosses the 24 -> 16 boundary
    torque_nm: [-3.6e-6, 2.0e-7, 1.0e-8]
    torque_end_nm: [-1.2e-5, 2.0e-7, 1.0e-8]
    ramp_orbits: 8.0
    step_s: 1.0                # Basilisk RK4 step and FSW rate
    output_period_s: 60.0      # clock, attitude and torque every minute of simulated time
    inertia_period_s: 600.0
    real_time_factor: 0.0      # 0: as fast as the graph allows
    lockstep: true             # wait for the advisor's classification of each output
    lockstep_timeout_s: 10.0
    # what the estimators deliver: the truth plus these
    torque_noise_nm: 1.0e-10   # std per axis (1e-5 of the leak: moves the advice by < 0.001 deg)
    torque_bias_nm: [0.0, 0.0, 0.0]
    inertia_error: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    noise_seed: 19
    body_frame_id: base_link
    orbital_frame_id: orbital
    slew:
      natural_frequency_rad_s: 0.02
      damping_ratio: 0.9
      off_angle_deg: 0.002
      off_rate_rad_s: 2.0e-7
      settle_s: 60.0
      retarget_deg: 0.02
