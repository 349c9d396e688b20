# ALPHA (fixed thrusters) on a lawnmower survey at 3 m with periodic surfacing (for a GPS fix):
# it starts awash and waits 30 s for GPS fixes (the EKF's start error, 0.5 m 1-sigma, shrinks to
# ~0.1 m); then every 60 s of survey it comes up for 20 s, dives back and carries on along the lines.
# Run it: mvp-gnc sim examples/alpha/survey.yaml --out out/   Schema: docs/missions.md.
name: alpha_lawnmower
vehicle: vehicle.yaml
datum: {lat_deg: 41.4906, lon_deg: -71.4197, h_m: 0.0}

waypoints:
  lawnmower:
    frame: ned
    points:
      - [40.0,  0.0, 3.0]
      - [40.0, 10.0, 3.0]
      - [ 0.0, 10.0, 3.0]
      - [ 0.0, 20.0, 3.0]
      - [40.0, 20.0, 3.0]

behaviors:
  lines:
    type: path_following
    waypoints: lawnmower
    surge_speed_m_s: 0.5
    lookahead_min_m: 2.0
    lookahead_max_m: 4.0
    lookahead_gamma_per_m: 0.5
    integral_gain: 0.3
    acceptance_radius_m: 4.0
    yaw_rate_max_rad_s: 0.3           # the 180 deg turns of a lawnmower: 10 s each
    depth_rate_max_m_s: 0.5           # back down quickly after each surfacing
    depth_accel_max_m_s2: 0.3         # and reach that rate within ~2 s (the reference stays smooth)
    pitch_assist_max_rad: 0.25        # pitch toward the depth ahead: no lag on the first leg's ramp
                                      # and a quicker dive back (depth RMS 0.104 m without it)
    timeout_s: 900.0
  gps_fix:
    type: periodic_surfacing
    interval_s: 60.0
    duration_s: 20.0
    surface_depth_m: 0.0
    surge_speed_m_s: 0.3
  up:
    type: depth
    depth_m: 0.0
  stop:
    type: timer
    duration_s: 10.0
  wait_for_fixes:
    type: timer
    duration_s: 30.0

states:
  gps_fix:                    # awash (z 0.1 m, the GPS antenna above the water), at rest, heading north
    mode: flight
    hold: {pitch: 0.0, u: 0.0, z: 0.1, yaw: 0.0}
    behaviors:
      wait_for_fixes: {priority: 1, on_done: survey}
    transitions: [survey]
  survey:
    mode: flight
    behaviors:
      gps_fix: 20
      lines: {priority: 10, on_done: surface, on_failed: surface}
    transitions: [surface]
  surface:
    mode: flight
    hold: {pitch: 0.0, u: 0.0}
    behaviors:
      up: 10
      stop: {priority: 1, on_done: finished}
  finished:
    mode: flight
    hold: {pitch: 0.0, u: 0.0, z: 0.0}
initial: gps_fix

simulation:
  duration_s: 900.0
  control_rate_Hz: 20.0
  physics_rate_Hz: 500.0
  initial_state: {z: 0.1}
  slew_limits: false
  end_state: finished
