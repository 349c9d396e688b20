# The articulated-thruster AUV of Zhou et al., "Towards Modular and Accessible AUV Systems"
# (Fig. auv_platforms A, simulated in Stonefish): one fixed vertical (heave) and one fixed horizontal
# (sway) thruster in the bow, and two articulated surge thrusters at the stern, port and starboard,
# that tilt about the body y axis and give forward thrust only (paper Eqs. 5-8).
#
# Conventions (DESIGN.md): body frame = CG origin, FRD axes (x forward, y starboard, z down); SI units,
# radians. Everything is written directly in the body frame (no frames: block).
#
# From the paper / MVP: the actuator layout, forward-only articulated thrusters, the articulated
# thrust polynomial, 0...25 N, servo speed 1.0 rad/s, angle limits +/-2.356 rad, the controlled DOFs
# of the simulation (surge, depth, roll, pitch, yaw).
# OUR CHOICES (the paper publishes no geometry, mass or hydrodynamics): hull 1.3 m x 0.15 m, 22 kg,
# every thruster position, volume, inertia, CB, added mass, damping, sensor mounts, all gains.
# Derivations are in examples/README.md ("articulated_auv").
name: articulated_auv
description: "Paper's dual-articulated-thruster AUV: bow heave + bow sway (T200), two stern thrusters tilting about body y, forward thrust only; hull geometry, mass and hydrodynamics are our estimates"

body:
  mass_kg: 22.0                     # OUR CHOICE: 1.3 m torpedo with two 4-inch housings (paper Sec. II)
  # Solid-cylinder approximation (L = 1.3 m, r = 0.075 m, m = 22.0 kg) -- ESTIMATE:
  #   Ixx = m r^2 / 2 = 0.0619 kg m^2;  Iyy = Izz = m (3 r^2 + L^2) / 12 = 3.129 kg m^2
  inertia_kg_m2: [0.0619, 3.129, 3.129]
  # CB 1.0 cm above the CG (ESTIMATE): metacentric height GM = BG = 0.010 m submerged,
  # righting moment W*BG = 215.8 * 0.010 = 2.16 N m per unit sin(angle).
  cb_m: [0.0, 0.0, -0.010]
  # ESTIMATE: B = 1025 * 0.0216 * 9.81 = 217.2 N vs W = 22.0 * 9.81 = 215.8 N -> B - W = +1.4 N = +0.64 % of W.
  # (Equivalent cylinder 1.3 m x 0.15 m = 0.0230 m^3; tapered nose/tail take ~6 %.)
  volume_m3: 0.0216
  water_density_kg_m3: 1025.0
  hull:                             # OUR CHOICE
    shape: cylinder
    length_m: 1.3
    diameter_m: 0.15

hydrodynamics:
  # Positive magnitudes, DOF order u v w p q r; same method as ALPHA (see examples/README.md).
  # Added mass -- prolate spheroid a = 0.65 m, b = 0.075 m (Fossen 2011 Sec. 6.4, Lamb's k-factors):
  #   e = 0.99332, m_s = 4/3 pi rho a b^2 = 15.70 kg, alpha0 = 0.05042, beta0 = 0.97479
  #   Xu = alpha0/(2-alpha0) m_s = 0.406;  Yv = Zw = beta0/(2-beta0) m_s = 14.93;  Kp = 0;
  #   Mq = Nr = 1/5 (b^2-a^2)^2 (alpha0-beta0) / (2(b^2-a^2) + (b^2+a^2)(beta0-alpha0)) m_s = 1.151
  added_mass: [0.406, 14.93, 14.93, 0.0, 1.151, 1.151]
  # Quadratic, 1/2 rho C_d A: surge C_d 0.30 on pi r^2 = 0.01767 m^2 -> 2.72; sway/heave cross-flow
  # C_d 1.1 on L d = 0.195 m^2 -> 109.9; pitch/yaw 1/2 rho C_d d (L/2)^4 / 2 -> 7.55;
  # roll 0.03 = appendage allowance (stern pylons, bow tunnels; skin friction alone 0.001).
  quadratic_damping: [2.72, 109.9, 109.9, 0.03, 7.55, 7.55]
  # Linear: D_q * 0.1 m/s (or rad/s); roll 0.07 N m s/rad = damping ratio ~0.1 of the hydrostatic
  # roll oscillation (critical 2 sqrt(W*BG*Ixx) = 2 sqrt(2.16*0.0619) = 0.73).
  linear_damping: [0.272, 10.99, 10.99, 0.07, 0.755, 0.755]

