# Tartan AUV (CMU RoboSub team), the vehicle of the pool logs in ../shared/data/logs/tartan_auv_sysid
# (2022-12-01). Written for model identification from those logs (`mvp-gnc identify`, docs/identification.md).
#
# WHAT IS KNOWN (from the logs and the team's identification script, Tartan-AUV/TAUV-Playground
# model-identification/model_identification.m): the logs give the commanded body wrench (N, N m) and
# the navigation state (position, velocity, roll/pitch/yaw); the team's own script holds the mass at
# 30 kg. Nothing else about the vehicle is published with the logs.
#
# WHAT IS ASSUMED (every other number here):
# - mass 30 kg (the team's script), neutrally buoyant in the pool's fresh water (volume = m / 1000),
#   centre of buoyancy 2 cm above the CG; inertia of a 30 kg box of 0.7 x 0.45 x 0.35 m:
#   Ixx = m (b^2 + c^2) / 12 = 0.81, Iyy = m (a^2 + c^2) / 12 = 1.53, Izz = m (a^2 + b^2) / 12 = 1.73.
# - hull: a box of those dimensions (used only at the surface).
# - hydrodynamics: STARTING GUESSES for identification (BlueROV2 Heavy's von Benzon 2022 values scaled
#   by the mass ratio 30 / 13.5 = 2.2 for added mass, by the frontal-area ratio ~1.5 for damping);
#   `mvp-gnc identify` replaces the identified DOFs (surge, sway, heave, yaw) in place.
# - thrusters: the logs have no thruster-level data, so identification uses the logged wrench; the
#   BlueROV2 Heavy's eight-T200 vectored layout is used only so that the file is a complete vehicle that
#   the simulator and the allocator accept (scaled to the box). It is NOT the Tartan vehicle's layout.
name: tartan_auv
description: "Tartan AUV (CMU RoboSub 2022) for identification from its pool logs; mass from the team's script, everything else assumed (see header)"

body:
  mass_kg: 30.0                     # the team's identification script (held fixed there)
  inertia_kg_m2: [0.81, 1.53, 1.73] # ASSUMED: uniform box 0.7 x 0.45 x 0.35 m
  cb_m: [0.0, 0.0, -0.02]           # ASSUMED: CB 2 cm above the CG
  volume_m3: 0.030                  # ASSUMED: neutrally buoyant in fresh water (30 kg / 1000 kg/m^3)
  water_density_kg_m3: 1000.0       # pool (fresh water)
  hull:
    shape: box
    length_m: 0.70
    width_m: 0.45
    height_m: 0.35

hydrodynamics:
  # STARTING GUESSES (see header), positive magnitudes, DOF order u v w p q r.
  added_mass: [14.1, 15.8, 41.5, 0.41, 0.30, 0.49]
  linear_damping: [20.0, 10.0, 50.0, 1.0, 1.2, 1.0]
  quadratic_damping: [210.0, 325.0, 285.0, 1.8, 0.7, 2.2]

