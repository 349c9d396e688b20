#pragma once
// Identification of the vehicle's model from logged motion and input (Ceres), offline tool.
//
// The model is the simulator's own (simulation/simulator.hpp), in still water:
//     M ν̇ + C_RB(ν)ν + C_A(ν)ν + D_l ν + D_q (|ν| ∘ ν) + g(η) = τ_f + b
// with the log's body velocities ν (u v w p q r, FRD) and attitude, τ_f the commanded body wrench τ*
// delayed by d and passed through the thrusters' first-order lag, T τ̇_f = τ*(t − d) − τ_f (exactly the
// simulator's per-thruster lag, which is linear, so it commutes with the fixed thrusters' geometry),
// and b an optional constant wrench bias (net buoyancy or trim the vehicle file does not know).
//
// The DOFs being identified (a set S of one to three velocity DOFs, e.g. {u}, {v, r} or {w, q}) are
// simulated; the other DOFs' velocities and the attitude come from the log. Per DOF i in S the
// parameters are the total inertia M_ii = M_RB,ii + M_A,ii (the added mass M_A,ii = M_ii − M_RB,ii
// enters C_A as in the simulator), D_l,ii, D_q,ii and b_i; shared by S: the lag T and the delay d.
// Everything else (rigid body, off-diagonal M_A / D terms, restoring g(η) from the simulator at the
// logged pose) is taken from the vehicle. Neglected: the ocean current, and M_S,other ν̇_other (the
// inertia coupling to DOFs outside S; zero for a diagonal M_A with the origin at the CG, as in every
// example vehicle).
//
// Output error with multiple shooting: each fit segment is cut into intervals of `shoot_s`; each
// interval starts from free initial states (ν_S and τ_f,S), is integrated with RK4 (sub-steps of at most
// substep_s) and compared with the measured ν_S at every sample, residuals normalised by each DOF's
// noise level (estimated from second differences); continuity between intervals is a weighted
// residual. A robust loss bounds the effect of outliers; bounds keep the model physical (M_ii > 0,
// damping ≥ 0, T and d in their ranges). The parameter covariance (ceres::Covariance, scaled by the
// fit's residual variance) gives σ and correlations.

#include <string>
#include <utility>
#include <vector>

#include "mvp/calibration/thrust_fit.hpp"  // RobustLoss
#include "mvp/config/vehicle.hpp"
#include "mvp/core/dof.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

/// Uniformly sampled log data (resampled by the reader), N samples of period dt_s.
struct IdentificationData {
  double dt_s = 0.05;
  Eigen::MatrixXd pose;      ///< N×6 x y z roll pitch yaw (NED, ZYX Euler), m and rad
  Eigen::MatrixXd velocity;  ///< N×6 measured body velocities u v w p q r, m/s and rad/s
  Eigen::MatrixXd wrench;    ///< N×6 commanded body wrench τ* (X Y Z K M N), N and N·m, at the samples
  /// Fit segments, [begin, end) sample ranges (each at least 4 samples).
  std::vector<std::pair<int, int>> segments;
};

struct IdentificationOptions {
  std::vector<Dof> dofs;              ///< velocity DOFs identified together (1..3 of u v w p q r)
  bool fit_inertia = true;
  bool fit_linear_damping = true;
  bool fit_quadratic_damping = true;
  bool fit_bias = false;
  bool fit_lag = true;
  bool fit_delay = true;
  double lag_s = 0.05;                ///< initial (or fixed) thruster time constant T, s
  double delay_s = 0.0;               ///< initial (or fixed) input delay d, s
  double min_lag_s = 0.02;            ///< lower bound of T (RK4 steps then stay ≤ 1.25 T)
  double max_lag_s = 2.0;
  double max_delay_s = 0.5;
  double shoot_s = 2.0;               ///< multiple-shooting interval, s
  double substep_s = 0.025;           ///< largest RK4 step, s
  double continuity_weight = 10.0;    ///< weight of the continuity residuals (units of the noise)
  RobustLoss loss = RobustLoss::huber;
  double loss_scale = 3.0;            ///< robust-loss scale, units of the noise σ
  int max_iterations = 100;
  double correlation_threshold = 0.95;  ///< |ρ| above: the pair is reported as not separable
};

/// The identified model parameters of the DOFs in S, plus the shared lag and delay.
struct IdentifiedModel {
  std::vector<Dof> dofs;
  Eigen::VectorXd inertia;            ///< M_ii, kg or kg·m² (per DOF of `dofs`)
  Eigen::VectorXd linear_damping;     ///< D_l,ii
  Eigen::VectorXd quadratic_damping;  ///< D_q,ii
  Eigen::VectorXd bias;               ///< b_i, N or N·m
  double lag_s = 0.05;
  double delay_s = 0.0;
};

struct IdentificationResult {
  IdentifiedModel model;
  /// Parameter names (`M_u`, `Dl_u`, `Dq_u`, `b_u`, ..., `lag_s`, `delay_s`), values, 1σ (NaN where
  /// the parameter was held fixed or the covariance could not be computed) and correlations.
  std::vector<std::string> names;
  Eigen::VectorXd values;
  Eigen::VectorXd sigma;
  Eigen::MatrixXd correlation;
  bool covariance_ok = false;
  /// Pairs of fitted parameters the data cannot separate: `|ρ(a, b)| = 0.97: ...`.
  std::vector<std::string> not_separable;
  Eigen::VectorXd noise_std;          ///< per DOF of S: the measurement noise level used
  double rms_normalised = 0.0;        ///< RMS output residual over the fit, units of noise σ
  int residuals = 0;
  int iterations = 0;
  std::string termination;
};

/// Identifies the model (header comment). Throws InputError naming the field on bad data or options
/// (sizes, non-finite values, segments out of range or too short, DOFs not velocity DOFs).
IdentificationResult identify_model(const Vehicle& vehicle, const IdentificationData& data,
                                    const IdentificationOptions& options);

/// Open-loop simulation of the model over samples [begin, end): starts from the measured ν_S at
/// `begin` and τ_f = τ*(begin − d); returns (end − begin)×|S| predicted velocities of the DOFs in S.
Eigen::MatrixXd simulate_model(const Vehicle& vehicle, const IdentificationData& data,
                               const IdentifiedModel& model, int begin, int end,
                               double substep_s = 0.025);

/// The vehicle with the model's DOFs' diagonal terms replaced: M_A,ii = M_ii − M_RB,ii, D_l,ii,
/// D_q,ii (what a later DOF group's Coriolis and damping then use, and what the vehicle file gets).
Vehicle apply_model(const Vehicle& vehicle, const IdentifiedModel& model);

/// The model's ν̇_S at one state (for checks against the simulator): ν (6), pose (6), τ_f (6).
Eigen::VectorXd model_acceleration(const Vehicle& vehicle, const IdentifiedModel& model,
                                   const Vector6& velocity, const Vector6& pose,
                                   const Vector6& wrench);

}  // namespace mvp
