# BlueROV2 Heavy (Blue Robotics): open-frame ROV with 8 T200 thrusters, 4 horizontal vectored at 45 deg
# and 4 vertical, actuating all six DOFs. Not one of the paper's vehicles; here to exercise a fully
# actuated, over-actuated layout with published hydrodynamics.
#
# Conventions (DESIGN.md): body frame = CG origin, FRD axes (x forward, y starboard, z down); SI units,
# radians. Everything is given directly in the body frame.
#
# SOURCES
# - Mass, inertia, volume, CB, added mass, damping: /work/shared/data/hydro/bluerov2_heavy_vonbenzon2022.csv
#   (von Benzon et al., "An Open-Source Benchmark Simulator: Control of a BlueROV2 Underwater Robot",
#   J. Mar. Sci. Eng. 2022, via AndreasKing-Goks/0_THESIS BlueROV2_param.m). The file already stores
#   POSITIVE magnitudes (its source uses M_A = -diag(...), D = -diag(...) in its own derivative form),
#   which is our convention, so the numbers are copied unchanged.
# - Thruster positions: the BlueROV2 Heavy description of Robotic-Decision-Making-Lab/blue,
#   blue_description/description/bluerov2_heavy/urdf.xacro (ROS base_link x fwd / y port / z up, CG at
#   z = +0.011 m in base_link). Converted to FRD about the CG: (x, y, z)_FRD = (x, -y, -(z - 0.011)).
#   Cross-check: HippoCampusRobotics fav_docs / hippo_sim put the front horizontals at (0.14, +/-0.10, 0).
# - Thruster numbering and the sign of positive thrust: ArduSub's "Vectored 6DOF" frame
#   (ardupilot libraries/AP_Motors/AP_Motors6DOF.cpp, SUB_FRAME_VECTORED_6DOF): motors 1-4 horizontal
#   (front-stbd, front-port, rear-stbd, rear-port), 5-8 vertical (same order). Its mixing factors are
#   reproduced exactly by the directions below (e.g. motor 1: forward -1, lateral +1, yaw +1).
# - Hull box: Blue Robotics spec sheet, 457 x 575 x 254 mm (the CSV's Loa/Boa/Hoa say the same).
name: bluerov2_heavy
description: "BlueROV2 Heavy, 8 x T200 (ArduSub Vectored-6DOF layout); hydrodynamics from von Benzon et al. 2022, thruster positions from the blue_description URDF"

body:
  mass_kg: 13.5                     # von Benzon 2022 (source comment: "need to be measured in lab")
  inertia_kg_m2: [0.26, 0.23, 0.37] # Ixx, Iyy, Izz, von Benzon 2022 (diagonal)
  cb_m: [0.0, 0.0, -0.01]           # r_b = (0, 0, -0.01) m in the file: CB 1 cm above the CG (r_g = 0)
  # V_disp = 0.0134 m^3 from the file. In sea water (1025 kg/m^3): B = 1025*0.0134*9.81 = 134.7 N vs
  # W = 13.5*9.81 = 132.4 N -> B - W = +2.3 N = +1.7 % of W (slightly positive, as ROVs are trimmed).
  # In fresh water (pool tests) set water_density_kg_m3: 1000.0 -> B - W = -0.98 N (-0.7 %).
  volume_m3: 0.0134
  water_density_kg_m3: 1025.0
  hull:                             # envelope, used only for the submerged fraction at the surface
    shape: box
    length_m: 0.457
    width_m: 0.575
    height_m: 0.254

hydrodynamics:
  # von Benzon 2022, positive magnitudes, DOF order u v w p q r.
  added_mass: [6.3567, 7.1206, 18.6863, 0.1858, 0.1348, 0.2215]   # Xudot Yvdot Zwdot Kpdot Mqdot Nrdot
  linear_damping: [13.7, 0.0, 33.0, 0.0, 0.8, 0.0]                 # Xu Yv Zw Kp Mq Nr (zeros as published)
  quadratic_damping: [141.0, 217.0, 190.0, 1.192, 0.47, 1.5]       # Xuu Yvv Zww Kpp Mqq Nrr

