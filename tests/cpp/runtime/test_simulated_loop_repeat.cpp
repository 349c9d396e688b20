// SimulatedLoop::run: every run after reset() is the same run (bit for bit, articulated servos
// included), the second run of a loop allocates nothing, and the depth + heading step of the bench
// (bench_closed_loop) reaches its setpoints on each example vehicle.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/core/rotation.hpp"
#include "mvp/runtime/simulated_loop.hpp"
#include "support/alloc_counter.hpp"

namespace mvp {
namespace {

const std::string kSource = MVP_SOURCE_DIR;

struct Manoeuvre {
  Vector12 initial = Vector12::Zero();
  std::vector<LoopEvent> events;
};

// As bench/bench_closed_loop.cpp: hold 2 m (surge 0.5 m/s where the mode has u), at 1 s +1 m depth
// and +90° heading, in the first mode with z and yaw.
Manoeuvre depth_heading_step(const Vehicle& v) {
  Manoeuvre m;
  int mode = 0;
  while (!(v.control_modes[static_cast<std::size_t>(mode)].dofs.contains(Dof::z) &&
           v.control_modes[static_cast<std::size_t>(mode)].dofs.contains(Dof::yaw)))
    ++mode;
  m.initial[index(Dof::z)] = 2.0;
  LoopEvent hold;
  hold.mode = mode;
  hold.dofs = v.control_modes[static_cast<std::size_t>(mode)].dofs;
  hold.setpoint = m.initial;
  if (hold.dofs.contains(Dof::u)) hold.setpoint[index(Dof::u)] = 0.5;
  LoopEvent step;
  step.time_s = 1.0;
  step.dofs = {Dof::z, Dof::yaw};
  step.setpoint[index(Dof::z)] = 3.0;
  step.setpoint[index(Dof::yaw)] = kPi / 2.0;
  m.events = {hold, step};
  return m;
}

class SimulatedLoopRepeat : public ::testing::TestWithParam<const char*> {};

TEST_P(SimulatedLoopRepeat, ResetGivesTheSameRunAllocationFreeAndReachesTheStep) {
  const Vehicle v = load_vehicle(kSource + "/examples/" + GetParam() + "/vehicle.yaml");
  SimulatedLoopSettings settings;
  settings.loop.control_rate_Hz = 100.0;
  SimulatedLoop loop(v, settings);
  const Manoeuvre m = depth_heading_step(v);

  loop.reset(m.initial);
  const LoopLog first = loop.run(40.0, m.events);  // a copy
  loop.reset(m.initial);
  long allocations = 0;
  {
    test::AllocationCounter counter;
    loop.run(40.0, m.events);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  const LoopLog& second = loop.log();
  ASSERT_EQ(second.rows, first.rows);
  EXPECT_EQ(second.state, first.state);
  EXPECT_EQ(second.servo_rad, first.servo_rad);
  EXPECT_EQ(second.command, first.command);

  // The step is flown: depth within 10 cm and heading within 3° of the setpoints after 40 s.
  const double* last = &second.state[static_cast<std::size_t>(second.rows - 1) * 12];
  EXPECT_LT(std::abs(last[index(Dof::z)] - 3.0), 0.10);
  EXPECT_LT(std::abs(wrap_angle(last[index(Dof::yaw)] - kPi / 2.0)), 3.0 * kPi / 180.0);
  for (int k = 0; k < second.rows; ++k)
    ASSERT_NE(second.allocation_status[static_cast<std::size_t>(k)], static_cast<int>(Status::fallback));
}

INSTANTIATE_TEST_SUITE_P(Examples, SimulatedLoopRepeat,
                         ::testing::Values("alpha", "articulated_auv", "bluerov2_heavy"));

}  // namespace
}  // namespace mvp