# ASSUMED layout (the BlueROV2 Heavy's, see header): positive thrust along each pose's +x.
# T200 power model (thrust_curve.current, docs/vehicle_config.md): Blue Robotics' bench current
# (Sept 2019) at 14.8 V, the 4S battery's nominal voltage, where MVP's T200 force fit lies
# (-36.4 .. 48.5 N; the bench gives -34.5 .. 44.4 N at 14 V, -39.9 .. 51.4 N at 16 V): T200_14V.csv
# and T200_16V.csv interpolated in V at each PWM, thinned to 49 rows within 0.05 A, rounded to mA:
#   calibration.current_table(calibration.read_thrust_data([T200_14V.csv, T200_16V.csv]), 14.8)
thrusters:
  # --- horizontal, vectored at 45 deg (z = +0.011: 1.1 cm below the CG) ---
  - name: t1_front_stbd
    kind: fixed
    # yaw 3pi/4: pushes AFT-STARBOARD, d = (-0.707, +0.707, 0); r x d = (-0.008, -0.008, +0.164): yaw nose-to-stbd.
    pose: {position_m: [0.14, 0.092, 0.011], rpy_rad: [0.0, 0.0, 2.356194490192345]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    limits_N: {min: -35.0, max: 35.0}
  - name: t2_front_port
    kind: fixed
    # yaw -3pi/4: pushes AFT-PORT, d = (-0.707, -0.707, 0); r x d = (+0.008, -0.008, -0.164): yaw nose-to-port.
    pose: {position_m: [0.14, -0.092, 0.011], rpy_rad: [0.0, 0.0, -2.356194490192345]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    limits_N: {min: -35.0, max: 35.0}
  - name: t3_rear_stbd
    kind: fixed
    # yaw pi/4: pushes FORWARD-STARBOARD, d = (+0.707, +0.707, 0); r x d = (-0.008, +0.008, -0.171): yaw nose-to-port.
    pose: {position_m: [-0.15, 0.092, 0.011], rpy_rad: [0.0, 0.0, 0.7853981633974483]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    limits_N: {min: -35.0, max: 35.0}
  - name: t4_rear_port
    kind: fixed
    # yaw -pi/4: pushes FORWARD-PORT, d = (+0.707, -0.707, 0); r x d = (+0.008, +0.008, +0.171): yaw nose-to-stbd.
    pose: {position_m: [-0.15, -0.092, 0.011], rpy_rad: [0.0, 0.0, -0.7853981633974483]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    limits_N: {min: -35.0, max: 35.0}
  # --- vertical (z = -0.053: 5.3 cm above the CG); pitch -pi/2 turns +x into +z: positive thrust pushes DOWN ---
  - name: t5_front_stbd_vert
    kind: fixed
    # d = (0, 0, +1) DOWN; r x d = (+0.215, -0.118, 0): roll stbd-down, pitch nose-down.
    pose: {position_m: [0.118, 0.215, -0.053], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    limits_N: {min: -35.0, max: 35.0}
  - name: t6_front_port_vert
    kind: fixed
    # d = (0, 0, +1) DOWN; r x d = (-0.215, -0.118, 0): roll port-down, pitch nose-down.
    pose: {position_m: [0.118, -0.215, -0.053], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    limits_N: {min: -35.0, max: 35.0}
  - name: t7_rear_stbd_vert
    kind: fixed
    # d = (0, 0, +1) DOWN; r x d = (+0.215, +0.118, 0): roll stbd-down, pitch nose-up.
    pose: {position_m: [-0.118, 0.215, -0.053], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    limits_N: {min: -35.0, max: 35.0}
  - name: t8_rear_port_vert
    kind: fixed
    # d = (0, 0, +1) DOWN; r x d = (-0.215, +0.118, 0): roll port-down, pitch nose-up.
    pose: {position_m: [-0.118, -0.215, -0.053], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve:
      coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]
      voltage_V: 14.8
      current: {command: [-1, -0.99, -0.98, -0.94, -0.93, -0.92, -0.85, -0.81, -0.8, -0.79, -0.75, -0.74, -0.72, -0.64, -0.58, -0.5, -0.47, -0.44, -0.38, -0.32, -0.24, -0.17, -0.06, 0.12, 0.18, 0.24, 0.25, 0.26, 0.3, 0.32, 0.34, 0.38, 0.42, 0.51, 0.59, 0.65, 0.71, 0.72, 0.74, 0.76, 0.77, 0.79, 0.82, 0.88, 0.94, 0.96, 0.98, 0.99, 1], current_A: [22.143, 22.098, 21.794, 19.618, 19.192, 18.598, 15.178, 13.392, 13.056, 12.56, 11.132, 10.852, 10.122, 7.504, 5.816, 4.1, 3.46, 3.02, 1.98, 1.28, 0.564, 0.2, 0, 0.046, 0.24, 0.64, 0.74, 0.74, 1.08, 1.36, 1.54, 2.02, 2.696, 4.34, 6.16, 7.92, 9.906, 10.12, 10.836, 11.468, 11.89, 12.556, 13.714, 16.416, 19.3, 20.4, 21.354, 21.734, 21.746]}
    limits_N: {min: -35.0, max: 35.0}

# Sensor mounts -- ESTIMATES for a typical Heavy build (flight controller IMU in the electronics tube,
# Bar30 on its aft end cap, a Water Linked A50 DVL under the rear, a Water Linked UGPS locator on top);
# axes aligned with the body (FRD).
sensors:
  - name: imu
    type: imu
    mount: {position_m: [0.0, 0.0, -0.05], rpy_rad: [0.0, 0.0, 0.0]}
    rate_Hz: 100.0
  - name: depth
    type: depth
    mount: {position_m: [-0.17, 0.0, -0.05], rpy_rad: [0.0, 0.0, 0.0]}
    rate_Hz: 20.0
  - name: dvl
    type: dvl
    mount: {position_m: [-0.12, 0.0, 0.12], rpy_rad: [0.0, 0.0, 0.0]}
    rate_Hz: 5.0
  - name: usbl
    type: usbl
    mount: {position_m: [-0.20, 0.05, -0.12], rpy_rad: [0.0, 0.0, 0.0]}
    rate_Hz: 2.0

# No control modes: this file serves identification from the logs (gains come with part 2, tuning).
