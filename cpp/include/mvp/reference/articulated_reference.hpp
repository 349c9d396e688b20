#pragma once
// Offline reference for articulated-thruster allocation: the non-convex problem that the
// real-time Allocator (allocation/allocator.hpp, paper Eqs. 5–8) deliberately avoids, solved with
// Ipopt over a receding horizon, to measure what the convex formulation gives up. Offline only: it
// allocates, may throw, and takes milliseconds per cycle. Not for the vehicle loop.
//
// The problem (one window of H cycles t = 0 … H−1, starting from the servo angles α_prev applied
// last). Variables per cycle: every fixed thruster's force F_i, and for every articulated thruster
// k its signed force F_k along its thrust direction and its servo angle α_k:
//     minimise    Σ_t ‖W (τ*_{S,t} − M_S(Θ_t, α_t) F_t)‖² + ε ‖F_t‖²
//     subject to  fixed:        F_i ∈ effective_limits_N
//                 articulated:  F_k ∈ [−T_max, T_max] (reversible) or [0, T_max] (forward only),
//                               T_max = max |effective_limits_N|;
//                               α_k ∈ angle_limits_rad;
//                               |α_{k,t} − α_{k,t−1}| ≤ ω_k δt (servo rate; α_{k,−1} = α_prev)
//                 slew (finite slew_N_per_s): |F_{k,t} − F_{k,t−1}| ≤ slew·δt (on the signed force;
//                 the Allocator puts it on X), dropped at t = 0 if it conflicts with the hard limits
// M(Θ, α) F is the wrench of paper Eq. 1, the same column formula as the Allocator's: a unit force
// along d at r gives rows [R(Θ) d; T(Θ)(r × d); d; r × d] (x y z, roll pitch yaw, u v w, p q r); an
// articulated thruster's direction is d_k(α) = R_base Rot(axis, α) x̂ (one column, scaled by the
// signed F_k, instead of the Allocator's two columns X, Y in the current thruster frame). S = the
// controlled DOFs; W and ε as the Allocator's: W = Allocator::dof_weights() (1 for forces, 1/ℓ for
// moments by default), ε = regularization · max diag(M_Sᵀ W² M_S) at the window's first angles.
//
// Non-convexity. The wrench is bilinear-trigonometric in (F_k, α_k): F_k d_k(α_k). The objective is
// not convex, has saddles (F_k = 0 makes the gradient in α_k vanish: a thruster at rest "does not
// know" where to turn) and, with reversible thrusters, symmetric minima (F, α) ~ (−F, α ± π). Ipopt
// finds a local minimum. To make it a useful reference, every window is solved from several starts
// and the lowest objective is kept:
//   - the previous window's plan, shifted by one cycle (warm start; the receding horizon's memory);
//   - the plan of the real-time convex Allocator (vehicle as configured) run over the window from the
//     same state — a feasible point, so a window's objective is never above the convex plan's;
//   - a "slew to target" plan: the servos turn at full rate towards the angles of the static
//     (rate-free) least-squares solution in each thruster's base frame, forces by least squares.
// The convex plan itself is also a candidate, so a failed Ipopt run falls back to it.
// Receding horizon: solve, apply cycle 0 (projected onto its bounds, which then hold exactly), shift.
// The window sees the next H demands (preview): part of what the reference gains is anticipation.
//
// Ipopt (3.11 … 3.14, TNLP + IpoptApplication): exact gradient and exact Hessian (the Lagrangian's
// is the objective's; all constraints are linear, declared so), MUMPS, mu_strategy adaptive, user
// scaling (forces in units of their limit, the objective in units of T_max²: without it the force
// and angle blocks of the Hessian differ by ~T_max² and Ipopt crawls along the flat ε valley),
// tol = `tolerance` on that scaled problem, bound_push = bound_frac = 1e-6 (warm starts sit near
// bounds), max_iter = `max_iterations`, print_level = `print_level` (0: silent, banner suppressed),
// no options file read.
//
// The comparison (compare_articulated) runs, per manoeuvre, (a) the real-time convex Allocator cycle
// by cycle as configured, (b) this reference with reversible thrusters and (c) this reference with
// forward thrust only, and reports the RMS and max of the weighted wrench error ‖W(τ*_S − τ_S)‖ per
// cycle. (c) − (b) is what reverse thrust buys; (a) − (c) is what convexification (one-step fan,
// inscribed polygon, no preview, no turning at zero thrust) costs.
// The convex run's wrench is that of its commands through the thrust curves (achieved_forces_N); the
// reference's is that of its forces (ideal actuators: it is a bound, not a vehicle model).

