#pragma once
// Thrust-curve calibration: fit the static force F(u, V) (N) of a thruster from bench data, as a
// function of the normalised command u (what the vehicle sends, in [command_min, command_max],
// typically [−1, 1]; PWM is mapped before: u = (PWM − neutral) / half_range) and of the supply
// voltage V (V), in a form the controller can trust and the vehicle config can carry (ThrustCurve).
//
// Model, per branch (forward u > 0: σ = +1, extent e = command_max; reverse u < 0: σ = −1,
// e = −command_min). With a = σu ≥ 0 the distance from neutral,
//
//   F(u, V) = 0                                    for a ≤ d(V)         (dead band)
//   F(u, V) = σ · F_s · P(s, t)                     for a > d(V)
//   s = (a − b) / (e − b) ∈ [0, 1],  t = (V − V_lo) / (V_hi − V_lo) ∈ [0, 1]
//   P(s, t) = Σ_{k=0..n} Σ_{j=0..p} c_kj · B_k^n(s) · B_j^p(t),   c_kj = Σ_{l ≤ k} δ_lj
//
// B are Bernstein polynomials, n the degree in u, p the degree in V (0 for data at one voltage),
// F_s the branch's largest |F| in the data (scales the unknowns to O(1)), d(V) ≥ 0 the dead-band
// edge (a polynomial of degree ≤ 1 in V fitted to the per-voltage edges) and b = min d(V) over
// [V_lo, V_hi] the base of the Bernstein domain.
//
// Monotone by construction: the unknowns are δ_lj with Ceres bounds δ_0j ≥ 0 (the force at the
// dead-band edge, ≥ 0) and δ_lj ≥ kMinIncrement > 0 for l ≥ 1. Then for every t ∈ [0, 1]
//   ∂P/∂s = n Σ_k (Σ_j δ_{k+1,j} B_j^p(t)) B_k^{n−1}(s) > 0   on s ∈ [0, 1],
// so each voltage slice rises strictly from its dead band to the end of the command range, and a
// linear interpolation of two slices (what ThrustCurve::set_voltage does) is monotone too (every
// slice is monotone on [b, e] ⊇ [d(V), e]). With `continuous_at_dead_band` the δ_0j are held at 0
// by a ceres::SubsetManifold (F → 0 at the edge; otherwise F may jump there, as in the T200 data,
// where the force below 300 RPM is set to 0).
//
// Pieces (single-voltage fits, p = 0): where one polynomial of degree ≤ kMaxCurveDegree cannot
// follow the data within `piece_target` (the T200 18 V reverse table has a 1.7 N step between two
// neighbouring samples), interior knots b < k₁ < … < e split the branch, greedily one at a time
// (the knot among the midpoints next to the 4 worst residuals that lowers the max error most, kept
// only if it lowers it by at least 10 %), up to `max_pieces`. The increments then run on through the pieces: δ₀, then the n_q increments of
// each piece q, all ≥ their bounds, so the pieces join continuously and the whole branch is
// monotone by the same certificate. Such a branch is written as ThrustCurvePieces.
//
// Fit: robust (Huber / Cauchy / soft-L1, scale a fraction of F_s) bounded least squares with Ceres;
// then, by default, Lawson's iteratively reweighted least squares over the inliers, which tends to
// the minimax (Chebyshev) fit: the controller cares about the worst error, and bench tables carry
// single points 1 % off their neighbours that a least-squares fit splits with them.
// The dead-band edge of each voltage is chosen by profiling the robust cost over the midpoints
// between neighbouring commands; the degree n by K-fold cross-validation (or given).
//
// Setup and bad input throw InputError (`path = value: expected`). Offline tool: allocates freely.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mvp/actuators/thrust_curve.hpp"

