# The paper's simulated survey: the articulated-thruster AUV follows 5 waypoints (5 line segments
# from where it starts, each ramping between its own end depths: 0-2, 2-4, 4-3, 3-5, 5-3 m) in the 5-DOF mode flight5 (u, z, roll, pitch, yaw),
# then comes up to the surface (awash, 0.08 m, when the run ends). It starts awash and waits 30 s there for GPS fixes (5 Hz,
# 1.5 m): the EKF's start position error (0.5 m 1-sigma) shrinks to ~0.12 m before the dive; the
# tactical IMU (no magnetic heading) then holds heading by gyro alone underwater. Run it: mvp-gnc sim examples/articulated_auv/survey.yaml --out out/
# Schema: docs/missions.md. NED metres about the datum; depths in m below the surface.
name: articulated_survey
vehicle: vehicle.yaml
datum: {lat_deg: 41.4906, lon_deg: -71.4197, h_m: 0.0}   # Narragansett Bay (illustrative)

waypoints:
  survey:
    frame: ned
    points:
      - [30.0,  0.0, 2.0]
      - [30.0, 30.0, 4.0]
      - [60.0, 30.0, 3.0]
      - [60.0,  0.0, 5.0]
      - [90.0,  0.0, 3.0]

behaviors:
  lines:
    type: path_following
    waypoints: survey
    # 0.5 m/s: at 1 m/s the example's flight5 gains (examples/articulated_auv/vehicle.yaml) cannot
    # hold pitch against the hull's Munk moment and the vehicle climbs out (see the report).
    surge_speed_m_s: 0.5
    lookahead_min_m: 2.0
    lookahead_max_m: 4.0
    lookahead_gamma_per_m: 0.5
    integral_gain: 0.3
    acceptance_radius_m: 4.0          # start the turn 4 m before the corner
    # The last waypoint (no turn follows to bring the vehicle closer) counts as reached only with
    # the estimate within 4 m - 2 sigma of its navigation: a drifted estimate 3.9 m from it is not
    # proof that the vehicle truly came within 4 m.
    final_acceptance_sigma: 2.0
    timeout_s: 600.0
    pitch_assist_max_rad: 0.25        # pitch along the leg's slope: no depth lag on the ramps
    yaw_rate_max_rad_s: 0.15
    depth_rate_max_m_s: 0.3
  up:
    type: depth
    depth_m: 0.0
    rate_max_m_s: 0.2
  stop:
    type: timer
    duration_s: 15.0
  wait_for_fixes:
    type: timer
    duration_s: 30.0

states:
  gps_fix:                    # awash (z 0.1 m, the GPS antenna above the water), at rest, heading north
    mode: flight5
    hold: {roll: 0.0, pitch: 0.0, u: 0.0, z: 0.1, yaw: 0.0}
    behaviors:
      wait_for_fixes: {priority: 1, on_done: survey}
    transitions: [survey]
  survey:
    mode: flight5
    hold: {roll: 0.0}
    behaviors:
      lines: {priority: 10, on_done: surface, on_failed: surface}
    transitions: [surface]
  surface:
    mode: flight5
    hold: {roll: 0.0, pitch: 0.0, u: 0.0}
    behaviors:
      up: 10
      stop: {priority: 1, on_done: finished}
  finished:
    mode: flight5
    hold: {roll: 0.0, pitch: 0.0, u: 0.0, z: 0.0}
initial: gps_fix

simulation:
  duration_s: 600.0
  control_rate_Hz: 20.0
  physics_rate_Hz: 500.0
  initial_state: {z: 0.1}
  slew_limits: false          # the switch-spike criterion is measured without slew limits
  end_state: finished
  end_after_s: 20.0            # hold the surface 20 s: the run ends awash (0.08 m), not on the way up
