// The anti-windup choice in the closed loop (controller → allocator → thrust curves → simulator): the
// articulated AUV's 1 m rise with a small integral on depth and pitch. While the servos swing the
// stern thrust (~3 s) the allocator falls short of the depth and pitch wrench; back-calculation then
// tracks both integrals away from what they held and the error brings them back only at Ki·e (a tail
// of many cm for a minute and more), conditional integration keeps them (docs/control_figures.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/runtime/simulated_loop.hpp"

namespace mvp {
namespace {

struct Rise {
  double worst_late_m = 0.0;  // max |z error| from 30 s to 90 s after the step
  double last_outside_s = 0.0;  // last time after the step with |z error| > 1 cm
};

Rise articulated_rise(AntiWindup mode, double ki) {
  Vehicle v = load_vehicle(std::string(MVP_SOURCE_DIR) + "/examples/articulated_auv/vehicle.yaml");
  const ControlMode* found = v.find_mode("flight5");
  EXPECT_NE(found, nullptr);
  int flight5 = 0;
  for (std::size_t i = 0; i < v.control_modes.size(); ++i) {
    ControlMode& m = v.control_modes[i];
    if (m.name != "flight5") continue;
    flight5 = static_cast<int>(i);
    m.gains[static_cast<std::size_t>(index(Dof::z))].i = ki;
    m.gains[static_cast<std::size_t>(index(Dof::pitch))].i = ki;
  }
  SimulatedLoopSettings s;  // the CLI's defaults: 20 Hz control, 1 kHz physics, feed-forward on
  s.loop.controller.anti_windup = mode;
  SimulatedLoop loop(v, s);
  Vector12 start = Vector12::Zero();
  start[index(Dof::z)] = 2.0;
  loop.reset(start);
  LoopEvent hold;
  hold.mode = flight5;
  LoopEvent step;
  step.time_s = 2.0;
  step.dofs.insert(Dof::z);
  step.setpoint[index(Dof::z)] = 3.0;
  const LoopLog& log = loop.run(92.0, {hold, step});
  Rise r;
  for (int k = 0; k < log.rows; ++k) {
    const double t = log.time_s[static_cast<std::size_t>(k)] - 2.0;
    const double e = std::abs(3.0 - log.state[static_cast<std::size_t>(k) * 12 + index(Dof::z)]);
    if (t >= 30.0) r.worst_late_m = std::max(r.worst_late_m, e);
    if (t >= 0.0 && e > 0.01) r.last_outside_s = t;
  }
  return r;
}

TEST(AntiWindupLoop, ConditionalIntegrationRemovesTheArticulatedDepthTail) {
  const Rise bc = articulated_rise(AntiWindup::back_calculation, 0.5);
  const Rise ci = articulated_rise(AntiWindup::conditional, 0.5);
  const Rise none = articulated_rise(AntiWindup::back_calculation, 0.0);  // the example's gains
  std::printf("articulated AUV, flight5, z +1 m with i 0.5 on z and pitch: max |z error| 30-90 s "
              "back-calculation %.2f cm (outside 1 cm until %.1f s), conditional %.2f cm (%.1f s); "
              "no integral %.2f cm (%.1f s)\n",
              bc.worst_late_m * 100, bc.last_outside_s, ci.worst_late_m * 100, ci.last_outside_s,
              none.worst_late_m * 100, none.last_outside_s);
  EXPECT_GT(bc.worst_late_m, 0.05);     // ~15 cm
  EXPECT_GT(bc.last_outside_s, 80.0);   // never back within 1 cm
  EXPECT_LT(ci.worst_late_m, 0.005);    // ~2 mm
  EXPECT_LT(ci.last_outside_s, 15.0);   // ~9 s, as without integral
  EXPECT_LT(none.last_outside_s, 15.0);
}

}  // namespace
}  // namespace mvp
