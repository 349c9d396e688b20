#pragma once
// Thrust curves: the static force F(u) (N) a thruster gives for a command u (normalised, typically
// [−1, 1]), as fitted from bench data (paper Eq. 4: F = Σ aᵢ uⁱ), and its inversion u(F) for the
// allocator's forces.
//
// A curve is piecewise:  F(u) = rev(u)   for u_min ≤ u < d₋      (reverse branch)
//                        F(u) = 0        for d₋ ≤ u ≤ d₊, and at u = 0 (dead band; a stopped motor)
//                        F(u) = fwd(u)   for d₊ < u ≤ u_max      (forward branch)
// where fwd and rev are polynomials in u (one polynomial for both when the data are symmetric) and
// [d₋, d₊] ∋ 0 is the dead band ([0, 0] when there is none).
//
// A branch may instead be piecewise (ThrustCurvePieces): up to kMaxCurvePieces polynomials in
// Bernstein form between knots k₀, k₁, …, k_P (commands, from the dead-band side outwards, the last
// the end of the command range): on piece j, with s = (u − k_j) / (k_{j+1} − k_j) ∈ [0, 1],
//   F(u) = Σ_i b_ji · B_i^n(s),   B_i^n(s) = C(n, i) sⁱ (1 − s)ⁿ⁻ⁱ.
// The pieces join continuously (b_j,last = b_{j+1},0). Between the dead-band edge and k₀ (k₀ may
// lie nearer neutral than the edge, never beyond it) F holds b_00. A branch whose coefficients
// move away from 0 (non-decreasing forward, non-increasing reverse) is monotone: a Bernstein
// polynomial's derivative is n Σ (b_{i+1} − b_i) B_i^{n−1}(s). Calibration fits write this form
// where one polynomial of degree ≤ kMaxCurveDegree cannot follow the data (a kink in the bench
// table); it is evaluated with de Casteljau's algorithm (stable at any degree).
//
// Real fits are often not monotonic over the whole command range (a T200 fit peaks at 48.48 N at
// u = 0.920). Only the monotone part of each branch next to the dead band is used: the forward branch
// runs from d₊ up to the first maximum of fwd (or u_max), the reverse one from d₋ down to the first
// minimum of rev (or u_min). Their ends give the achievable force range [min_force_N, max_force_N].
//
// Inversion (`command`) is exact to 1e-9 N for any reachable force, by safeguarded Newton inside a
// bracket from a precomputed table; it never fails: an unreachable force gives the nearest reachable
// one, flagged saturated; a request of exactly 0 N gives u = 0; a non-zero request smaller than the
// force at the dead-band edge jumps the dead band (u = d₊ or d₋). NaN/Inf gives u = 0, `fallback`.
//
// Voltage-aware curves carry one shape per supply voltage; set_voltage(V) interpolates the force
// (F = (1 − w) F_a(u) + w F_b(u) beyond the dead band) and the dead band linearly between the two
// nearest voltages; for polynomial shapes this is the same as interpolating the coefficients. A
// weighted sum of two branches rising away from neutral rises too, so monotone entries give a
// monotone curve at every voltage.
//
// Supply current: a shape may carry the current the thruster draws against the command at its
// voltage (a bench table's current column, ThrustCurveCurrent). current_A(u) interpolates the table
// linearly in u (held at its end rows outside it) and, on a voltage-aware curve, between the two
// nearest voltages with the force's weight; power_W(u) is that current times the curve's voltage
// (the shape's voltage_V, or the voltage set_voltage() chose). Either every shape has a table or
// none; without one both return NaN (not 0: no model is not no current).
//
// force(), command(), current_A(), power_W() and set_voltage() allocate nothing and throw nothing
// (real-time safe).

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "mvp/core/status.hpp"
#include "mvp/core/types.hpp"

