# Benchmark vehicle: 4 azimuth thrusters + 2 vertical thrusters, a dynamic-positioning
# layout (work-class ROV / hybrid AUV style). Not a real vehicle: a layout chosen to exercise the
# articulated allocation (paper Eqs. 5-8) with four servo cones at once. Every number is OUR CHOICE.
#
# Conventions (DESIGN.md): body frame = CG origin, FRD axes (x forward, y starboard, z down); SI units,
# radians. Everything is written directly in the body frame.
#
# Azimuths: articulated thrusters whose servo axis is the body z axis (vertical), so each one turns
# its thrust in the horizontal plane. Forward thrust only (reversible: false, 0 <= X <= T_max, the
# common pod design with a pitch-optimised propeller); the servo turns +/- pi (a full circle of
# headings), 1.5 rad/s, so the allocator's cone (|turn| <= 1.5 rad/s * dt) and the polygon edges
# spanning it are the general rows of the QP. A 200 N/s ramp (slew) limit as on typical pod ESCs.
name: azimuth4_vertical2
description: "Benchmark layout: 4 forward-only azimuth pods (servo about body z, +/- pi, 1.5 rad/s) at the corners, 2 vertical T200 fore and aft"

body:
  mass_kg: 60.0
  # Box 1.2 x 0.8 x 0.5 m, uniform: Ixx = m (w^2 + h^2)/12 = 4.45, Iyy = m (l^2 + h^2)/12 = 8.45,
  # Izz = m (l^2 + w^2)/12 = 10.4 kg m^2.
  inertia_kg_m2: [4.45, 8.45, 10.4]
  cb_m: [0.0, 0.0, -0.03]           # CB 3 cm above the CG
  # B = 1025 * 0.0590 * 9.81 = 593.3 N vs W = 60 * 9.81 = 588.6 N: +0.8 % of W.
  volume_m3: 0.0590
  water_density_kg_m3: 1025.0
  hull:
    shape: box
    length_m: 1.2
    width_m: 0.8
    height_m: 0.5

hydrodynamics:
  # Open-frame estimates (BlueROV2-like coefficients scaled by the frontal areas), DOF order u v w p q r.
  added_mass: [30.0, 40.0, 60.0, 2.0, 3.0, 3.0]
  linear_damping: [20.0, 25.0, 40.0, 2.0, 3.0, 3.0]
  quadratic_damping: [300.0, 400.0, 500.0, 10.0, 15.0, 15.0]

thrusters:
  # --- azimuth pods, 0.10 m below the CG; at servo angle 0 each pushes FORWARD (+x body). A positive
  # servo angle turns the thrust from +x towards +y (starboard) about body +z. ---
  - name: az_front_port
    kind: articulated
    pose: {position_m: [0.45, -0.30, 0.10], rpy_rad: [0.0, 0.0, 0.0]}
    thrust_curve: {coefficients: [0.0, 24.9953, 6.2616, 36.1127, 2.31299]}
    limits_N: {min: 0.0, max: 40.0}
    slew_N_per_s: 200.0
    articulation:
      axis: [0.0, 0.0, 1.0]
      angle_limits_rad: {min: -3.141592653589793, max: 3.141592653589793}
      speed_rad_s: 1.5
      reversible: false
  - name: az_front_stbd
    kind: articulated
    pose: {position_m: [0.45, 0.30, 0.10], rpy_rad: [0.0, 0.0, 0.0]}
    thrust_curve: {coefficients: [0.0, 24.9953, 6.2616, 36.1127, 2.31299]}
    limits_N: {min: 0.0, max: 40.0}
    slew_N_per_s: 200.0
    articulation:
      axis: [0.0, 0.0, 1.0]
      angle_limits_rad: {min: -3.141592653589793, max: 3.141592653589793}
      speed_rad_s: 1.5
      reversible: false
  - name: az_rear_port
    kind: articulated
    pose: {position_m: [-0.45, -0.30, 0.10], rpy_rad: [0.0, 0.0, 0.0]}
    thrust_curve: {coefficients: [0.0, 24.9953, 6.2616, 36.1127, 2.31299]}
    limits_N: {min: 0.0, max: 40.0}
    slew_N_per_s: 200.0
    articulation:
      axis: [0.0, 0.0, 1.0]
      angle_limits_rad: {min: -3.141592653589793, max: 3.141592653589793}
      speed_rad_s: 1.5
      reversible: false
  - name: az_rear_stbd
    kind: articulated
    pose: {position_m: [-0.45, 0.30, 0.10], rpy_rad: [0.0, 0.0, 0.0]}
    thrust_curve: {coefficients: [0.0, 24.9953, 6.2616, 36.1127, 2.31299]}
    limits_N: {min: 0.0, max: 40.0}
    slew_N_per_s: 200.0
    articulation:
      axis: [0.0, 0.0, 1.0]
      angle_limits_rad: {min: -3.141592653589793, max: 3.141592653589793}
      speed_rad_s: 1.5
      reversible: false
  # --- vertical, on the centre line fore and aft, 0.15 m above the CG; pitch -pi/2 turns +x into +z:
  # positive thrust pushes DOWN. r x d = (0, -x, 0): the bow one pitches nose-down. ---
  - name: vert_bow
    kind: fixed
    pose: {position_m: [0.40, 0.0, -0.15], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}   # T200 fit (N)
    limits_N: {min: -35.0, max: 35.0}
  - name: vert_stern
    kind: fixed
    pose: {position_m: [-0.40, 0.0, -0.15], rpy_rad: [0.0, -1.5707963267948966, 0.0]}
    thrust_curve: {coefficients: [0.06165, 20.32, 9.632, 93.05, -2.856, -74.1]}   # T200 fit (N)
    limits_N: {min: -35.0, max: 35.0}

sensors:
  - name: imu
    type: imu
    mount: {position_m: [0.0, 0.0, 0.0], rpy_rad: [0.0, 0.0, 0.0]}
    rate_Hz: 100.0
  - name: dvl
    type: dvl
    mount: {position_m: [0.0, 0.0, 0.25], rpy_rad: [0.0, 0.0, 0.0]}
    rate_Hz: 5.0
  - name: depth
    type: depth
    mount: {position_m: [-0.5, 0.0, 0.0], rpy_rad: [0.0, 0.0, 0.0]}
    rate_Hz: 10.0

# STARTING VALUES (untuned); output = force (N) / moment (N m).
control_modes:
  dp5:                                      # dynamic positioning: position, depth, pitch, heading
    x:     {p: 20.0, i: 1.0, d: 30.0, integral_limit: 20.0}
    y:     {p: 20.0, i: 1.0, d: 30.0, integral_limit: 20.0}
    z:     {p: 40.0, i: 2.0, d: 40.0, integral_limit: 30.0}
    pitch: {p: 20.0, i: 0.5, d: 10.0, integral_limit: 10.0}
    yaw:   {p: 20.0, i: 0.5, d: 15.0, integral_limit: 10.0}
