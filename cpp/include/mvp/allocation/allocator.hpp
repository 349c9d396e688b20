#pragma once
// Thruster allocation: from a desired wrench on the controlled DOFs to thruster forces, servo angles
// and commands (paper "MVP Software" and "Articulated thruster control", Eqs. 1–8).
//
// Allocation matrix (paper Eq. 1). For a unit force along direction d (body frame) applied at r
// (body frame, from the CG), the 12 rows in DOF order are
//     x y z         = R(Θ) d                     world-frame force (NED)
//     roll pitch yaw = T(Θ) (r × d)              the paper's J(Θ): body moment mapped by the
//                                                 Euler-rate matrix (rotation.hpp; guarded at ±90°)
//     u v w         = d                          body-frame force (FRD)
//     p q r         = r × d                      body-frame moment
// A fixed thruster has one column (d = its +x). An articulated thruster k has two (paper Eq. 5): X
// along its current thrust direction d_k(α_k) and Y along the direction of increasing servo angle,
// t_k(α_k) = R_base Rot(a, α_k)(a × x̂). The matrix is 12 × (N + 2M).
//
// Problem solved each cycle. S = the rows of the controlled DOFs, W = diag(per-DOF weights; default
// 1 for forces and 1/ℓ for moments, ℓ the largest thruster lever arm, so N and N·m are commensurate):
//     minimise    ‖W (τ*_S − M_S F)‖² + ε ‖F‖²
//     subject to  failed thrusters: F_k = 0
//                 hard force limits (fixed: effective_limits_N; articulated: 0 ≤ X, or X ≥ −T_max
//                 when reversible)
//                 articulated: the cone β₋ ≤ atan2(Y, X) ≤ β₊ with β₊ = min(ω δt, α_max − α),
//                 β₋ = max(−ω δt, α_min − α), each clamped to ±π/2 (the paper's fan |Y| ≤ tan(ω δt) X
//                 while ω δt < π/2, a half-plane beyond); and the magnitude √(X² + Y²) ≤ T_max kept
//                 by the edges of an inscribed regular polygon of `polygon_sides` sides (worst-case
//                 loss of reach 1 − cos(π / sides): 0.48 % with 32 sides)
//                 slew limits |F − F_prev| ≤ slew·δt (articulated: on X), dropped for a thruster
//                 when they conflict with its hard limits
// ε = regularization · max diag(M_Sᵀ W² M_S) picks, among the minimisers of the wrench error, one of
// (nearly) least norm; where the wrench is reachable the relative wrench error it leaves is at most
// ε / σ²_min(W M_S) (σ_min the smallest non-zero singular value), ≈ 1e-9 · κ² with the default.
//
// Outputs: per thruster force (N, signed along its thrust direction), servo angle (rad), command
// (through its thrust curve) and the force that command actually gives; the wrench achieved (all 12
// rows, from the achieved forces and new angles), the per-DOF residual τ* − achieved on the
// controlled DOFs, and a status: ok (wrench met within 1e-6 relative), saturated (best within the
// limits), fallback (non-finite input or no usable QP solution: zero thrust, servos held). Never a
// stale output: every call writes every field.
//
// Real time: allocate() is noexcept and allocates nothing (workspaces sized in the constructor).

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "mvp/actuators/thrust_curve.hpp"
#include "mvp/allocation/qp_solver.hpp"
#include "mvp/config/vehicle.hpp"
#include "mvp/core/dof.hpp"
#include "mvp/core/status.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

/// A DOF weight that means "the default" in AllocatorSettings::dof_weights.
constexpr double kDefaultWeight = std::numeric_limits<double>::quiet_NaN();

struct AllocatorSettings {
  /// Per-DOF weights in W (DOF order); kDefaultWeight (NaN) = 1 for forces, 1/ℓ for moments.
  std::array<double, kNumDofs> dof_weights = {
      kDefaultWeight, kDefaultWeight, kDefaultWeight, kDefaultWeight, kDefaultWeight, kDefaultWeight,
      kDefaultWeight, kDefaultWeight, kDefaultWeight, kDefaultWeight, kDefaultWeight, kDefaultWeight};
  /// ε relative to the largest diagonal entry of M_Sᵀ W² M_S.
  double regularization = 1e-9;
  /// Sides of the polygon inscribed in |F| ≤ T_max for articulated thrusters (≥ 8).
  int polygon_sides = 32;
  /// Wrench error below which the status is ok, relative to 1 + ‖W τ*‖.
  double tolerance = 1e-6;
  QpSettings qp{};
};

/// The result of one allocate(); sizes are fixed at construction (N thrusters, N + 2M columns).
struct AllocationResult {
  Eigen::VectorXd forces_N;          ///< per thruster: signed force along its thrust direction
  Eigen::VectorXd servo_angles_rad;  ///< per thruster: new servo angle (0 for fixed thrusters)
  Eigen::VectorXd commands;          ///< per thruster: command through its thrust curve
  Eigen::VectorXd achieved_forces_N; ///< per thruster: force the command gives (curve)
  Eigen::VectorXd variables;         ///< the QP solution: N + 2M allocation variables
  Vector12 wrench_desired = Vector12::Zero();   ///< τ* (as given)
  Vector12 wrench_achieved = Vector12::Zero();  ///< M F on all 12 rows, from the achieved forces
  Vector12 residual = Vector12::Zero();         ///< τ* − achieved on the controlled DOFs, 0 elsewhere
  DofSet dofs;                                  ///< the controlled DOFs
  Status status = Status::fallback;
  const char* reason = "not run";               ///< static text
  QpStatus qp_status = QpStatus::invalid_input;
  int qp_iterations = 0;
};

