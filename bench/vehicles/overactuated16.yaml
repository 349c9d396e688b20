# Benchmark vehicle: a 16-thruster over-actuated layout (OUR CHOICE, not a real vehicle):
# 8 horizontal T200 in two rings of four (corners vectored at 45 deg, mid-body pairs at 60 / 120 deg
# from the bow) and 8 vertical T200. Every DOF has 2-3x the thrusters it needs, so the allocation
# QP has a 10-dimensional null space that only the least-norm regularisation resolves.
#
# Conventions (DESIGN.md): body frame = CG origin, FRD axes (x forward, y starboard, z down); SI units,
# radians. Everything is written directly in the body frame. Positive thrust acts along each pose's +x.
name: overactuated16
description: "Benchmark layout: 16 fixed T200 (8 horizontal in two vectored rings, 8 vertical), heavy work-class ROV style"

body:
  mass_kg: 80.0
  # Box 1.4 x 1.0 x 0.6 m, uniform: Ixx = m (w^2 + h^2)/12, Iyy = m (l^2 + h^2)/12, Izz = m (l^2 + w^2)/12.
  inertia_kg_m2: [9.07, 15.47, 19.73]
  cb_m: [0.0, 0.0, -0.05]
  # B = 1025 * 0.0787 * 9.81 = 791.4 N vs W = 80 * 9.81 = 784.8 N: +0.8 % of W.
  volume_m3: 0.0787
  water_density_kg_m3: 1025.0
  hull:
    shape: box
    length_m: 1.4
    width_m: 1.0
    height_m: 0.6

hydrodynamics:
  # Open-frame estimates (BlueROV2 coefficients scaled by frontal areas), DOF order u v w p q r.
  added_mass: [40.0, 50.0, 80.0, 4.0, 6.0, 6.0]
  linear_damping: [30.0, 35.0, 60.0, 4.0, 6.0, 6.0]
  quadratic_damping: [500.0, 600.0, 700.0, 20.0, 30.0, 30.0]

thrusters:
  - name: h1_front_stbd
    kind: fixed
    # horizontal, yaw +2.3562 rad: thrust (-0.707, +0.707, 0)
    pose: {position_m: [0.6, 0.4, 0.05], rpy_rad: [0.0, 0.0, 2.356194490192345]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: h2_front_port
    kind: fixed
    # horizontal, yaw -2.3562 rad: thrust (-0.707, -0.707, 0)
    pose: {position_m: [0.6, -0.4, 0.05], rpy_rad: [0.0, 0.0, -2.356194490192345]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: h3_rear_stbd
    kind: fixed
    # horizontal, yaw +0.7854 rad: thrust (+0.707, +0.707, 0)
    pose: {position_m: [-0.6, 0.4, 0.05], rpy_rad: [0.0, 0.0, 0.7853981633974483]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: h4_rear_port
    kind: fixed
    # horizontal, yaw -0.7854 rad: thrust (+0.707, -0.707, 0)
    pose: {position_m: [-0.6, -0.4, 0.05], rpy_rad: [0.0, 0.0, -0.7853981633974483]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: h5_mid_fwd_stbd
    kind: fixed
    # horizontal, yaw +1.0472 rad: thrust (+0.500, +0.866, 0)
    pose: {position_m: [0.2, 0.45, -0.05], rpy_rad: [0.0, 0.0, 1.0471975511965979]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: h6_mid_fwd_port
    kind: fixed
    # horizontal, yaw -1.0472 rad: thrust (+0.500, -0.866, 0)
    pose: {position_m: [0.2, -0.45, -0.05], rpy_rad: [0.0, 0.0, -1.0471975511965979]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: h7_mid_aft_stbd
    kind: fixed
    # horizontal, yaw +2.0944 rad: thrust (-0.500, +0.866, 0)
    pose: {position_m: [-0.2, 0.45, -0.05], rpy_rad: [0.0, 0.0, 2.0943951023931953]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: h8_mid_aft_port
    kind: fixed
    # horizontal, yaw -2.0944 rad: thrust (-0.500, -0.866, 0)
    pose: {position_m: [-0.2, -0.45, -0.05], rpy_rad: [0.0, 0.0, -2.0943951023931953]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: v1_front_stbd
    kind: fixed
    # vertical, pitch -pi/2: positive thrust pushes DOWN (+z body)
    pose: {position_m: [0.5, 0.35, -0.1], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: v2_front_port
    kind: fixed
    # vertical, pitch -pi/2: positive thrust pushes DOWN (+z body)
    pose: {position_m: [0.5, -0.35, -0.1], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: v3_rear_stbd
    kind: fixed
    # vertical, pitch -pi/2: positive thrust pushes DOWN (+z body)
    pose: {position_m: [-0.5, 0.35, -0.1], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: v4_rear_port
    kind: fixed
    # vertical, pitch -pi/2: positive thrust pushes DOWN (+z body)
    pose: {position_m: [-0.5, -0.35, -0.1], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: v5_mid_fwd_stbd
    kind: fixed
    # vertical, pitch -pi/2: positive thrust pushes DOWN (+z body)
    pose: {position_m: [0.15, 0.5, -0.1], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: v6_mid_fwd_port
    kind: fixed
    # vertical, pitch -pi/2: positive thrust pushes DOWN (+z body)
    pose: {position_m: [0.15, -0.5, -0.1], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: v7_mid_aft_stbd
    kind: fixed
    # vertical, pitch -pi/2: positive thrust pushes DOWN (+z body)
    pose: {position_m: [-0.15, 0.5, -0.1], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}
  - name: v8_mid_aft_port
    kind: fixed
    # vertical, pitch -pi/2: positive thrust pushes DOWN (+z body)
    pose: {position_m: [-0.15, -0.5, -0.1], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}
    limits_N: {min: -35.0, max: 35.0}

sensors:
  - name: imu
    type: imu
    mount: {position_m: [0.0, 0.0, 0.0], rpy_rad: [0.0, 0.0, 0.0]}
    rate_Hz: 100.0
  - name: depth
    type: depth
    mount: {position_m: [-0.6, 0.0, 0.0], rpy_rad: [0.0, 0.0, 0.0]}
    rate_Hz: 20.0

# STARTING VALUES (untuned); output = force (N) / moment (N m).
control_modes:
  hold6:
    x:     {p: 20.0, i: 1.0, d: 30.0, integral_limit: 20.0}
    y:     {p: 20.0, i: 1.0, d: 30.0, integral_limit: 20.0}
    z:     {p: 40.0, i: 2.0, d: 40.0, integral_limit: 30.0}
    roll:  {p: 10.0, i: 0.2, d: 5.0,  integral_limit: 10.0}
    pitch: {p: 10.0, i: 0.2, d: 5.0,  integral_limit: 10.0}
    yaw:   {p: 20.0, i: 0.5, d: 15.0, integral_limit: 10.0}
