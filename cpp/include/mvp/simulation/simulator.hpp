#pragma once
// 6-DOF vehicle simulator after Fossen (Handbook of Marine Craft Hydrodynamics and Motion Control,
// 2011, Ch. 3, 6, 8 and 10), with thruster and servo dynamics. The plant of the closed loop.
//
// Frames and state. World NED, body FRD with its origin at the CG (DESIGN.md). The state is the CG
// position p (NED, m), the unit quaternion q (body → NED, Eigen's (w, x, y, z)) and the body
// velocities ν = (v, ω) = (u v w p q r) relative to the ground; R = R(q).
//
// Kinematics:  ṗ = R v,   q̇ = ½ q ⊗ (0, ω)   (q renormalised after every RK4 step).
//
// Kinetics, with the relative velocity ν_r = ν − ν_c (Fossen Eq. 10.1 ff.):
//     M_RB ν̇ + C_RB(ν) ν + M_A ν̇_r + C_A(ν_r) ν_r + D(ν_r) ν_r + g(η) = τ
// solved as  M ν̇ = τ − C_RB(ν)ν − C_A(ν_r)ν_r − D(ν_r)ν_r − g(η) + M_A ν̇_c,  M = M_RB + M_A
// (constant; M⁻¹ is computed once in the constructor).
//   • M_RB = diag(m I₃, I_g) (origin at the CG);  C_RB(ν)ν = [m ω × v;  ω × I_g ω]
//     (Fossen Eq. 3.60 with r_g = 0, the linear-velocity-independent form).
//   • M_A: the vehicle's added mass as a POSITIVE matrix (M_A = −[X_u̇ …] in Fossen's sign
//     convention); its symmetric part ½(M_A + M_Aᵀ) is used everywhere (an ideal fluid's added mass
//     is symmetric). C_A for a full M_A = [A₁₁ A₁₂; A₂₁ A₂₂] (Fossen Eq. 6.43), with
//     a₁ = A₁₁ v_r + A₁₂ ω_r, a₂ = A₂₁ v_r + A₂₂ ω_r:
//         C_A(ν_r) ν_r = [ω_r × a₁;  v_r × a₁ + ω_r × a₂].
//     Its moment v_r × a₁ is the Munk moment (diagonal M_A: pitch (Z_ẇ − X_u̇) u_r w_r, destabilising).
//     C_RB and C_A are skew-symmetric, so they do no work: νᵀ(C_RB ν) = ν_rᵀ(C_A ν_r) = 0.
//   • D(ν_r)ν_r = D_l ν_r + D_q (|ν_r| ∘ ν_r), D_l and D_q POSITIVE magnitudes (|ν_r| elementwise; for
//     diagonal D_q the usual X_{|u|u} |u_r| u_r terms). |ν_r|∘ν_r is only C¹ where a component of ν_r
//     changes sign: RK4 loses its order locally there (tiny errors, but no clean dt⁴ through them).
//   • Current: ν_c = [Rᵀ V_c; 0] with V_c the NED current (any direction, irrotational). For a current
//     constant in NED, ν̇_c = [−ω × Rᵀ V_c; 0]. set_current() changes V_c between steps (slowly
//     varying current: piecewise constant, its time derivative neglected).
//   • Restoring g(η) = −[f_g + f_b;  r_b × f_b] with the weight W = m g at the CG (the origin) and the
//     buoyancy B at the centre of buoyancy r_b = cb_m:  f_g = Rᵀ (0, 0, W),  f_b = −Rᵀ (0, 0, B).
//   • τ: the thrusters' wrench (below).
//
// Surface: B = ρ g V · s(z_b), with s the submerged fraction of the hull and z_b = z + (R r_b)_z the
// depth of the CB, taken as the hull's geometric centre (the centroid of the displaced volume). The
// waterline is z = 0; with h the hull's vertical extent (cylinder: its diameter, lying along body x;
// box: height_m), s is the fraction of the hull's cross-section below the waterline at level trim:
//     box:       s = clamp((z_b + h/2) / h, 0, 1)                          (linear)
//     cylinder:  s = ½ + (asin σ + σ √(1 − σ²)) / π,  σ = clamp(2 z_b / h, −1, 1)
//                (the area of the circle below the waterline over the circle's).
// Attitude enters only through z_b: the tilt of the hull at the waterline, the shift of the CB
// towards the centroid of the submerged part (a floating hull's waterplane stiffness), and the loss of
// added mass and damping out of the water are neglected. Because s depends on z_b alone, buoyancy is a
// conservative force with potential B₀ Φ(z_b), Φ' = s, Φ(z) = z when fully submerged.
//
// Energy: E = ½ νᵀ M ν − W z + B₀ Φ(z_b)   (ν relative to the ground; exact with B₀ = ρgV). With
// current, damping and thrust off it is conserved by the model (to RK4's O(dt⁴) per unit time).
//
// Thrusters. Each thruster k has a force F_k along its direction d_k, at its position r_k (body
// frame, about the CG): τ = Σ F_k [d_k; r_k × d_k]. Commands u_k go through the thrust curve
// (F_k* = ThrustCurve::force(u_k), the command clamped to [command_min, command_max]; the allocator's
// limits_N and slew limits are not applied: the plant gives what the curve gives). The force follows
// with a first-order lag,  Ḟ_k = (F_k* − F_k) / T_thr, integrated exactly:
// F_k(t₀ + s) = F_k* + (F_k(t₀) − F_k*) e^{−s/T_thr} (T_thr = 0: F_k = F_k* at once). An articulated
// thruster's direction at servo angle α is d = R_base Rot(a, α) x̂ (as in allocator.hpp); the servo
// moves towards its setpoint (clamped to the angle limits) at its speed ω (rate limit), exactly:
// α(t₀ + s) = α(t₀) + clamp(α* − α(t₀), −ω s, ω s). Both are evaluated at the RK4 stage times, so the
// stage wrenches are exact. A failed thruster gives zero force at once and until it is restored.
//
// Integration: fixed-step classical RK4 of (p, q, ν), step dt_s; step(T) takes ⌊T/dt⌋ steps and a last
// shortened one for the remainder (remainders below 1e-9 dt are dropped). Deterministic: the same
// inputs give bit-identical trajectories (the seed is kept for sensor models to come).
//
// Real time: set_commands(), step() and the accessors are noexcept and allocate nothing.