class Allocator {
 public:
  explicit Allocator(const Vehicle& vehicle, AllocatorSettings settings = {});

  /// The 12 × (N + 2M) allocation matrix at attitude rpy (roll, pitch, yaw rad) and the current
  /// servo angles (paper Eqs. 1 and 5). Allocates its result: not for the real-time path.
  Eigen::MatrixXd allocation_matrix(const Vector3& rpy) const;
  /// As allocation_matrix(), into a caller-sized 12 × (N + 2M) matrix; noexcept, no allocation.
  void allocation_matrix_into(const Vector3& rpy, Eigen::Ref<Eigen::MatrixXd> out) const noexcept;

  /// One allocation cycle: τ* (12, DOF order; only `dofs` are used), attitude rpy, control period
  /// dt_s (> 0; used by the servo fan and slew limits). Returns a reference to the internal result.
  const AllocationResult& allocate(const Vector12& tau_desired, DofSet dofs, const Vector3& rpy,
                                   double dt_s) noexcept;

  /// The first half of allocate(): builds this cycle's QP (rows, bounds, cone and polygon rows)
  /// without solving it; false (and a fallback result) on bad input. qp_problem() then views it:
  /// for benchmarks and oracle tests that solve the very same problem with other solvers.
  bool build_problem(const Vector12& tau_desired, DofSet dofs, const Vector3& rpy,
                     double dt_s) noexcept;
  QpProblemView qp_problem() const noexcept;

  /// Marks a thruster failed (forced to zero) or healthy again. Throws InputError on a bad index.
  void set_failed(int thruster, bool failed);
  bool failed(int thruster) const { return failed_.at(static_cast<std::size_t>(thruster)); }
  /// Sets the servo angles (rad, per thruster; ignored for fixed ones), e.g. from servo feedback.
  /// Angles outside their limits are clamped. Throws InputError on a size mismatch.
  void set_servo_angles(const Eigen::VectorXd& angles_rad);
  /// Takes the thrusters as at rest (the slew reference) and drops the solver's warm start.
  void reset() noexcept;

  int num_thrusters() const noexcept { return num_thrusters_; }
  int num_columns() const noexcept { return num_columns_; }
  /// Column of thruster k's (first) variable.
  int column(int thruster) const { return column_.at(static_cast<std::size_t>(thruster)); }
  const Vector12& dof_weights() const noexcept { return weights_; }
  double lever_arm_m() const noexcept { return lever_arm_m_; }
  /// Worst-case loss of reach of the inscribed polygon, 1 − cos(π / sides).
  double polygon_loss() const noexcept;
  const AllocationResult& last() const noexcept { return result_; }
  const std::vector<ThrustCurve>& curves() const noexcept { return curves_; }

 private:
  struct Thruster {
    bool articulated = false;
    Vector3 position = Vector3::Zero();
    Matrix3 base_rotation = Matrix3::Identity();  // thruster base frame → body
    Vector3 axis = Vector3::UnitZ();              // servo axis, base frame
    double min_N = 0.0, max_N = 0.0;              // effective hard limits
    double slew_N_per_s = kInf;
    double angle_min = 0.0, angle_max = 0.0, speed = 0.0;
    bool reversible = false;
  };

  void directions(int k, Vector3& d, Vector3& t) const noexcept;
  void fallback(const char* reason) noexcept;
  void finish_outputs(const Vector3& rpy, double dt_s) noexcept;

  AllocatorSettings settings_;
  int num_thrusters_ = 0;
  int num_columns_ = 0;
  std::vector<Thruster> thrusters_;
  std::vector<ThrustCurve> curves_;
  std::vector<int> column_;
  std::vector<bool> failed_;
  Vector12 weights_ = Vector12::Ones();
  double lever_arm_m_ = 1.0;
  std::vector<double> polygon_cos_, polygon_sin_;  // edge normals of the inscribed polygon

  // Workspaces (sized once).
  DenseQpSolver solver_;
  Eigen::MatrixXd m_;       // 12 × nc
  Eigen::MatrixXd ms_;      // rows of the controlled DOFs, weighted: up to 12 × nc
  Eigen::MatrixXd h_;       // nc × nc
  Eigen::VectorXd f_, lb_, ub_, b_;
  Eigen::MatrixXd a_;       // general inequality rows
  int rows_ = 0;            // general rows of the current problem
  Eigen::VectorXd angles_;  // current servo angles
  Eigen::VectorXd prev_forces_;  // last cycle's forces (zero at start: thrusters at rest)
  AllocationResult result_;
};

}  // namespace mvp