# All eight: Blue Robotics T200, MVP's fit (N vs command in [-1, 1]). The fit peaks at +48.48 N
# (u = 0.920) and bottoms at -36.41 N (u = -0.890); a T200 at 16 V gives about +51 / -40 N bollard, so
# +/-35 N is inside what both the thruster and this fit can give, symmetric for the allocator.
# Which physical direction is the T200's strong (forward) one depends on propeller handedness and
# ArduSub's MOT_n_DIRECTION on a real vehicle; with symmetric limits inside both extremes that only
# changes the command mapping, not the reachable force.
# Positive thrust acts along each pose's +x; checked with examples/tools/check_thruster_directions.py.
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

# Gains, output = force (N) / moment (N m). Retuned in the simulator (figures and the command
# that regenerates them in docs/control_figures.md). The starting values derived from the model were
#   hold6:    x, y 10/0.5/15 (limit 10), z 20/1/20 (20), roll, pitch 5/0.1/2 (5), yaw 5/0.1/3 (5)
#   velocity: u, v, w 40/10/0 (30), roll, pitch 5/0.1/2 (5), r 5/1/0 (5)        (p/i/d (integral limit))
# and missed: x, y, z steps of 1 m took ~50 s to settle (a slow integral tail of 1.5 cm), a 90 deg yaw
# step kept 0.54 deg of error, and the u, v steps of 0.5 m/s never arrived (the 30 N integral limit is
# below the 42 N of drag at 0.5 m/s). What changed and why:
#   x, y, z: a stiff PID whose integral is fast (i/p ~ 0.6 /s, close to the loop's bandwidth) instead of
#     a slow trim: the slow integral pole is then gone, so there is no tail; the integral limits (10 N,
#     20 N) cap the overshoot the integral adds during a 1 m step and still exceed the drag of a 0.2 m/s
#     current (8.5 N). z needs more p and d than x, y: m + Z_wdot = 32 kg against 20 kg.
#   yaw: p 20, d 5 (w_n ~ 6 rad/s on I + N_rdot = 0.59 kg m^2, zeta ~ 0.7): settles in ~1 s.
#   u, v, w: PI with i = 100 (w_n ~ 2.2 rad/s, zeta ~ 0.6 on ~20 kg) and an 80 N integral limit, enough
#     for the drag at 0.5 m/s; r: p 2, i 1 (p 5 rang at 20 Hz: p dt / (I + N_rdot) = 0.42).
# Roll and pitch kept their starting values (they met the figures). Velocity loops have no D (it would
# differentiate DVL noise).
control_modes:
  hold6:                                    # full 6-DOF station keeping
    x:     {p: 100.0, i: 60.0,  d: 90.0,  integral_limit: 10.0}
    y:     {p: 100.0, i: 60.0,  d: 90.0,  integral_limit: 10.0}
    z:     {p: 150.0, i: 100.0, d: 200.0, integral_limit: 20.0}
    roll:  {p: 5.0,   i: 0.1,   d: 2.0,   integral_limit: 5.0}
    pitch: {p: 5.0,   i: 0.1,   d: 2.0,   integral_limit: 5.0}
    yaw:   {p: 20.0,  i: 1.0,   d: 5.0,   integral_limit: 5.0}
  velocity:                                 # body velocities + yaw rate, roll and pitch held level
    u:     {p: 40.0, i: 100.0, d: 0.0, integral_limit: 80.0}
    v:     {p: 40.0, i: 100.0, d: 0.0, integral_limit: 80.0}
    w:     {p: 40.0, i: 100.0, d: 0.0, integral_limit: 80.0}
    roll:  {p: 5.0,  i: 0.1,   d: 2.0, integral_limit: 5.0}
    pitch: {p: 5.0,  i: 0.1,   d: 2.0, integral_limit: 5.0}
    r:     {p: 2.0,  i: 1.0,   d: 0.0, integral_limit: 5.0}
