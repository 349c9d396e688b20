# ALPHA AUV (URI / GSO Ocean Robotics): a torpedo AUV with 4 fixed thrusters, one of the three
# vehicles run with MVP in Zhou et al., "Towards Modular and Accessible AUV Systems" (Fig. auv_platforms
# B/C: "two vertical thrusters, one horizontal thruster, and one main thruster").
#
# Conventions (DESIGN.md): body frame = CG origin, FRD axes (x forward, y starboard, z down); SI units,
# radians. Derivations of every estimated number are in examples/README.md ("ALPHA").
#
# What is MEASURED / published (MVP's ALPHA configuration): thruster poses in the URDF base_link, the
# thrust polynomials, the force limits, the mass (24.8 kg + 6 kg foam), the PID gains.
# What is ESTIMATED here (no published values): volume, inertia, CB offset, hull size, added mass,
# damping, sensor mounting offsets. Replace them with identified values when logs are available.
name: alpha
description: "ALPHA AUV (URI), 1.6 m class torpedo, 4 fixed thrusters (surge, sway_bow, heave_bow, heave_stern); MVP thruster poses, polynomials and gains; hull and hydrodynamics are documented estimates"

frames:
  # ALPHA's URDF base_link is z-up (x forward, y port, z up). The CG link (our body frame) sits at
  # (0.100, 0, 0.10) in base_link and is rolled by pi, which turns z-up/y-port into FRD.
  # Conversion used by the loader: p_body = R_bf^T (p_base - t_bf), R_thr_body = R_bf^T R_thr_base.
  base_link:
    body_in_frame:
      position_m: [0.100, 0.0, 0.10]
      rpy_rad: [3.141592653589793, 0.0, 0.0]

body:
  mass_kg: 30.8                     # 24.8 kg vehicle + 6.0 kg syntactic foam (MVP ALPHA)
  # Solid-cylinder approximation of the hull below (L = 1.6 m, r = 0.08 m, m = 30.8 kg) -- ESTIMATE:
  #   Ixx = m r^2 / 2             = 30.8 * 0.08^2 / 2            = 0.0986 kg m^2
  #   Iyy = Izz = m (3 r^2 + L^2)/12 = 30.8 * (0.0192 + 2.56) / 12 = 6.620 kg m^2
  # A uniform cylinder overestimates Iyy/Izz when the heavy parts (batteries, electronics housings)
  # sit mid-body: REMUS 100 (1.6 m, 30.5 kg) has Iyy = Izz = 3.45 kg m^2, about half. Tune from logs.
  inertia_kg_m2: [0.0986, 6.620, 6.620]
  # CB 1.0 cm above the CG (ESTIMATE). Fully submerged, the metacentric height is GM = BG = 0.010 m,
  # i.e. a righting moment W*BG*sin(phi) = 302.1 * 0.010 = 3.02 N m per unit sin(angle) in roll and pitch.
  cb_m: [0.0, 0.0, -0.010]
  # ESTIMATE: slightly positive buoyancy, as usual for AUVs (floats up if power is lost).
  #   B = rho V g = 1025 * 0.0303 * 9.81 = 304.7 N;  W = 30.8 * 9.81 = 302.1 N
  #   B - W = +2.5 N = +0.84 % of W (target band +0.5 ... +1 %).
  # Consistency: the equivalent cylinder 1.6 m x 0.16 m holds 0.0322 m^3; nose and tail taper take ~6 %.
  volume_m3: 0.0303
  water_density_kg_m3: 1025.0       # sea water (ALPHA's field tests were in Narragansett Bay)
  hull:                             # ESTIMATE: 1.6 m class torpedo, 0.16 m diameter
    shape: cylinder
    length_m: 1.6
    diameter_m: 0.16