#include <memory>
#include <string>
#include <vector>

#include "mvp/allocation/allocator.hpp"
#include "mvp/config/vehicle.hpp"
#include "mvp/core/dof.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

/// Which thrust directions the reference allows its articulated thrusters.
enum class ReferenceThrust {
  as_configured,  ///< each thruster's `articulation.reversible`
  forward_only,   ///< 0 ≤ F ≤ T_max (the paper's choice, Eq. 6)
  reversible,     ///< −T_max ≤ F ≤ T_max
};
const char* to_string(ReferenceThrust thrust) noexcept;
/// `as_configured`, `forward_only` or `reversible`; InputError naming `path` otherwise.
ReferenceThrust reference_thrust_from_string(const std::string& name,
                                             const std::string& path = "thrust");

struct ReferenceSettings {
  /// Cycles per window H (≥ 1); the window shrinks at the end of a sequence.
  int horizon = 4;
  ReferenceThrust thrust = ReferenceThrust::reversible;
  /// W, ε (regularization) and the convex seed's settings: as the Allocator's.
  AllocatorSettings allocator{};
  /// Start every window also from the convex Allocator's plan (and keep that plan as a candidate).
  bool convex_seed = true;
  /// Start every window also from the "slew to target" plan.
  bool target_seed = true;
  int max_iterations = 200;  ///< Ipopt max_iter per start (≥ 1)
  double tolerance = 1e-8;   ///< Ipopt tol, on the scaled problem (> 0)
  int print_level = 0;       ///< Ipopt print_level, 0 … 12 (0: silent)
};

/// The best plan of one window.
struct ReferencePlan {
  Eigen::MatrixXd forces_N;          ///< H × N: signed force per cycle and thruster, N
  Eigen::MatrixXd servo_angles_rad;  ///< H × N: servo angle per cycle (0 for fixed thrusters), rad
  Eigen::VectorXd weighted_error;    ///< H: ‖W(τ*_S − τ_S)‖ per cycle
  double objective = 0.0;            ///< the window's objective (with ε‖F‖²)
  /// Which candidate won: the Ipopt solution from the `warm`, `convex` or `target` start, or the
  /// `convex plan` itself (Ipopt did not improve on it: typically a reachable demand, where the
  /// two differ only in the ε‖F‖² term).
  std::string start;
  int ipopt_status = 0;              ///< Ipopt's ApplicationReturnStatus of the winner (0: solved)
  int iterations = 0;                ///< Ipopt iterations, all starts
  bool solved = false;               ///< at least one start converged (solved or acceptable)
};

/// A run over a sequence of T cycles (reference or convex allocator).
struct AllocationRun {
  Eigen::MatrixXd forces_N;          ///< T × N applied forces, N
  Eigen::MatrixXd servo_angles_rad;  ///< T × N servo angles after each cycle, rad
  Eigen::MatrixXd wrench_achieved;   ///< T × 12, DOF order
  Eigen::MatrixXd residual;          ///< T × 12: τ* − achieved on the controlled DOFs, 0 elsewhere
  Eigen::VectorXd weighted_error;    ///< T: ‖W residual‖
  double rms_error = 0.0;            ///< √(mean weighted_error²)
  double max_error = 0.0;
  double max_rate_violation = 0.0;   ///< max(0, |Δα| − ω δt) over cycles and thrusters, rad
  double max_angle_violation = 0.0;  ///< beyond angle_limits_rad, rad
  double max_force_violation = 0.0;  ///< beyond the force limits of the run's thrust mode, N
  int windows = 0;                   ///< Ipopt windows (0 for the convex allocator)
  int unsolved_windows = 0;          ///< windows where no Ipopt start converged
  int iterations = 0;                ///< Ipopt iterations, all windows and starts
  double time_s = 0.0;               ///< wall time of the run
};