namespace mvp {

/// Most pieces of a piecewise branch (ThrustCurvePieces).
constexpr int kMaxCurvePieces = 4;

/// A piecewise branch in Bernstein form (see the file comment). Empty: not used.
struct ThrustCurvePieces {
  /// Commands k₀ … k_P from the dead-band side outwards (increasing forward, decreasing reverse);
  /// k_P is the end of the command range on the branch's side.
  std::vector<double> knots;
  /// Bernstein coefficients of each piece, N (degree = size − 1 ≤ kMaxCurveDegree).
  std::vector<std::vector<double>> bernstein;

  bool empty() const { return knots.empty() && bernstein.empty(); }
  bool operator==(const ThrustCurvePieces& o) const {
    return knots == o.knots && bernstein == o.bernstein;
  }
};

/// Current drawn against the command at one supply voltage (YAML: `current: {command, current_A}`).
/// Empty: not given.
struct ThrustCurveCurrent {
  std::vector<double> command;    ///< commands, strictly increasing, within the command range
  std::vector<double> current_A;  ///< supply current at each command, A (>= 0)

  bool empty() const { return command.empty() && current_A.empty(); }
  bool operator==(const ThrustCurveCurrent& o) const {
    return command == o.command && current_A == o.current_A;
  }
};

/// The curve at one supply voltage, as written in the vehicle YAML.
struct ThrustCurveShape {
  /// One polynomial for both directions, coefficients low → high degree (N per uⁱ). Either this or
  /// both `forward` and `reverse`.
  std::vector<double> coefficients;
  std::vector<double> forward;  ///< polynomial for u > dead_band_max
  std::vector<double> reverse;  ///< polynomial for u < dead_band_min
  /// The forward / reverse branch piecewise instead (YAML: `forward: {knots, bernstein}`); a
  /// branch is given either as a polynomial or as pieces.
  ThrustCurvePieces forward_pieces, reverse_pieces;
  double dead_band_min = 0.0;   ///< command; ≤ 0
  double dead_band_max = 0.0;   ///< command; ≥ 0
  double voltage_V = std::numeric_limits<double>::quiet_NaN();  ///< supply voltage (NaN: unstated)
  /// Supply current against command at voltage_V (empty: no power model).
  ThrustCurveCurrent current;

  bool operator==(const ThrustCurveShape& o) const;
};

/// The `thrust_curve` block of a thruster.
struct ThrustCurveSpec {
  double command_min = -1.0;  ///< lowest command the vehicle sends
  double command_max = 1.0;   ///< highest command the vehicle sends
  /// One shape (a plain curve), or several at increasing voltage_V (a voltage-aware curve).
  std::vector<ThrustCurveShape> shapes;
  /// Voltage used until set_voltage() is called (voltage-aware curves only; NaN: the first shape's).
  double nominal_voltage_V = std::numeric_limits<double>::quiet_NaN();

  bool voltage_aware() const { return shapes.size() > 1; }
  bool operator==(const ThrustCurveSpec& o) const;
};

/// What command() gives.
struct ThrustCommand {
  double command = 0.0;       ///< to send, within the curve's usable command range
  double force_N = 0.0;       ///< force that command gives (what is actually achieved)
  bool saturated = false;     ///< the requested force was not reachable (|force_N − request| > 1e-9)
  Status status = Status::ok; ///< ok, saturated, or fallback (non-finite request)
};

class ThrustCurve {
 public:
  /// Validates the spec; throws ConfigError naming `path` (e.g. `thrusters[2].thrust_curve`).
  explicit ThrustCurve(const ThrustCurveSpec& spec, const std::string& path = "thrust_curve");
  /// A plain polynomial curve (coefficients low → high degree), no dead band.
  explicit ThrustCurve(const std::vector<double>& coefficients, double command_min = -1.0,
                       double command_max = 1.0);

  /// F(u) in N; u is clamped to [command_min, command_max] first. F(0) = 0.
  double force(double command) const noexcept;
  /// dF/du (N per unit command) at u (0 inside the dead band).
  double slope(double command) const noexcept;
  /// The command for a force request (see the file comment).
  ThrustCommand command(double force_N) const noexcept;