hydrodynamics:
  # Positive magnitudes in M nu_dot + C(nu) nu + D(nu) nu + g(eta) = tau, DOF order u v w p q r.
  # Added mass -- ESTIMATE: prolate spheroid with the hull's length and diameter (a = L/2 = 0.80 m,
  # b = d/2 = 0.08 m), Lamb's k-factors as given in Fossen (2011) Sec. 6.4 (Imlay 1961):
  #   e = sqrt(1 - (b/a)^2) = 0.99499,  m_s = 4/3 pi rho a b^2 = 21.98 kg
  #   alpha0 = 2 (1 - e^2)/e^3 (1/2 ln((1+e)/(1-e)) - e) = 0.04057
  #   beta0  = 1/e^2 - (1 - e^2)/(2 e^3) ln((1+e)/(1-e))   = 0.97971
  #   Xu = alpha0/(2 - alpha0) m_s = 0.455 kg        (~1.5 % of m: slender body)
  #   Yv = Zw = beta0/(2 - beta0) m_s = 21.11 kg
  #   Kp = 0 (body of revolution: no added inertia in roll)
  #   Mq = Nr = 1/5 (b^2 - a^2)^2 (alpha0 - beta0) / (2 (b^2 - a^2) + (b^2 + a^2)(beta0 - alpha0)) m_s
  #           = 2.511 kg m^2
  added_mass: [0.455, 21.11, 21.11, 0.0, 2.511, 2.511]
  # Quadratic damping -- ESTIMATE, D_q = 1/2 rho C_d A (rho = 1025):
  #   surge: C_d = 0.30 (streamlined hull with thruster ducts and mast), A = pi r^2 = 0.02011 m^2 -> 3.09
  #   sway, heave: cross-flow C_d = 1.1 (circular cylinder, Re ~ 1e5), A = L d = 0.256 m^2      -> 144.3
  #   pitch, yaw: strip theory, cross-flow on each slice, 1/2 rho C_d d Int|x|^3 dx
  #               = 1/2 rho C_d d (L/2)^4 / 2 = 0.5*1025*1.1*0.16*0.4096/2                   -> 18.47
  #   roll: skin friction alone gives 1/2 rho C_f 2 pi r^4 L = 0.002 (C_f = 0.01); 0.05 is an
  #         allowance for the appendages (thruster tunnels, mast)                             -> 0.05
  quadratic_damping: [3.09, 144.3, 144.3, 0.05, 18.47, 18.47]
  # Linear damping -- ESTIMATE: a small fraction, D_l = D_q * 0.1 m/s (or rad/s), so the linear term
  # dominates only below ~0.1 m/s; except roll: 0.11 N m s/rad gives a damping ratio of ~0.1 for the
  # hydrostatic roll oscillation (critical = 2 sqrt(W*BG*(Ixx + Kp)) = 2 sqrt(3.02*0.0986) = 1.09).
  linear_damping: [0.309, 14.43, 14.43, 0.11, 1.847, 1.847]