# Thruster positions are OUR CHOICES (the paper does not publish them). Positive thrust acts along each
# pose's +x; checked with examples/tools/check_thruster_directions.py.
# T200 power model (thrust_curve.current, docs/vehicle_config.md): Blue Robotics' bench current
# (Sept 2019) at 14.8 V, the 4S battery's nominal voltage, where MVP's T200 force fit lies
# (-36.4 .. 48.5 N; the bench gives -34.5 .. 44.4 N at 14 V, -39.9 .. 51.4 N at 16 V): T200_14V.csv
# and T200_16V.csv interpolated in V at each PWM, thinned to 49 rows within 0.05 A, rounded to mA:
#   calibration.current_table(calibration.read_thrust_data([T200_14V.csv, T200_16V.csv]), 14.8)
thrusters:
  - name: heave_bow
    kind: fixed
    # pitch -pi/2: Ry(-pi/2) [1,0,0] = [0,0,+1]. Positive thrust pushes DOWN (+z body);
    # torque arm r x d = (0, -0.45, 0): pitch nose-down. Blue Robotics T200 (fit below).
    pose: {position_m: [0.45, 0.0, 0.0], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]   # T200 fit (N), as on ALPHA
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    limits_N: {min: -35.0, max: 35.0}       # inside the fit's reach (-36.4 ... +48.5 N)
  - name: sway_bow
    kind: fixed
    # yaw +pi/2: thrust along +y. Positive thrust pushes the bow to STARBOARD (+y body);
    # torque arm (0, 0, +0.55): yaw nose-to-starboard.
    pose: {position_m: [0.55, 0.0, 0.0], rpy_rad: [0.0, 0.0, 1.5707963267948966]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]   # T200 fit (N)
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    limits_N: {min: -35.0, max: 35.0}
  - name: stern_port
    kind: articulated
    # Base frame (servo angle 0) aligned with the body: thrust FORWARD (+x), on a pylon 0.12 m to port.
    # Servo axis [0,1,0] = body +y. At angle a the thrust is (cos a, 0, -sin a): a > 0 tilts it UP (-z),
    # a < 0 DOWN (+z); |a| > pi/2 gives a backward component (up to 135 deg).
    # Torque arm at a = 0: r x d = (0, 0, +0.12) -> port thrust yaws the nose to starboard.
    pose: {position_m: [-0.60, -0.12, 0.0], rpy_rad: [0.0, 0.0, 0.0]}
    thrust_curve: {coefficients: [0.0, 24.9953, 6.2616, 36.1127, 2.31299]}   # paper's articulated thruster fit (N)
    limits_N: {min: 0.0, max: 25.0}         # forward thrust only (paper Eq. 6: 0 <= X^k <= T_max)
    articulation:
      axis: [0.0, 1.0, 0.0]
      angle_limits_rad: {min: -2.356, max: 2.356}
      speed_rad_s: 1.0
      reversible: false
  - name: stern_starboard
    kind: articulated
    # Mirror of stern_port, 0.12 m to starboard. Torque arm at a = 0: (0, 0, -0.12) -> yaws nose to port.
    # Tilting the two thrusters in opposite directions makes a roll moment (z forces at y = -/+0.12 m).
    pose: {position_m: [-0.60, 0.12, 0.0], rpy_rad: [0.0, 0.0, 0.0]}
    thrust_curve: {coefficients: [0.0, 24.9953, 6.2616, 36.1127, 2.31299]}
    limits_N: {min: 0.0, max: 25.0}
    articulation:
      axis: [0.0, 1.0, 0.0]
      angle_limits_rad: {min: -2.356, max: 2.356}
      speed_rad_s: 1.0
      reversible: false

# Sensors the paper names for MVP navigation (IMU, DVL, GPS) plus a depth sensor. Mounts are OUR
# estimates, axes aligned with the body (FRD).
sensors:
  - name: imu
    type: imu
    preset: tactical
    mount: {position_m: [0.05, 0.0, 0.0], rpy_rad: [0.0, 0.0, 0.0]}      # next to the CG, electronics housing
    rate_Hz: 100.0
  - name: dvl
    type: dvl
    preset: a50
    mount: {position_m: [-0.25, 0.0, 0.075], rpy_rad: [0.0, 0.0, 0.0]}   # flush under the hull, aft of the CG
    rate_Hz: 5.0
  - name: depth
    type: depth
    specs: {noise_m: 0.01}   # assumed: a Bar30-class pressure sensor, 1 cm 1-sigma
    mount: {position_m: [-0.40, 0.0, 0.0], rpy_rad: [0.0, 0.0, 0.0]}     # aft end cap of the battery housing
    rate_Hz: 10.0
  - name: gps
    type: gps
    specs: {horizontal_noise_m: 1.5, vertical_noise_m: 3.0}   # assumed: a small GNSS receiver
    mount: {position_m: [-0.15, 0.0, -0.18], rpy_rad: [0.0, 0.0, 0.0]}   # antenna mast above the hull
    rate_Hz: 5.0