  /// Achievable force range (N) on the monotone branches.
  double min_force_N() const noexcept { return rev_.f_far; }
  double max_force_N() const noexcept { return fwd_.f_far; }
  /// Smallest non-zero forward force and largest (closest to 0) reverse force: the dead-band edges.
  double min_forward_force_N() const noexcept { return fwd_.f_near; }
  double max_reverse_force_N() const noexcept { return rev_.f_near; }
  /// Commands at the ends of the monotone branches (where min/max force are reached).
  double min_usable_command() const noexcept { return rev_.u_far; }
  double max_usable_command() const noexcept { return fwd_.u_far; }
  double dead_band_min() const noexcept { return rev_.u_near; }
  double dead_band_max() const noexcept { return fwd_.u_near; }
  double command_min() const noexcept { return command_min_; }
  double command_max() const noexcept { return command_max_; }

  /// True when the shapes carry current tables (current_A and power_W are then finite).
  bool has_current() const noexcept { return has_current_; }
  /// Supply current (A) at command u (clamped to the command range); NaN without current tables.
  double current_A(double command) const noexcept;
  /// Electrical power (W): current_A(u) × voltage_V(); NaN without current tables or a voltage.
  double power_W(double command) const noexcept;

  bool voltage_aware() const noexcept { return num_shapes_ > 1; }
  /// Current supply voltage (NaN for a plain curve without one).
  double voltage_V() const noexcept { return voltage_V_; }
  /// Re-evaluates the curve at supply voltage V. Outside the table's voltages the nearest table
  /// voltage is used and `saturated` returned; non-finite V keeps the current curve, `fallback`.
  /// A plain curve ignores the call and returns ok.
  Status set_voltage(double voltage_V) noexcept;

  const ThrustCurveSpec& spec() const noexcept { return spec_; }

 private:
  using Coeffs = std::array<double, kMaxCurveDegree + 1>;
  static constexpr int kTableSize = 33;

  // One shape's branch: a polynomial in u (pieces == 0) or piecewise Bernstein.
  struct Form {
    int pieces = 0;
    Coeffs c{};
    int degree = 0;
    std::array<double, kMaxCurvePieces + 1> knots{};
    std::array<Coeffs, kMaxCurvePieces> bern{};
    std::array<int, kMaxCurvePieces> bern_degree{};
    void evaluate(double u, double& value, double& derivative) const noexcept;
  };
  // The active branch: (1 − w) · form a + w · form b (shapes_[a|b].fwd or .rev by sign); u runs
  // from u_near (dead-band edge) to u_far; sign = +1 forward, −1 reverse.
  struct Branch {
    int a = 0, b = 0;
    double w = 0.0;
    double sign = 1.0;
    double u_near = 0.0, u_far = 0.0;
    double f_near = 0.0, f_far = 0.0;
    std::array<double, kTableSize> u_table{}, f_table{};  // monotone samples, near → far
  };
  struct Shape {
    Form fwd, rev;
    double db_min = 0.0, db_max = 0.0, voltage = 0.0;
  };

  void init(const std::string& path);
  /// Shapes a and b mixed with weight w (w = 0: shape a alone).
  void apply_shapes(int a, int b, double w) noexcept;
  void prepare_branch(Branch& b) const noexcept;
  void branch_value(const Branch& b, double u, double& f, double& df) const noexcept;
  double invert(const Branch& b, double f) const noexcept;
  /// F(u) and dF/du of the branch u falls on (u clamped to the command range).
  void evaluate(double command, double& force, double& slope) const noexcept;

  ThrustCurveSpec spec_;
  double command_min_ = -1.0, command_max_ = 1.0;
  std::array<Shape, kMaxCurveVoltages> shapes_{};
  int num_shapes_ = 0;
  double voltage_V_ = std::numeric_limits<double>::quiet_NaN();
  Branch fwd_, rev_;
  bool has_current_ = false;
};

/// Horner evaluation of Σ cᵢ uⁱ and its derivative.
void evaluate_polynomial(const double* c, int degree, double u, double& value,
                         double& derivative) noexcept;

}  // namespace mvp