namespace mvp {

enum class RobustLoss { none, huber, cauchy, soft_l1 };
/// What the final fit minimises: the robust least-squares cost, or (minimax) the largest error
/// over the inliers (samples whose robust-fit residual is within `outlier_threshold`).
enum class ThrustObjective { least_squares, minimax };
const char* to_string(ThrustObjective objective) noexcept;
const char* to_string(RobustLoss loss) noexcept;
/// "none", "huber", "cauchy" or "soft_l1"; InputError otherwise.
RobustLoss robust_loss_from_string(const std::string& name, const std::string& path = "loss");

/// Lower bound on the Bernstein increments δ_lj (l ≥ 1), in units of F_s: keeps dF/du > 0 strictly.
constexpr double kMinIncrement = 1e-7;

/// Tabulated bench data: one sample per row. Sizes must agree.
struct ThrustData {
  Eigen::VectorXd command;    ///< normalised command u (dimensionless)
  Eigen::VectorXd force_N;    ///< static force, N (negative in reverse)
  /// Supply voltage of each sample, V; empty (or all NaN) when unknown: a single-voltage fit.
  Eigen::VectorXd voltage_V;
};

struct ThrustFitOptions {
  /// Bernstein degree n in u of each branch, 1..kMaxCurveDegree; 0: chosen by cross-validation.
  int degree = 0;
  int min_degree = 2;   ///< range searched by cross-validation
  int max_degree = 15;  ///< ≤ kMaxCurveDegree
  int folds = 5;        ///< K of K-fold cross-validation (≥ 2)
  /// Tolerance of the degree choice: the lowest degree whose CV score is within (1 + tol) × best.
  double degree_tolerance = 0.0;
  /// Degree p of the surface in V (data at ≥ 2 voltages); −1: min(2, voltages − 1).
  int degree_voltage = -1;
  /// Degree of the dead-band edges d(V) in V (0 or 1; capped at voltages − 1).
  int dead_band_degree_voltage = 1;
  RobustLoss loss = RobustLoss::huber;
  double loss_scale = 0.01;  ///< robust-loss scale, a fraction of the branch's full thrust F_s
  ThrustObjective objective = ThrustObjective::minimax;
  /// Minimax: samples whose robust-fit residual exceeds this (fraction of F_s) are outliers, left out.
  double outlier_threshold = 0.05;
  int minimax_iterations = 60;  ///< Lawson iterations of the minimax refinement
  /// Minimax tolerance band of a sample: σ = clamp(relative · |F|, absolute / 4, absolute), in
  /// units of F_s; the refinement minimises max |residual| / σ (the worst error against its band).
  double minimax_absolute = 0.01;
  double minimax_relative = 0.05;
  /// Fit the dead band (profile search); false: use dead_band_min / dead_band_max as given.
  bool fit_dead_band = true;
  double dead_band_min = 0.0;  ///< command, ≤ 0 (used when fit_dead_band is false)
  double dead_band_max = 0.0;  ///< command, ≥ 0 (used when fit_dead_band is false)
  /// The force tends to 0 at the dead-band edge (no jump): δ_0j held at 0 by a SubsetManifold.
  bool continuous_at_dead_band = false;
  /// |command| from which each branch is certified monotone (the Bernstein base b), at most its
  /// dead-band edge; NaN: the lowest fitted edge. A voltage table of per-voltage fits sets it to the
  /// lowest edge of the entry and its neighbours, so that the runtime's linear interpolation of two
  /// entries (whose dead band is interpolated too) is monotone beyond the interpolated edge.
  double monotone_from_forward = std::numeric_limits<double>::quiet_NaN();
  double monotone_from_reverse = std::numeric_limits<double>::quiet_NaN();
  double command_min = -1.0;  ///< lowest command the vehicle sends (≤ 0)
  double command_max = 1.0;   ///< highest command the vehicle sends (> 0)
  int max_iterations = 200;   ///< Ceres iterations per solve
  /// Most pieces per branch (1: one polynomial; ≤ kMaxCurvePieces); single-voltage fits only.
  int max_pieces = 1;
  /// A knot is added while the branch's largest residual over its inliers exceeds this
  /// (fraction of F_s).
  double piece_target = 0.008;
};

/// The fitted surface of one branch (see the file comment for the symbols).
struct ThrustBranchFit {
  double sign = 1.0;            ///< σ: +1 forward, −1 reverse
  bool present = false;         ///< false: no data on this side (command range stops at 0)
  int degree = 0;               ///< n (of the first piece; later pieces may have lower degrees)
  int degree_voltage = 0;       ///< p
  double extent = 1.0;          ///< e: |command| at the end of the range
  double base = 0.0;            ///< b: |command| where the Bernstein domain starts
  double force_scale_N = 1.0;   ///< F_s, N
  /// c_kj · F_s, N: Bernstein coefficients in s (rows k = 0..n) and V (columns j = 0..p).
  Eigen::MatrixXd coefficients_N;
  /// Piecewise branch (pieces.size() > 1): knots |command| b = k₀ < k₁ < … < k_P = e and the
  /// Bernstein coefficients (N, as coefficients_N: σF) of each piece; coefficients_N is then the
  /// first piece. One piece: knots {b, e}, pieces {coefficients_N} (p = 0) or empty (p > 0).
  std::vector<double> knots;
  std::vector<std::vector<double>> pieces;
  /// d(t) = Σ_i dead_band_coefficients[i] tⁱ, |command| of the dead-band edge (monomial in t).
  Eigen::VectorXd dead_band_coefficients;
  std::vector<double> dead_band_voltages_V;  ///< voltages of the per-voltage dead-band estimates
  std::vector<double> dead_band_estimates;   ///< |command| of each voltage's profiled edge
  std::vector<int> cv_degrees;               ///< degrees tried by cross-validation (empty: given)
  std::vector<double> cv_scores;             ///< their mean held-out robust loss (units of F_s²)
  int samples = 0;                           ///< data points on this side (dead band included)
  double rms_N = 0.0;                        ///< fit residuals over this side's samples, N
  double max_abs_N = 0.0;
  int outliers = 0;                          ///< samples left out of the minimax refinement
  int iterations = 0;                        ///< Ceres iterations of the final fit
  std::string termination;                   ///< Ceres termination message of the final solve
};

class ThrustFit {
 public:
  ThrustBranchFit forward, reverse;
  double command_min = -1.0, command_max = 1.0;
  /// Voltage range of the data, V (NaN for a single-voltage fit without a voltage).
  double voltage_min_V = std::numeric_limits<double>::quiet_NaN();
  double voltage_max_V = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> voltages_V;  ///< distinct data voltages, increasing (empty: unknown)