# Thruster poses: MVP's ALPHA configuration, in the URDF base_link (z-up). Positive thrust acts along
# each pose's +x. Body-frame values below were checked with examples/tools/check_thruster_directions.py.
# Slew limits are omitted (unlimited): no measured ESC ramp data.
# T200 power model (thrust_curve.current, docs/vehicle_config.md): Blue Robotics' bench current
# (Sept 2019) at 14.8 V, the 4S battery's nominal voltage, where MVP's T200 force fit lies
# (-36.4 .. 48.5 N; the bench gives -34.5 .. 44.4 N at 14 V, -39.9 .. 51.4 N at 16 V): T200_14V.csv
# and T200_16V.csv interpolated in V at each PWM, thinned to 49 rows within 0.05 A, rounded to mA:
#   calibration.current_table(calibration.read_thrust_data([T200_14V.csv, T200_16V.csv]), 14.8)
thrusters:
  - name: surge
    kind: fixed
    # base_link (-0.554, 0, 0.100), no rotation -> body r = (-0.654, 0, 0.000).
    # Positive thrust pushes the vehicle FORWARD (+x body); torque arm r x d = 0 (on the CG line).
    pose: {frame: base_link, position_m: [-0.554, 0.0, 0.100], rpy_rad: [0.0, 0.0, 0.0]}
    thrust_curve:
      coefficients: [0.5038, 31.49, 29.78, 139.5, -18.66, -113.1]   # MVP ALPHA surge thruster fit (N)
    limits_N: {min: -30.0, max: 50.0}
  - name: sway_bow
    kind: fixed
    # base_link (0.57635, 0, 0.105), yaw +pi/2 -> thrust along base +y = PORT; body r = (0.47635, 0, -0.005).
    # Positive thrust pushes the bow to PORT (-y body); torque arm (-0.005, 0, -0.476): yaw nose-to-port.
    pose: {frame: base_link, position_m: [0.57635, 0.0, 0.105], rpy_rad: [0.0, 0.0, 1.5707963267948966]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]   # Blue Robotics T200 fit (N)
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    limits_N: {min: -35.0, max: 35.0}
  - name: heave_bow
    kind: fixed
    # base_link (0.48735, 0, 0.089), pitch +pi/2 -> thrust along base -z = DOWN; body r = (0.38735, 0, 0.011).
    # Positive thrust pushes DOWN (+z body); torque arm (0, -0.387, 0): pitch nose-down.
    pose: {frame: base_link, position_m: [0.48735, 0.0, 0.089], rpy_rad: [0.0, 1.5707963267948966, 0.0]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]   # Blue Robotics T200 fit (N)
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    # +/-40 N kept as in MVP's ALPHA config although this T200 fit only spans -36.4 ... +48.5 N:
    # the loader warns that -40 N is unreachable; that warning is intended.
    limits_N: {min: -40.0, max: 40.0}
  - name: heave_stern
    kind: fixed
    # base_link (-0.28045, 0, 0.089), pitch +pi/2 -> DOWN; body r = (-0.38045, 0, 0.011).
    # Positive thrust pushes DOWN (+z body); torque arm (0, +0.380, 0): pitch nose-up.
    pose: {frame: base_link, position_m: [-0.28045, 0.0, 0.089], rpy_rad: [0.0, 1.5707963267948966, 0.0]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]   # Blue Robotics T200 fit (N)
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    limits_N: {min: -40.0, max: 40.0}   # same intended warning as heave_bow

# Sensor mounts -- ESTIMATES (plausible places, not measured), given in base_link. The mounts with
# roll pi have their axes aligned with the body FRD axes. Body-frame positions in the comments.
sensors:
  - name: imu
    type: imu
    preset: mems
    mount: {frame: base_link, position_m: [0.15, 0.0, 0.10], rpy_rad: [3.141592653589793, 0.0, 0.0]}   # body (0.05, 0, 0): next to the CG
    rate_Hz: 100.0
  - name: ahrs
    type: ahrs
    preset: mems
    mount: {frame: base_link, position_m: [0.05, 0.0, 0.13], rpy_rad: [3.141592653589793, 0.0, 0.0]}   # body (-0.05, 0, -0.03): in the electronics housing
    rate_Hz: 50.0
  - name: dvl
    type: dvl
    preset: a50
    mount: {frame: base_link, position_m: [-0.20, 0.0, 0.02], rpy_rad: [3.141592653589793, 0.0, 0.0]}   # body (-0.30, 0, 0.08): under the hull, aft of the CG, looking down
    rate_Hz: 5.0
  - name: depth
    type: depth
    specs: {noise_m: 0.01}   # assumed: a Bar30-class pressure sensor, 1 cm 1-sigma
    mount: {frame: base_link, position_m: [-0.35, 0.0, 0.10], rpy_rad: [3.141592653589793, 0.0, 0.0]}  # body (-0.45, 0, 0): pressure port on the aft end cap
    rate_Hz: 10.0
  - name: gps
    type: gps
    specs: {horizontal_noise_m: 1.5, vertical_noise_m: 3.0}   # assumed: a small GNSS receiver
    mount: {frame: base_link, position_m: [-0.10, 0.0, 0.30], rpy_rad: [3.141592653589793, 0.0, 0.0]}  # body (-0.20, 0, -0.20): antenna on a mast, 0.12 m above the hull top
    rate_Hz: 5.0
  - name: mag
    type: magnetometer
    preset: mems   # assumed figures (sensor_settings.hpp): 0.1 uT noise, 2 uT hard iron, 2 % soft iron per run
    mount: {frame: base_link, position_m: [0.35, 0.0, 0.10], rpy_rad: [3.141592653589793, 0.0, 0.0]}   # body (0.25, 0, 0): in the nose, away from the thrusters (assumed)
    rate_Hz: 10.0