# Gains; output = force (N) / moment (N m).
#
# Actuation at angle 0 (rows X Y Z K M N; port X/Y, starboard X/Y are the paper's two force components
# per articulated thruster, heave, sway): the 6 x 6 matrix has rank 6, so all six DOFs are reachable in
# principle, but not equally well:
#   - sway (y) comes only from sway_bow, whose yaw moment (0.55 m arm) must be cancelled by the stern
#     pair's differential thrust on a 0.12 m arm: ~4.6 N of differential per N of sway force, with
#     0...25 N forward-only thrusters -> only ~5 N of pure sway force at rest;
#   - backing up (x < 0) needs the servos past 90 deg (>= 1.6 s at 1 rad/s) with the bow heave
#     thruster cancelling the vertical part.
# Retuned in the simulator (figures, and the command that regenerates them, in
# docs/control_figures.md). The starting values were
#   flight5: u 10/5/5 (30), z 10/0.1/20 (20), roll 5/0.1/5 (10), pitch 10/0/10 (20), yaw 15/1/10 (20)
#   hold:    x 2.5/1/5 (10), y 1/0.1/3 (5, output 5), z 10/1/5 (20), roll 5/0.1/5 (10),
#            pitch 10/0.01/5 (20), yaw 10/0.2/5 (20)                         (p/i/d (integral limit))
# and missed: a 1 m depth step never settled (a 3 cm tail), u overshot 19 %, yaw took 19 s, and in
# hold x overshot 184 %, yaw 40 %, no step settled. What changed and why:
#   roll (both modes): p 2, i 0, d 1. At rest both stern thrusters point down (they carry the +1.4 N
#     buoyancy), so the only roll moment at hand is their difference on the 0.12 m arm (~0.07 N m, 2 deg
#     of heel against W*BG = 2.16 N m/rad): a roll step is not reachable and a roll integral winds up,
#     then the allocator flips the load from one stern thruster to the other every cycle (chatter that
#     also cost depth 1 cm). Roll is hydrostatically stable; the loop adds damping and trims.
#   z: p 40, d 40 (w_n ~ 1 rad/s on m + Z_wdot = 37 kg, zeta ~ 0.7 with drag), output limit 5 N and
#     NO integral. On a rise the bow thruster alone can push up (the servos need ~3 s to swing the stern
#     thrust from down to up), which pitched the vehicle 30 deg with 40 N asked; 5 N keeps it under
#     7 deg (a 1 m step then takes ~10 s). The restoring feed-forward carries the known buoyancy; a small
#     i only hurt: while the allocator missed, the back-calculation tracked the integral away faster
#     (Kt = sqrt(i/d)) than i*e brings it back (i 0.5 on z and pitch: a 1 m rise still 15 cm off at
#     30-90 s). Conditional integration (ControllerSettings.anti_windup, pid.hpp) removes that tail
#     (the same gains settle in 9 s), but gains nothing here while the feed-forward knows the buoyancy
#     (depth in a 0.2 m/s current: 0.47-0.67 cm either way), so z and pitch stay without integral.
#   pitch: p 30, d 25, no integral (same windup as z after a rise: a 4 deg tail): at cruise speed the
#     Munk moment (Z_wdot - X_udot) u^2 = 3.6 N m/rad at 0.5 m/s, 14.5 at 1 m/s, exceeds the
#     hydrostatic 2.16 N m/rad; p 10 let a 10 deg pitch step at 0.5 m/s overshoot 59 % (the
#     survey runs at that speed).
#   u: p 10, i 1, no d (a D term on the surge acceleration only added lag): no overshoot.
#   yaw: flight5 15/0.05/10 (i 1 left a 20 s tail); hold 10/0/10.
#   hold x: p 1, d 8, no integral. Backing up needs the stern thrust tilted past 90 deg to the 135 deg
#     limit, where its vertical part must be cancelled by the bow: at most ~0.6 N of braking. Stiffer
#     gains overshoot a 1 m step by 2x; these settle it in ~22 s. y: p 2, d 3 (output 5 N, see above).
control_modes:
  flight5:                                  # the paper's simulated mode: surge, depth, roll, pitch, yaw
    u:     {p: 10.0, i: 1.0,  d: 0.0,  integral_limit: 30.0}
    z:     {p: 40.0, i: 0.0,  d: 40.0, integral_limit: 20.0, output_limit: 5.0}
    roll:  {p: 2.0,  i: 0.0,  d: 1.0,  integral_limit: 10.0}
    pitch: {p: 30.0, i: 0.0,  d: 25.0, integral_limit: 20.0}
    yaw:   {p: 15.0, i: 0.05, d: 10.0, integral_limit: 20.0}
  # hold: station keeping with all six DOFs. roll and pitch must stay controlled: the bow heave and the
  # tilted stern thrusters all make pitch/roll moments while they fight depth errors, and the hydrostatic
  # righting moment (2.16 N m/rad) is too weak to absorb them. y gets soft gains and a 5 N output cap
  # (its real authority, see above), so a large sway error saturates gracefully instead of stealing the
  # stern thrusters from yaw and x; guidance should turn and drive for larger lateral offsets.
  hold:
    x:     {p: 1.0,  i: 0.0,  d: 8.0,  integral_limit: 10.0}
    y:     {p: 2.0,  i: 0.0,  d: 3.0,  integral_limit: 5.0, output_limit: 5.0}
    z:     {p: 40.0, i: 0.0,  d: 40.0, integral_limit: 20.0, output_limit: 5.0}
    roll:  {p: 2.0,  i: 0.0,  d: 1.0,  integral_limit: 10.0}
    pitch: {p: 30.0, i: 0.0,  d: 25.0, integral_limit: 20.0}
    yaw:   {p: 10.0, i: 0.0,  d: 10.0, integral_limit: 20.0}