#include <cstdint>
#include <vector>

#include "mvp/actuators/thrust_curve.hpp"
#include "mvp/config/vehicle.hpp"
#include "mvp/core/status.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

struct SimulatorSettings {
  double dt_s = 1.0 / kDefaultPhysicsRate_Hz;  ///< RK4 step, s (> 0)
  double thruster_time_constant_s = kDefaultThrusterTimeConstant_s;  ///< first-order lag on force, s (≥ 0; 0: instantaneous)
  Vector3 current_ned_m_s = Vector3::Zero();  ///< ocean current, world frame (NED), m/s
  std::uint64_t seed = 0;                     ///< for any randomness (none yet; sensors later)
};

/// Everything needed to restart a run.
struct SimState {
  double time_s = 0.0;
  Vector3 position_m = Vector3::Zero();              ///< CG position, NED, m
  Quaternion orientation = Quaternion::Identity();   ///< body → NED
  Vector6 velocity = Vector6::Zero();                ///< ν = (u v w p q r), body, relative to ground
  Eigen::VectorXd thruster_forces_N;                 ///< actual (lagged) force per thruster, N
  Eigen::VectorXd servo_angles_rad;                  ///< actual servo angle per thruster (0 fixed)
};

class Simulator {
 public:
  /// Validates the vehicle (mass, M positive definite, hull, ≤ kMaxThrusters) and the settings;
  /// throws InputError naming the field (`settings.dt_s = 0: must be > 0 and finite`).
  Simulator(const Vehicle& vehicle, SimulatorSettings settings = {});

  /// State x y z roll pitch yaw u v w p q r (DOF order); forces 0, servos 0 (clamped into their
  /// limits), commands 0, t = 0. Failed thrusters stay failed. Throws InputError if not finite.
  void reset(const Vector12& dof_state);
  /// Restores a state (from state()); sizes checked, quaternion normalised. Throws InputError.
  void set_state(const SimState& state);

  /// Commands per thruster (what the vehicle sends, through each thruster's curve) and servo angle
  /// setpoints per thruster, rad (ignored for fixed thrusters; clamped to the angle limits). A NaN
  /// command stops that thruster (target 0 N); a NaN setpoint holds that servo where it is; both give
  /// `fallback`, as do wrong sizes (then every thruster stops and every servo holds). Commands outside
  /// [command_min, command_max] or setpoints outside the limits are clamped: `saturated`.
  Status set_commands(const Eigen::Ref<const Eigen::VectorXd>& commands,
                      const Eigen::Ref<const Eigen::VectorXd>& servo_setpoints_rad) noexcept;
  /// Advances by `duration_s` (≥ 0) in fixed RK4 steps of dt_s, the last one shortened to land
  /// exactly. Returns fallback with the state unchanged on a non-finite or negative duration, or when
  /// the integration gives a non-finite state.
  Status step(double duration_s) noexcept;

  const SimState& state() const noexcept { return state_; }
  /// x y z roll pitch yaw (ZYX from the quaternion) u v w p q r.
  Vector12 dof_state() const noexcept;
  /// Body-frame wrench (X Y Z K M N; N, N·m, about the CG) of the actual thruster forces and angles.
  Vector6 thrust_wrench_body() const noexcept;
  /// Body-frame restoring wrench −g(η) (weight and buoyancy) at the current state.
  Vector6 restoring_wrench_body() const noexcept;
  /// ν̇ at the current state and thruster forces (body frame).
  Vector6 acceleration() const noexcept;
  /// Acceleration of the CG relative to the NED frame (taken as inertial), in body axes, m/s²:
  /// a = v̇ + ω × v (what an accelerometer at the CG senses, before gravity is removed).
  Vector3 linear_acceleration_body() const noexcept {
    const Vector6 nu_dot = acceleration();
    return nu_dot.head<3>() + state_.velocity.tail<3>().cross(state_.velocity.head<3>());
  }