class ArticulatedReference {
 public:
  /// Throws InputError on bad settings or a vehicle without thrusters.
  explicit ArticulatedReference(const Vehicle& vehicle, ReferenceSettings settings = {});
  ~ArticulatedReference();
  ArticulatedReference(ArticulatedReference&&) noexcept;
  ArticulatedReference& operator=(ArticulatedReference&&) noexcept;
  ArticulatedReference(const ArticulatedReference&) = delete;
  ArticulatedReference& operator=(const ArticulatedReference&) = delete;

  /// Receding horizon over T cycles. wrenches: T × 12 desired wrenches τ*_t (DOF order; only `dofs`
  /// are used); attitudes: T × 3 or 1 × 3 (roll, pitch, yaw) rad; dt_s > 0; initial_angles_rad: N
  /// (clamped into the angle limits; empty: all 0). The thrusters start at rest (forces 0) for the
  /// slew limits, as the Allocator's. Throws InputError on bad shapes or values.
  AllocationRun run(const Eigen::MatrixXd& wrenches, DofSet dofs, const Eigen::MatrixXd& attitudes,
                    double dt_s, const Eigen::VectorXd& initial_angles_rad = {});

  /// One window (its H = rows of `wrenches`, whatever settings().horizon says), from servo angles
  /// angles_rad (N). previous_forces_N (N, or empty: none) only feeds the slew limits.
  ReferencePlan solve_window(const Eigen::MatrixXd& wrenches, DofSet dofs,
                             const Eigen::MatrixXd& attitudes, double dt_s,
                             const Eigen::VectorXd& angles_rad,
                             const Eigen::VectorXd& previous_forces_N = {});

  const ReferenceSettings& settings() const noexcept;
  int num_thrusters() const noexcept;
  /// W (12, DOF order), the Allocator's.
  const Vector12& dof_weights() const noexcept;
  /// Force limits of thruster k in this reference's thrust mode, N.
  Limits force_limits(int thruster) const;
  Limits angle_limits(int thruster) const;
  /// ω δt bound per cycle is speed_rad_s(k) · dt; 0 for fixed thrusters.
  double speed_rad_s(int thruster) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The real-time convex Allocator run cycle by cycle over the same inputs as
/// ArticulatedReference::run (vehicle as configured), its results in the same form.
AllocationRun run_convex(const Vehicle& vehicle, const Eigen::MatrixXd& wrenches, DofSet dofs,
                         const Eigen::MatrixXd& attitudes, double dt_s,
                         const AllocatorSettings& settings = {},
                         const Eigen::VectorXd& initial_angles_rad = {});

/// A named sequence of desired wrenches.
struct Manoeuvre {
  std::string name;
  std::string description;
  Eigen::MatrixXd wrenches;   ///< T × 12, DOF order (N, N·m)
  Eigen::MatrixXd attitudes;  ///< T × 3 or 1 × 3, rad
};

/// Seven manoeuvres for the paper's articulated AUV (examples/articulated_auv, mode flight5 = u z
/// roll pitch yaw), each `cycles` long at period dt_s: steady_surge, heave_step, pitch_up, roll_step,
/// yaw_reversal, combined_sine (surge + yaw + heave sinusoids at a small constant attitude) and
/// surge_reversal (backing up: reverse thrust, or a > 90° servo swing). Magnitudes are chosen for
/// that vehicle (25 N stern thrusters, 35 N bow thrusters). Throws InputError if cycles < 2.
std::vector<Manoeuvre> articulated_auv_manoeuvres(int cycles = 60, double dt_s = 0.1);

/// One manoeuvre's comparison.
struct ComparisonRow {
  std::string manoeuvre;
  int cycles = 0;
  double demand_rms = 0.0;        ///< √(mean ‖W τ*_S‖²): the scale of the errors
  AllocationRun convex;           ///< (a) the real-time Allocator, as configured
  AllocationRun reference;        ///< (b) Ipopt, reversible
  AllocationRun reference_forward;///< (c) Ipopt, forward thrust only
};

/// Runs (a), (b), (c) on every manoeuvre, all from servo angles 0. `settings.thrust` is ignored
/// ((b) and (c) set it); settings.allocator also configures (a).
std::vector<ComparisonRow> compare_articulated(const Vehicle& vehicle, DofSet dofs,
                                               const std::vector<Manoeuvre>& manoeuvres,
                                               double dt_s, const ReferenceSettings& settings = {});

}  // namespace mvp
