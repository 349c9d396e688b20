// Thrust curves: the ALPHA (MVP) polynomials, exact inversion, dead band, saturation, voltage
// interpolation, bad curves, and no allocation on the real-time calls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "mvp/actuators/thrust_curve.hpp"
#include "mvp/core/error.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

// MVP's ALPHA fits (force N of command u in [-1, 1], low -> high degree).
const std::vector<double> kT200 = {0.06165, 20.32, 9.632, 93.05, -2.856, -74.1};
const std::vector<double> kSurge = {0.5038, 31.49, 29.78, 139.5, -18.66, -113.1};

ThrustCurveSpec spec_with(const std::vector<double>& c, double db_min = 0.0, double db_max = 0.0) {
  ThrustCurveSpec spec;
  ThrustCurveShape shape;
  shape.coefficients = c;
  shape.dead_band_min = db_min;
  shape.dead_band_max = db_max;
  spec.shapes.push_back(shape);
  return spec;
}

TEST(ThrustCurve, T200ReachableRangeIsItsMonotoneBranch) {
  const ThrustCurve curve(kT200);
  // The published fit peaks at 48.48 N at u = 0.920 and bottoms at -36.41 N at u = -0.890.
  EXPECT_NEAR(curve.max_force_N(), 48.48, 0.005);
  EXPECT_NEAR(curve.max_usable_command(), 0.920, 0.0005);
  EXPECT_NEAR(curve.min_force_N(), -36.41, 0.005);
  EXPECT_NEAR(curve.min_usable_command(), -0.890, 0.0005);
  // The slope vanishes at the branch ends (they are the extrema) and is positive inside.
  EXPECT_NEAR(curve.slope(curve.max_usable_command()), 0.0, 1e-6);
  EXPECT_NEAR(curve.slope(curve.min_usable_command()), 0.0, 1e-6);
  for (double u = -0.88; u < 0.91; u += 0.01) EXPECT_GT(curve.slope(u), 0.0) << u;
  // Beyond the peak the polynomial falls: commanding past it would give less thrust.
  EXPECT_LT(curve.force(1.0), curve.max_force_N() - 1.0);
}

TEST(ThrustCurve, InversionIsExactOnRandomReachableForces) {
  for (const auto& coeffs : {kT200, kSurge}) {
    const ThrustCurve curve(coeffs);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> force(curve.min_force_N(), curve.max_force_N());
    for (int k = 0; k < 20000; ++k) {
      const double f = force(rng);
      const ThrustCommand c = curve.command(f);
      ASSERT_FALSE(c.saturated) << f;
      ASSERT_EQ(c.status, Status::ok);
      ASSERT_NEAR(curve.force(c.command), f, 1e-9) << f;
      ASSERT_NEAR(c.force_N, f, 1e-9);
      ASSERT_GE(c.command, curve.min_usable_command());
      ASSERT_LE(c.command, curve.max_usable_command());
    }
  }
}

TEST(ThrustCurve, CommandIsMonotoneInForce) {
  const ThrustCurve curve(kSurge);
  double last = -2.0;
  for (double f = curve.min_force_N(); f <= curve.max_force_N(); f += 0.01) {
    const double u = curve.command(f).command;
    EXPECT_GE(u, last) << f;
    last = u;
  }
}

TEST(ThrustCurve, ZeroRequestStopsTheMotorWhateverFOfZero) {
  const ThrustCurve curve(kSurge);  // f(0) = 0.5038 N
  const ThrustCommand c = curve.command(0.0);
  EXPECT_EQ(c.command, 0.0);
  EXPECT_EQ(c.force_N, 0.0);
  EXPECT_FALSE(c.saturated);
  EXPECT_EQ(curve.force(0.0), 0.0);
  // A small positive force below f(0) is still reachable exactly, just below u = 0.
  const ThrustCommand small = curve.command(0.2);
  EXPECT_FALSE(small.saturated);
  EXPECT_LT(small.command, 0.0);
  EXPECT_NEAR(curve.force(small.command), 0.2, 1e-9);
}