  bool voltage_aware() const noexcept { return voltages_V.size() > 1; }
  /// F(u, V) in N from the Bernstein surface (u clamped to the command range; V may lie outside
  /// the data's range: extrapolation). V is ignored by a single-voltage fit.
  double force(double command, double voltage_V) const;
  /// Dead band [d₋, d₊] (commands) at V.
  std::pair<double, double> dead_band(double voltage_V) const;
  /// The slice at V with its dead band, ready for ThrustCurve: each branch in Bernstein form
  /// (ThrustCurvePieces; one piece on [base, extent] unless the fit has several), the basis the fit
  /// solves in, whose coefficients are forces (N) a person can read and round. voltage_V of the
  /// shape is V (NaN if the fit has none).
  ThrustCurveShape shape(double voltage_V) const;
  /// A thrust_curve block: one shape (single voltage, or `voltages` of size 1), or a voltage table
  /// at `voltages` (increasing, 2..kMaxCurveVoltages; empty: the data voltages).
  ThrustCurveSpec spec(const std::vector<double>& voltages = {},
                       double nominal_voltage_V = std::numeric_limits<double>::quiet_NaN()) const;
};

/// Fits the thrust surface to `data`; throws InputError on bad data or options.
ThrustFit fit_thrust_curve(const ThrustData& data, const ThrustFitOptions& options = {});

/// Bernstein coefficients (degree n = size − 1) of a polynomial on s ∈ [0, 1] → monomial
/// coefficients in s, low → high.
std::vector<double> bernstein_to_monomial(const std::vector<double>& bernstein);
/// Σ aₘ (α + β u)ᵐ as monomial coefficients in u, low → high.
std::vector<double> compose_affine(const std::vector<double>& monomial, double alpha, double beta);

}  // namespace mvp
