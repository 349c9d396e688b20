# The articulated survey (examples/articulated_auv/survey.yaml) under a 0.2-0.5 m/s current from any
# direction, a drawn sensor-noise seed per run, and a 10 % chance that one of the two stern
# thrusters fails for good somewhere in the survey (60-300 s: the survey runs from 30 s to about
# 380 s). The survey gets a health block, so a failure the vehicle detects sends it to the surface,
# and so does leaving its corridor: the campaign's goal below (4 m off the line, on the truth),
# judged on the estimate with 3 sigma of the navigation's own uncertainty as margin
# (docs/missions.md, the cross-track corridor), for 2 s. At 2 sigma one run in 200 of a held-out
# seed got through with its navigation error across the leg at 2.6 sigma (docs/campaigns.md).
# The held-out check of the 3 sigma corridor: articulated_survey.yaml with seed 11 (each run's draws
# come from the seed and the run's index, docs/campaigns.md) and its own name; the margin was chosen
# on seeds 2026 and 7.
# Run it: mvp-gnc campaign examples/campaigns/articulated_survey_heldout_seed11.yaml --out out/heldout11
# Schema: docs/campaigns.md.
name: articulated_survey_heldout_seed11
mission: ../articulated_auv/survey.yaml
mission_overrides:
  health: {fail_state: surface, max_cross_track_m: 4.0, cross_track_sigma: 3.0, cross_track_for_s: 2.0}
runs: 200
seed: 11
navigation: ekf
# `completed` asks for every waypoint truly reached within the mission's goals and nothing else
# (docs/campaigns.md): the mission's own tolerance is its acceptance radius, 4 m, so a run whose
# true track left its line by more than that (on the line: the turns excluded) is off track. The
# 0.5 m cross-track RMS of docs/missions.md is the still-water tracking figure, not a mission goal in
# a current of up to the vehicle's own speed (5 % of these runs meet it; it is reported as a figure).
goals:
  cross_track_max_m: 4.0
dispersions:
  sensor_seed: random
  current_speed_m_s: {uniform: [0.2, 0.5]}
  current_direction_deg: {uniform: [0.0, 360.0]}
faults:
  thrusters:
    - {thruster: [stern_port, stern_starboard], probability: 0.1, at_s: {uniform: [60.0, 300.0]}}
figures: [cross_track_rms_m, cross_track_max_m, depth_rms_m, nav_horizontal_rms_m, max_thrust_N]