TEST(ThrustCurve, UnreachableForcesGiveTheNearestReachableFlagged) {
  const ThrustCurve curve(kT200);
  const ThrustCommand hi = curve.command(60.0);
  EXPECT_TRUE(hi.saturated);
  EXPECT_EQ(hi.status, Status::saturated);
  EXPECT_DOUBLE_EQ(hi.command, curve.max_usable_command());
  EXPECT_DOUBLE_EQ(hi.force_N, curve.max_force_N());
  const ThrustCommand lo = curve.command(-40.0);  // MVP's own heave limit, beyond reach
  EXPECT_TRUE(lo.saturated);
  EXPECT_DOUBLE_EQ(lo.command, curve.min_usable_command());
  EXPECT_NEAR(lo.force_N, -36.41, 0.005);
}

TEST(ThrustCurve, NonFiniteRequestFallsBackToStop) {
  const ThrustCurve curve(kT200);
  for (double bad : {std::nan(""), double(INFINITY), -double(INFINITY)}) {
    const ThrustCommand c = curve.command(bad);
    EXPECT_EQ(c.status, Status::fallback);
    EXPECT_EQ(c.command, 0.0);
    EXPECT_EQ(c.force_N, 0.0);
  }
}

TEST(ThrustCurve, DeadBandIsJumpedByNonZeroRequests) {
  const ThrustCurve curve(spec_with(kT200, -0.09, 0.09));
  EXPECT_EQ(curve.force(0.05), 0.0);
  EXPECT_EQ(curve.force(-0.09), 0.0);
  const double edge = curve.min_forward_force_N();
  EXPECT_NEAR(edge, curve.force(0.09 + 1e-15), 1e-9);
  EXPECT_GT(edge, 0.0);
  const ThrustCommand tiny = curve.command(0.5 * edge);
  EXPECT_DOUBLE_EQ(tiny.command, 0.09);  // jumps the dead band
  EXPECT_TRUE(tiny.saturated);
  const ThrustCommand tiny_rev = curve.command(-0.01);
  EXPECT_DOUBLE_EQ(tiny_rev.command, -0.09);
  const ThrustCommand above = curve.command(edge + 1.0);
  EXPECT_FALSE(above.saturated);
  EXPECT_GT(above.command, 0.09);
  EXPECT_NEAR(curve.force(above.command), edge + 1.0, 1e-9);
}

TEST(ThrustCurve, AsymmetricBranches) {
  ThrustCurveSpec spec;
  ThrustCurveShape shape;
  shape.forward = {0.0, 40.0, 10.0};   // 50 N at u = 1
  shape.reverse = {0.0, 30.0, -5.0};   // -35 N at u = -1
  shape.dead_band_min = -0.05;
  shape.dead_band_max = 0.04;
  spec.shapes.push_back(shape);
  const ThrustCurve curve(spec);
  EXPECT_NEAR(curve.max_force_N(), 50.0, 1e-12);
  EXPECT_NEAR(curve.min_force_N(), -35.0, 1e-12);
  EXPECT_NEAR(curve.force(0.5), 40 * 0.5 + 10 * 0.25, 1e-12);
  EXPECT_NEAR(curve.force(-0.5), -15 - 1.25, 1e-12);
  EXPECT_DOUBLE_EQ(curve.command(-1.0).command, -0.05);  // inside the gap: jumps the dead band
  for (double f : {-30.0, -2.0, 3.0, 45.0}) {
    EXPECT_NEAR(curve.force(curve.command(f).command), f, 1e-9);
  }
}

TEST(ThrustCurve, UnidirectionalCommandRange) {
  const ThrustCurve curve({0.0, 24.9953, 6.2616, 36.1127, 2.31299}, 0.0, 1.0);
  EXPECT_EQ(curve.min_force_N(), 0.0);
  const ThrustCommand rev = curve.command(-5.0);
  EXPECT_EQ(rev.command, 0.0);
  EXPECT_TRUE(rev.saturated);
  EXPECT_NEAR(curve.force(curve.command(25.0).command), 25.0, 1e-9);
}