  void set_current(const Vector3& current_ned_m_s) noexcept;
  const Vector3& current() const noexcept { return current_; }
  /// failed: zero force regardless of command (at once); restored: the force lags up from 0.
  /// Throws InputError on a bad index.
  void set_thruster_failed(int thruster, bool failed);
  bool thruster_failed(int thruster) const;

  /// s(z_b) at the current state (1 fully submerged, 0 out of the water).
  double submerged_fraction() const noexcept;
  /// ½νᵀMν − W z + B₀ Φ(z_b), J.
  double energy_J() const noexcept;

  int num_thrusters() const noexcept { return n_; }
  const SimulatorSettings& settings() const noexcept { return settings_; }
  /// M = M_RB + sym(M_A).
  const Matrix6& mass_matrix() const noexcept { return m_total_; }
  /// Force each thruster is lagging towards, N (0 when failed or stopped).
  const Eigen::VectorXd& target_forces_N() const noexcept { return target_; }
  /// Servo setpoints in force (clamped), rad.
  const Eigen::VectorXd& servo_setpoints_rad() const noexcept { return setpoint_; }

 private:
  using Vector13 = Eigen::Matrix<double, 13, 1>;  // p (3), q (w x y z), ν (6)
  struct Thruster {
    bool articulated = false;
    // [d; r × d] at angle α: b0 cos α + b1 sin α + b2 (1 − cos α) (Rodrigues, base frame → body).
    Vector6 b0 = Vector6::Zero(), b1 = Vector6::Zero(), b2 = Vector6::Zero();
    double angle_min = 0.0, angle_max = 0.0, speed = 0.0;
    double cached_angle = 0.0, cached_cos = 1.0, cached_sin = 0.0;  // wrench_at()'s last servo angle
  };

  Vector13 derivative(const Vector13& x, const Vector6& tau) const noexcept;
  Vector13 derivative_diagonal(const Vector13& x, const Vector6& tau) const noexcept;
  Vector6 wrench_at(double s, double lag) noexcept;  // stage wrench at t₀ + s (lag = e^{−s/T})
  Vector6 wrench_of(const double* forces, const double* angles) const noexcept;
  void rk4(double h, double lag_half, double lag_full) noexcept;
  double fraction(double z_b) const noexcept;
  double potential(double z_b) const noexcept;
  Vector6 restoring(const Matrix3& r, double z) const noexcept;

  SimulatorSettings settings_;
  int n_ = 0;
  double mass_ = 0.0;
  Matrix3 inertia_ = Matrix3::Zero();
  Matrix6 added_mass_ = Matrix6::Zero();   // symmetric part
  Matrix6 m_total_ = Matrix6::Zero();
  Matrix6 m_inv_ = Matrix6::Zero();
  Matrix6 d_lin_ = Matrix6::Zero(), d_quad_ = Matrix6::Zero();
  // Which of the constant matrices are diagonal (the example vehicles' are), and their diagonals:
  // derivative() then skips the products by zero.
  struct {
    bool added_mass = false, damping = false, mass = false;
  } diagonal_;
  Vector6 added_mass_diag_ = Vector6::Zero(), d_lin_diag_ = Vector6::Zero(),
          d_quad_diag_ = Vector6::Zero(), m_inv_diag_ = Vector6::Zero();
  struct {  // the same diagonals split into linear (v) and angular (w) halves
    Vector3 ma_v, ma_w, dl_v, dl_w, dq_v, dq_w, minv_v, minv_w;
  } diag_;
  Vector3 cb_ = Vector3::Zero();
  double weight_ = 0.0, buoyancy_ = 0.0;
  bool box_ = false;
  double half_height_ = 0.0;
  double lag_half_ = 0.0, lag_full_ = 0.0;  // e^{−dt/2T}, e^{−dt/T}
  Vector3 current_ = Vector3::Zero();

  std::vector<Thruster> thrusters_;
  std::vector<ThrustCurve> curves_;
  std::vector<char> failed_;
  Eigen::VectorXd target_, setpoint_;
  Eigen::VectorXd forces_tmp_, angles_tmp_;  // stage workspaces
  // Fixed thrusters' Σ F*_k b0_k (set by step()) and Σ (F_k − F*_k) b0_k (by rk4(), at t₀ of its step).
  Vector6 fixed_target_ = Vector6::Zero(), fixed_gap_ = Vector6::Zero();
  SimState state_;
  SimState backup_;
};

}  // namespace mvp
