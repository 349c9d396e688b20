// The articulated AUV's allocation scenarios and the comparison that flies them: the convex allocator
// (Allocator, mvp::allocation) against the Ipopt reference of articulated_reference.cpp, both
// reversible and forward-only, one row per manoeuvre (bench/allocation_reference.py prints them).
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "mvp/core/error.hpp"
#include "mvp/core/dof.hpp"
#include "mvp/core/types.hpp"
#include "mvp/reference/articulated_reference.hpp"

namespace mvp {

std::vector<Manoeuvre> articulated_auv_manoeuvres(int cycles, double dt_s) {
  if (cycles < 2) throw InputError("cycles", std::to_string(cycles), "must be >= 2");
  if (!(dt_s > 0.0 && std::isfinite(dt_s))) throw InputError("dt_s", format_number(dt_s), "must be > 0 and finite");
  const int u = index(Dof::u), z = index(Dof::z), roll = index(Dof::roll), pitch = index(Dof::pitch),
            yaw = index(Dof::yaw);
  auto make = [&](std::string name, std::string description) {
    Manoeuvre m;
    m.name = std::move(name);
    m.description = std::move(description);
    m.wrenches.setZero(cycles, kNumDofs);
    m.attitudes.setZero(1, 3);
    return m;
  };
  const int step = std::max(1, cycles / 5);
  std::vector<Manoeuvre> out;
  {
    Manoeuvre m = make("steady_surge", "u = 30 N throughout (reachable: both stern thrusters at 15 N)");
    m.wrenches.col(u).setConstant(30.0);
    out.push_back(std::move(m));
  }
  {
    Manoeuvre m = make("heave_step", "u = 10 N; z: 0 -> 20 N at 20 % (stern tilt ~0.7 rad shares it with the bow)");
    m.wrenches.col(u).setConstant(10.0);
    m.wrenches.col(z).tail(cycles - step).setConstant(20.0);
    out.push_back(std::move(m));
  }
  {
    Manoeuvre m = make("pitch_up", "u = 15 N; pitch: 0 -> 6 N m (nose up) at 20 %");
    m.wrenches.col(u).setConstant(15.0);
    m.wrenches.col(pitch).tail(cycles - step).setConstant(6.0);
    out.push_back(std::move(m));
  }
  {
    Manoeuvre m = make("roll_step", "u = 20 N; roll: 0 -> 1.5 N m at 20 % (opposite stern tilts)");
    m.wrenches.col(u).setConstant(20.0);
    m.wrenches.col(roll).tail(cycles - step).setConstant(1.5);
    out.push_back(std::move(m));
  }
  {
    Manoeuvre m = make("yaw_reversal", "u = 10 N; yaw +22 N m, then -22 N m from 50 % (beyond the bow's 19 N m)");
    m.wrenches.col(u).setConstant(10.0);
    m.wrenches.col(yaw).head(cycles / 2).setConstant(22.0);
    m.wrenches.col(yaw).tail(cycles - cycles / 2).setConstant(-22.0);
    out.push_back(std::move(m));
  }
  {
    Manoeuvre m = make("combined_sine",
                       "u = 15 + 8 sin(2 pi t/3 s), yaw = 10 sin(2 pi t/2 s), z = 10 sin(2 pi t/2.5 s); "
                       "attitude (0.02, 0.05, 0.3) rad");
    for (int t = 0; t < cycles; ++t) {
      const double s = t * dt_s;
      m.wrenches(t, u) = 15.0 + 8.0 * std::sin(2.0 * kPi * s / 3.0);
      m.wrenches(t, yaw) = 10.0 * std::sin(2.0 * kPi * s / 2.0);
      m.wrenches(t, z) = 10.0 * std::sin(2.0 * kPi * s / 2.5);
    }
    m.attitudes << 0.02, 0.05, 0.3;
    out.push_back(std::move(m));
  }
  {
    Manoeuvre m = make("surge_reversal", "u: +20 N, then -15 N from 25 % (backing up: reverse thrust or a > 90 deg swing)");
    const int rev = std::max(1, cycles / 4);
    m.wrenches.col(u).head(rev).setConstant(20.0);
    m.wrenches.col(u).tail(cycles - rev).setConstant(-15.0);
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<ComparisonRow> compare_articulated(const Vehicle& vehicle, DofSet dofs,
                                               const std::vector<Manoeuvre>& manoeuvres, double dt_s,
                                               const ReferenceSettings& settings) {
  ReferenceSettings rev = settings, fwd = settings;
  rev.thrust = ReferenceThrust::reversible;
  fwd.thrust = ReferenceThrust::forward_only;
  ArticulatedReference reversible(vehicle, rev);
  ArticulatedReference forward(vehicle, fwd);
  const Vector12& weights = reversible.dof_weights();
  std::vector<ComparisonRow> rows;
  for (const Manoeuvre& m : manoeuvres) {
    ComparisonRow row;
    row.manoeuvre = m.name;
    row.cycles = static_cast<int>(m.wrenches.rows());
    row.convex = run_convex(vehicle, m.wrenches, dofs, m.attitudes, dt_s, settings.allocator);
    row.reference = reversible.run(m.wrenches, dofs, m.attitudes, dt_s);
    row.reference_forward = forward.run(m.wrenches, dofs, m.attitudes, dt_s);
    double d2 = 0.0;
    for (int t = 0; t < row.cycles; ++t)
      for (Dof d : dofs.to_vector()) d2 += std::pow(weights[index(d)] * m.wrenches(t, index(d)), 2);
    row.demand_rms = std::sqrt(d2 / row.cycles);
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace mvp