TEST(ThrustCurve, VoltageTableInterpolatesTheForce) {
  ThrustCurveSpec spec;
  for (double v : {12.0, 16.0, 20.0}) {
    ThrustCurveShape s;
    const double scale = std::pow(v / 16.0, 1.1);
    for (double c : kT200) s.coefficients.push_back(c * scale);
    s.dead_band_min = -0.1 * 12.0 / v;
    s.dead_band_max = 0.1 * 12.0 / v;
    s.voltage_V = v;
    spec.shapes.push_back(s);
  }
  spec.nominal_voltage_V = 16.0;
  ThrustCurve curve(spec);
  EXPECT_TRUE(curve.voltage_aware());
  EXPECT_DOUBLE_EQ(curve.voltage_V(), 16.0);
  const ThrustCurve at12(spec.shapes[0].coefficients);
  const ThrustCurve at16(spec.shapes[1].coefficients);
  EXPECT_NEAR(curve.force(0.5), at16.force(0.5), 1e-12);
  EXPECT_EQ(curve.set_voltage(14.0), Status::ok);
  EXPECT_NEAR(curve.force(0.5), 0.5 * (at12.force(0.5) + at16.force(0.5)), 1e-12);
  EXPECT_NEAR(curve.dead_band_max(), 0.5 * (0.1 + 0.075), 1e-15);
  EXPECT_NEAR(curve.force(curve.command(20.0).command), 20.0, 1e-9);
  EXPECT_EQ(curve.set_voltage(25.0), Status::saturated);  // clamped to 20 V
  EXPECT_DOUBLE_EQ(curve.voltage_V(), 20.0);
  EXPECT_EQ(curve.set_voltage(std::nan("")), Status::fallback);
  EXPECT_DOUBLE_EQ(curve.voltage_V(), 20.0);  // kept
}