# PID gains: MVP's ALPHA values (p / i / d, integral limit = +/- value); output = force (N) or moment (N m).
# Retuning them: step responses in the simulator (`mvp-gnc step`, notebooks/step_response.ipynb);
# log-driven identification and auto-tuning are not in mvp-gnc yet.
control_modes:
  # flight: retuned in the simulator with restoring feed-forward on; MVP's gains were
  #   z 10/0.1/20/20, u 10/5/5/30, pitch 10/0/10/20, yaw 15/1/10/20 (p/i/d/integral limit) and gave
  #   a 1 m depth step a 12 cm steady-state error (no feed-forward) or a slow 3 cm integral tail,
  #   28 % overshoot on a 0.5 m/s surge step and 9 % on a 90 deg heading step. The integral gains
  #   are small because the feed-forward carries the buoyancy offset; they trim what is left.
  flight:                                   # cruising: depth, speed, pitch, heading
    z:     {p: 20.0, i: 0.02, d: 35.0, integral_limit: 20.0}
    u:     {p: 20.0, i: 1.0,  d: 1.0,  integral_limit: 30.0}
    pitch: {p: 10.0, i: 0.0,  d: 10.0, integral_limit: 20.0}
    yaw:   {p: 15.0, i: 0.05, d: 16.0, integral_limit: 20.0}
  # hold3: retuned in the simulator; MVP's gains were x 2.5/1/5/10, y 2.5/1/5/10, z 10/1/5/20,
  #   pitch 10/0.01/5/20, yaw 10/0.2/5/20 (p/i/d/integral limit, tests/cpp/control/test_controller.cpp
  #   keeps them). A 1 m x step overshot ~4x (i 1 against p 2.5 winds up while the surge thruster is
  #   at its limit) and never settled; z overshot 34 % and pitch 23 % (d 5 is too little damping).
  #   x and z take flight's kind of PD (the feed-forward carries the buoyancy), pitch flight's. y is
  #   soft and capped at 1 N: rank-4 actuation, so y and yaw share the one bow sway thruster and a
  #   stiff y turns the vehicle off its heading (a 90 deg yaw step moved y by 3 m against MVP's y).
  hold3:                                    # station keeping: 3-D position + pitch and heading
    x:     {p: 20.0, i: 0.0,  d: 40.0, integral_limit: 10.0}
    y:     {p: 0.2,  i: 0.0,  d: 2.0,  integral_limit: 10.0, output_limit: 1.0}
    z:     {p: 20.0, i: 0.02, d: 35.0, integral_limit: 20.0}
    pitch: {p: 10.0, i: 0.0,  d: 10.0, integral_limit: 20.0}
    yaw:   {p: 10.0, i: 0.2,  d: 5.0,  integral_limit: 20.0}
  # teleop: retuned in the simulator; MVP's gains were u 1/3/5/10, q 2/0.5/3/20, r 2/0.5/3/20. A 0.5 m/s
  #   surge step overshot 38 % and, with q's weak integral (0.5 N m per rad of pitch), the Munk
  #   moment pitched the vehicle past 90 deg; u takes flight's gains, q and r a stiffer PI.
  teleop:                                   # joystick: surge speed, pitch rate, yaw rate
    u:     {p: 20.0, i: 1.0, d: 1.0, integral_limit: 30.0}
    q:     {p: 10.0, i: 5.0, d: 1.0, integral_limit: 20.0}
    r:     {p: 10.0, i: 5.0, d: 1.0, integral_limit: 20.0}