TEST(ThrustCurve, BadCurvesNameTheField) {
  auto message = [](const ThrustCurveSpec& spec) {
    try {
      ThrustCurve c(spec, "thrusters[1].thrust_curve");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Falling at the start of the forward branch.
  EXPECT_NE(message(spec_with({0.0, -5.0, 0.0})).find(
                "thrusters[1].thrust_curve.coefficients = [0, -5, 0]: force must increase"),
            std::string::npos);
  ThrustCurveSpec range = spec_with(kT200);
  range.command_min = 0.5;
  EXPECT_NE(message(range).find("thrusters[1].thrust_curve.command_range = [0.5, 1]"),
            std::string::npos);
  EXPECT_NE(message(spec_with(kT200, 0.1, 0.2)).find("thrusters[1].thrust_curve.dead_band"),
            std::string::npos);
  EXPECT_NE(message(spec_with(std::vector<double>(17, 1.0))).find("at most 16 coefficients"),
            std::string::npos);
  EXPECT_NE(message(spec_with({0.0, std::nan("")})).find("finite"), std::string::npos);
  ThrustCurveSpec table = spec_with(kT200);
  table.shapes.push_back(table.shapes[0]);
  table.shapes[0].voltage_V = 16.0;
  table.shapes[1].voltage_V = 12.0;
  EXPECT_NE(message(table).find("voltage_table[1].voltage_V = 12: voltages must increase"),
            std::string::npos);
}

TEST(ThrustCurve, ConstructorsRefuseAbsurdNumbersNamingTheField) {
  // What the YAML loader refuses (|x| > 1e9) is refused by the constructors too: such a curve
  // overflows and its inversion leaves the command range.
  try {
    ThrustCurve c(std::vector<double>{0.0, 1e212, 1e212});
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("thrust_curve.coefficients = [0, "), std::string::npos) << what;
    EXPECT_NE(what.find(": coefficients must be finite numbers with |c| <= 1e9 (N)"),
              std::string::npos) << what;
  }
  ThrustCurveSpec pieces = spec_with({});
  pieces.shapes[0].coefficients.clear();
  pieces.shapes[0].forward_pieces.knots = {0.0, 1.0};
  pieces.shapes[0].forward_pieces.bernstein = {{0.0, 2e9}};
  pieces.shapes[0].reverse = {0.0, 10.0};
  try {
    ThrustCurve c(pieces, "thrusters[0].thrust_curve");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("thrusters[0].thrust_curve.forward.bernstein[0] = [0, "),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(ThrustCurve(std::vector<double>{0.0, 10.0}, -2e9, 1.0), ConfigError);
  // At the bound the curve is usable: every command lies in the command range and gives the
  // nearest force within rounding of its magnitude.
  std::vector<double> odd(16, 0.0);  // 1e9 (u + u³ + … + u¹⁵): monotone, 8e9 N at u = 1
  for (std::size_t i = 1; i < odd.size(); i += 2) odd[i] = 1e9;
  const ThrustCurve big(odd);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> fraction(-1.2, 1.2);
  for (int k = 0; k < 500; ++k) {
    const double request = fraction(rng) * big.max_force_N();
    const ThrustCommand c = big.command(request);
    ASSERT_TRUE(c.command >= big.command_min() && c.command <= big.command_max()) << request;
    const double reachable = std::clamp(request, big.min_force_N(), big.max_force_N());
    EXPECT_LE(std::abs(c.force_N - reachable), 1e-12 * big.max_force_N() + 1e-9) << request;
  }
}

TEST(ThrustCurve, RealTimeCallsAllocateNothing) {
  ThrustCurveSpec spec;
  for (double v : {12.0, 16.0}) {
    ThrustCurveShape s;
    s.coefficients = kT200;
    s.voltage_V = v;
    spec.shapes.push_back(s);
  }
  ThrustCurve curve(spec);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> force(-60.0, 60.0);
  double sink = 0.0;
  test::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k) {
    sink += curve.command(force(rng)).command;
    sink += curve.force(0.3);
    if (k % 100 == 0) sink += static_cast<double>(curve.set_voltage(12.0 + k * 0.002));
  }
  const long allocations = counter.count();
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// Current tables: a few rows of the T200's 16 V bench table (A against u = (PWM - 1500) / 400).
ThrustCurveCurrent t200_16v_rows(double scale = 1.0) {
  ThrustCurveCurrent c;
  c.command = {-1.0, -0.09, 0.0, 0.09, 0.5, 1.0};
  c.current_A = {24.3 * scale, 0.0, 0.0, 0.0, 6.1 * scale, 24.0 * scale};
  return c;
}

TEST(ThrustCurve, CurrentIsTheTableInterpolatedAndPowerItTimesTheVoltage) {
  ThrustCurveSpec spec = spec_with(kT200);
  EXPECT_FALSE(ThrustCurve(spec).has_current());
  EXPECT_TRUE(std::isnan(ThrustCurve(spec).current_A(0.5)));  // no model: NaN, never 0
  EXPECT_TRUE(std::isnan(ThrustCurve(spec).power_W(0.5)));
  spec.shapes[0].current = t200_16v_rows();
  spec.shapes[0].voltage_V = 16.0;
  const ThrustCurve curve(spec);
  EXPECT_TRUE(curve.has_current());
  EXPECT_DOUBLE_EQ(curve.current_A(0.5), 6.1);                      // on a row
  EXPECT_NEAR(curve.current_A(0.75), 0.5 * (6.1 + 24.0), 1e-12);     // halfway between rows
  EXPECT_NEAR(curve.current_A(0.2), 6.1 * (0.2 - 0.09) / (0.5 - 0.09), 1e-12);
  EXPECT_NEAR(curve.current_A(-0.5), 24.3 * (0.5 - 0.09) / (1.0 - 0.09), 1e-12);
  EXPECT_DOUBLE_EQ(curve.current_A(0.0), 0.0);
  EXPECT_DOUBLE_EQ(curve.current_A(3.0), 24.0);   // clamped to the command range
  EXPECT_TRUE(std::isnan(curve.current_A(std::nan(""))));
  EXPECT_NEAR(curve.power_W(0.75), 16.0 * 15.05, 1e-12);
  // Without a voltage the current is known, the power is not.
  spec.shapes[0].voltage_V = std::nan("");
  EXPECT_DOUBLE_EQ(ThrustCurve(spec).current_A(0.5), 6.1);
  EXPECT_TRUE(std::isnan(ThrustCurve(spec).power_W(0.5)));
}

TEST(ThrustCurve, VoltageTableInterpolatesTheCurrent) {
  ThrustCurveSpec spec;
  for (double v : {12.0, 16.0}) {
    ThrustCurveShape s;
    s.coefficients = kT200;
    s.voltage_V = v;
    s.current = t200_16v_rows(v / 16.0);
    spec.shapes.push_back(s);
  }
  spec.shapes[0].current.command = {-1.0, 0.0, 1.0};  // the tables need not share their rows
  spec.shapes[0].current.current_A = {18.0, 0.0, 18.0};
  ThrustCurve curve(spec);
  EXPECT_DOUBLE_EQ(curve.current_A(0.5), 9.0);  // 12 V entry until a voltage is set
  EXPECT_DOUBLE_EQ(curve.power_W(0.5), 9.0 * 12.0);
  ASSERT_EQ(curve.set_voltage(14.0), Status::ok);
  EXPECT_NEAR(curve.current_A(0.5), 0.5 * (9.0 + 6.1), 1e-12);  // halfway between the entries
  EXPECT_NEAR(curve.power_W(0.5), 14.0 * curve.current_A(0.5), 1e-12);
  ASSERT_EQ(curve.set_voltage(16.0), Status::ok);
  EXPECT_DOUBLE_EQ(curve.current_A(0.5), 6.1);
}

TEST(ThrustCurve, BadCurrentTablesNameTheField) {
  auto message = [](const ThrustCurveSpec& spec) {
    try {
      ThrustCurve c(spec, "thrusters[1].thrust_curve");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto with = [](ThrustCurveCurrent c) {
    ThrustCurveSpec spec = spec_with(kT200);
    spec.shapes[0].current = std::move(c);
    return spec;
  };
  ThrustCurveCurrent c = t200_16v_rows();
  c.current_A[4] = -6.1;
  EXPECT_NE(message(with(c)).find("thrusters[1].thrust_curve.current.current_A[4] = -6.1: a finite "
                                  "current >= 0 A"),
            std::string::npos);
  c = t200_16v_rows();
  c.current_A[5] = std::nan("");
  EXPECT_NE(message(with(c)).find("current.current_A[5] = nan"), std::string::npos);
  c = t200_16v_rows();
  std::swap(c.command[3], c.command[4]);
  EXPECT_NE(message(with(c)).find("thrusters[1].thrust_curve.current.command[4] = 0.09: finite "
                                  "commands, strictly increasing"),
            std::string::npos);
  c = t200_16v_rows();
  c.command[5] = 1.5;
  EXPECT_NE(message(with(c)).find("current.command[5] = 1.5"), std::string::npos);
  c = t200_16v_rows();
  c.current_A.pop_back();
  EXPECT_NE(message(with(c)).find("current.current_A = 5 values: as many as command (6)"),
            std::string::npos);
  ThrustCurveCurrent one;
  one.command = {0.0};
  one.current_A = {0.0};
  EXPECT_NE(message(with(one)).find("at least 2"), std::string::npos);
  // A voltage table: on every entry or on none.
  ThrustCurveSpec table = spec_with(kT200);
  table.shapes.push_back(table.shapes[0]);
  table.shapes[0].voltage_V = 12.0;
  table.shapes[1].voltage_V = 16.0;
  table.shapes[0].current = t200_16v_rows();
  EXPECT_NE(message(table).find("voltage_table[1].current = (missing): every voltage_table entry "
                                "needs a current table, or none"),
            std::string::npos);
}

TEST(ThrustCurve, CurrentCallsAllocateNothing) {
  ThrustCurveSpec spec;
  for (double v : {12.0, 16.0}) {
    ThrustCurveShape s;
    s.coefficients = kT200;
    s.voltage_V = v;
    s.current = t200_16v_rows(v / 16.0);
    spec.shapes.push_back(s);
  }
  ThrustCurve curve(spec);
  double sink = 0.0;
  test::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k) {
    const double u = -1.0 + 0.001 * k;
    sink += curve.current_A(u) + curve.power_W(u);
    if (k % 100 == 0) sink += static_cast<double>(curve.set_voltage(12.0 + k * 0.002));
  }
  const long allocations = counter.count();
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// A piecewise forward branch (two pieces joined at u = 0.6) and a one-piece reverse branch.
ThrustCurveShape piecewise_shape(double scale = 1.0) {
  ThrustCurveShape s;
  s.forward_pieces.knots = {0.04, 0.6, 1.0};
  s.forward_pieces.bernstein = {{0.5 * scale, 3.0 * scale, 8.0 * scale, 20.0 * scale},
                                {20.0 * scale, 30.0 * scale, 40.0 * scale}};
  s.reverse_pieces.knots = {-0.05, -1.0};
  s.reverse_pieces.bernstein = {{-0.4 * scale, -5.0 * scale, -15.0 * scale, -25.0 * scale}};
  s.dead_band_min = -0.05;
  s.dead_band_max = 0.05;
  return s;
}

double bernstein_sum(const std::vector<double>& b, double s) {
  const int n = static_cast<int>(b.size()) - 1;
  double v = 0.0, binom = 1.0;
  for (int i = 0; i <= n; ++i) {
    v += b[static_cast<std::size_t>(i)] * binom * std::pow(s, i) * std::pow(1.0 - s, n - i);
    binom = binom * (n - i) / (i + 1);
  }
  return v;
}

TEST(ThrustCurve, PiecewiseBranchesAreBernsteinPiecesAndInvertExactly) {
  ThrustCurveSpec spec;
  spec.shapes.push_back(piecewise_shape());
  const ThrustCurve curve(spec);
  const auto& fb = spec.shapes[0].forward_pieces.bernstein;
  // Values: the Bernstein sums of each piece (first piece held at its value below k0 = 0.04,
  // but the dead band 0.05 hides that part here).
  EXPECT_NEAR(curve.force(0.3), bernstein_sum(fb[0], (0.3 - 0.04) / 0.56), 1e-12);
  EXPECT_NEAR(curve.force(0.8), bernstein_sum(fb[1], 0.5), 1e-12);
  EXPECT_NEAR(curve.force(-0.5), bernstein_sum(spec.shapes[0].reverse_pieces.bernstein[0],
                                              (-0.5 + 0.05) / -0.95), 1e-12);
  EXPECT_EQ(curve.force(0.05), 0.0);  // inside the dead band
  EXPECT_NEAR(curve.force(0.6 - 1e-12), curve.force(0.6 + 1e-12), 1e-9);  // pieces join
  EXPECT_DOUBLE_EQ(curve.max_force_N(), 40.0);
  EXPECT_DOUBLE_EQ(curve.min_force_N(), -25.0);
  EXPECT_DOUBLE_EQ(curve.max_usable_command(), 1.0);
  EXPECT_DOUBLE_EQ(curve.min_usable_command(), -1.0);
  // Slope: de Casteljau's derivative against a central difference, on both pieces and in reverse.
  for (double u : {-0.9, -0.3, 0.2, 0.55, 0.65, 0.95}) {
    const double h = 1e-6;
    EXPECT_NEAR(curve.slope(u), (curve.force(u + h) - curve.force(u - h)) / (2 * h), 1e-5) << u;
    EXPECT_GT(curve.slope(u), 0.0) << u;
  }
  // Property: exact inversion over random reachable forces (seeded).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> force(curve.min_force_N(), curve.max_force_N());
  for (int k = 0; k < 2000; ++k) {
    const double f = force(rng);
    const ThrustCommand c = curve.command(f);
    if (f > curve.max_reverse_force_N() && f < curve.min_forward_force_N()) continue;  // gap
    ASSERT_FALSE(c.saturated) << f;
    ASSERT_NEAR(curve.force(c.command), f, 1e-9) << f;
  }
}

TEST(ThrustCurve, VoltageTableMixesPiecewiseAndPolynomialEntries) {
  ThrustCurveSpec spec;
  ThrustCurveShape a = piecewise_shape();
  a.voltage_V = 12.0;
  ThrustCurveShape b;
  b.forward = {0.0, 30.0, 20.0};   // 50 N at u = 1
  b.reverse = {0.0, 25.0, -10.0};  // -35 N at u = -1
  b.dead_band_min = -0.02;
  b.dead_band_max = 0.03;
  b.voltage_V = 16.0;
  spec.shapes = {a, b};
  ThrustCurve curve(spec);
  ThrustCurveSpec only_a;
  only_a.shapes = {piecewise_shape()};
  const ThrustCurve at12(only_a);
  auto poly = [&](double u) { return u > 0 ? 30 * u + 20 * u * u : 25 * u - 10 * u * u; };
  ASSERT_EQ(curve.set_voltage(13.0), Status::ok);
  for (double u : {-0.9, -0.4, 0.2, 0.7, 1.0})
    EXPECT_NEAR(curve.force(u), 0.75 * at12.force(u) + 0.25 * poly(u), 1e-12) << u;
  EXPECT_NEAR(curve.dead_band_max(), 0.75 * 0.05 + 0.25 * 0.03, 1e-15);
  // Monotone at every voltage (entries monotone away from neutral, first piece held below k0).
  for (double v = 12.0; v <= 16.0; v += 0.25) {
    curve.set_voltage(v);
    double prev = -1e300;
    for (int k = 0; k <= 4000; ++k) {
      const double f = curve.force(-1.0 + k * 0.0005);
      ASSERT_GE(f, prev - 1e-12) << v;
      prev = f;
    }
    EXPECT_NEAR(curve.force(curve.command(10.0).command), 10.0, 1e-9) << v;
  }
}

TEST(ThrustCurve, BadPiecesNameTheField) {
  auto message = [](const ThrustCurveShape& shape) {
    ThrustCurveSpec spec;
    spec.shapes = {shape};
    try {
      ThrustCurve c(spec, "thrusters[1].thrust_curve");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ThrustCurveShape s = piecewise_shape();
  s.forward_pieces.knots.back() = 0.9;
  EXPECT_NE(message(s).find("thrusters[1].thrust_curve.forward.knots[2] = 0.9: the end of the "
                            "command range (1)"), std::string::npos) << message(s);
  s = piecewise_shape();
  s.forward_pieces.bernstein[1][0] = 21.0;
  EXPECT_NE(message(s).find("forward.bernstein[1][0] = 21: the pieces must join"),
            std::string::npos) << message(s);
  s = piecewise_shape();
  s.reverse_pieces.knots.front() = -0.2;  // beyond the dead-band edge -0.05
  EXPECT_NE(message(s).find("reverse.knots[0] = -0.2: on the branch's side of neutral, at or "
                            "before the dead-band edge"), std::string::npos) << message(s);
  s = piecewise_shape();
  s.forward_pieces.knots = {0.04, 0.7, 0.6, 1.0};
  s.forward_pieces.bernstein.push_back({40.0, 41.0});
  EXPECT_NE(message(s).find("forward.knots = [0.04, 0.7, 0.6, 1]: finite commands moving away "
                            "from neutral (increasing)"), std::string::npos) << message(s);
  s = piecewise_shape();
  s.forward = {0.0, 10.0};
  EXPECT_NE(message(s).find("forward = [0, 10]: a polynomial or pieces"), std::string::npos);
  s = piecewise_shape();
  s.forward_pieces.bernstein = {{5.0, 2.0, 1.0}, {1.0, 0.5}};  // falling
  EXPECT_NE(message(s).find("force must increase"), std::string::npos) << message(s);
}

TEST(ThrustCurve, PiecewiseRealTimeCallsAllocateNothing) {
  ThrustCurveSpec spec;
  ThrustCurveShape a = piecewise_shape(), b = piecewise_shape(1.3);
  a.voltage_V = 12.0;
  b.voltage_V = 16.0;
  spec.shapes = {a, b};
  ThrustCurve curve(spec);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> force(-60.0, 60.0);
  double sink = 0.0;
  test::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k) {
    sink += curve.command(force(rng)).command;
    sink += curve.force(0.3) + curve.slope(-0.7);
    if (k % 100 == 0) sink += static_cast<double>(curve.set_voltage(12.0 + k * 0.002));
  }
  const long allocations = counter.count();
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace mvp
