// Model identification (tuning/identification.hpp): the model is the simulator's, it recovers the
// simulator's parameters from a simulated log, and bad input names the field.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/core/error.hpp"
#include "mvp/simulation/simulator.hpp"
#include "mvp/tuning/identification.hpp"

using namespace mvp;

namespace {

const std::string kSource = MVP_SOURCE_DIR;

Vehicle example(const std::string& name) {
  return load_vehicle(kSource + "/examples/" + name + "/vehicle.yaml");
}

IdentifiedModel truth_of(const Vehicle& v, const std::vector<Dof>& dofs, double lag) {
  IdentifiedModel m;
  m.dofs = dofs;
  const int k = static_cast<int>(dofs.size());
  m.inertia.resize(k);
  m.linear_damping.resize(k);
  m.quadratic_damping.resize(k);
  m.bias = Eigen::VectorXd::Zero(k);
  for (int s = 0; s < k; ++s) {
    const int i = index(dofs[static_cast<std::size_t>(s)]) - 6;
    const double rb = i < 3 ? v.body.mass_kg : v.body.inertia_kg_m2(i - 3, i - 3);
    m.inertia[s] = rb + v.hydrodynamics.added_mass(i, i);
    m.linear_damping[s] = v.hydrodynamics.linear_damping(i, i);
    m.quadratic_damping[s] = v.hydrodynamics.quadratic_damping(i, i);
  }
  m.lag_s = lag;
  return m;
}

Vector6 wrench_of(const Vehicle& v, const Eigen::VectorXd& commands) {
  Vector6 tau = Vector6::Zero();
  for (std::size_t k = 0; k < v.thrusters.size(); ++k) {
    const auto& t = v.thrusters[k];
    const double f = ThrustCurve(t.thrust_curve).force(commands[static_cast<Eigen::Index>(k)]);
    const Vector3 d = t.direction();
    tau.head<3>() += f * d;
    tau.tail<3>() += f * t.pose.position_m.cross(d);
  }
  return tau;
}

// An open-loop log: random command levels held `hold_s`, one independent level per channel (a
// channel: thruster indices and gains), sampled at 20 Hz; the wrench column is each cell's mean of
// the held command's wrench (the readers' rule).
using Channel = std::vector<std::pair<int, double>>;
IdentificationData simulated_log(const Vehicle& v, const std::vector<Channel>& drive,
                                 double duration_s, double hold_s, unsigned seed, double lag,
                                 double noise = 0.0) {
  SimulatorSettings settings;
  settings.thruster_time_constant_s = lag;
  Simulator sim(v, settings);
  Vector12 x0 = Vector12::Zero();
  x0[2] = 5.0;
  sim.reset(x0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> level(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double dt = 0.05;
  const int n = static_cast<int>(duration_s / dt);
  const int hold = static_cast<int>(hold_s / dt);
  IdentificationData d;
  d.dt_s = dt;
  d.pose.resize(n, 6);
  d.velocity.resize(n, 6);
  d.wrench.resize(n, 6);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(v.thrusters.size()));
  const Eigen::VectorXd servos = Eigen::VectorXd::Zero(u.size());
  Vector6 previous = Vector6::Zero();
  for (int r = 0; r < n; ++r) {
    if (r % hold == 0) {
      u.setZero();
      for (const Channel& ch : drive) {
        const double a = level(rng);
        for (const auto& [k, gain] : ch) u[k] += gain * a;
      }
    }
    const Vector12 s = sim.dof_state();
    d.pose.row(r) = s.head<6>().transpose();
    d.velocity.row(r) = s.tail<6>().transpose();
    for (int j = 0; j < 6; ++j) d.velocity(r, j) += noise * gauss(rng);
    const Vector6 tau = wrench_of(v, u);
    d.wrench.row(r) = (0.5 * (tau + (r == 0 ? tau : previous))).transpose();
    previous = tau;
    sim.set_commands(u, servos);
    sim.step(dt);
  }
  return d;
}

}  // namespace

TEST(Identification, ModelIsTheSimulatorsAcceleration) {
  // The identification model's ν̇ equals the simulator's at random states (Coriolis, added-mass
  // Coriolis, damping, restoring), for every DOF group shape.
  for (const char* name : {"alpha", "bluerov2_heavy"}) {
    const Vehicle v = example(name);
    Simulator sim(v);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
      Vector12 x = Vector12::Zero();
      x[2] = 3.0;
      for (int j = 3; j < 6; ++j) x[j] = 0.4 * uni(rng);
      for (int j = 6; j < 12; ++j) x[j] = 0.8 * uni(rng);
      sim.reset(x);
      Eigen::VectorXd u(static_cast<Eigen::Index>(v.thrusters.size()));
      for (int k = 0; k < u.size(); ++k) u[k] = 0.6 * uni(rng);
      sim.set_commands(u, Eigen::VectorXd::Zero(u.size()));
      sim.step(0.2);  // forces lag towards their targets: a non-trivial wrench
      const Vector12 s = sim.dof_state();
      const Vector6 nu_dot = sim.acceleration();
      for (const std::vector<Dof>& dofs : std::vector<std::vector<Dof>>{
               {Dof::u}, {Dof::v, Dof::r}, {Dof::w, Dof::q}, {Dof::p}, {Dof::u, Dof::v, Dof::r}}) {
        const IdentifiedModel m = truth_of(v, dofs, 0.05);
        const Eigen::VectorXd got = model_acceleration(v, m, s.tail<6>(), s.head<6>(), sim.thrust_wrench_body());
        for (std::size_t q = 0; q < dofs.size(); ++q) {
          const int i = index(dofs[q]) - 6;
          EXPECT_NEAR(got[static_cast<Eigen::Index>(q)], nu_dot[i], 1e-9 * (1.0 + std::abs(nu_dot[i])))
              << name << " trial " << trial << " dof " << to_string(dofs[q]);
        }
      }
    }
  }
}

TEST(Identification, RecoversSurgeOfAlphaFromAPerturbedStart) {
  const Vehicle truth = example("alpha");
  IdentificationData d = simulated_log(truth, {{{0, 0.9}}}, 150.0, 4.0, 11, 0.08, 0.002);
  d.segments = {{20, static_cast<int>(d.velocity.rows())}};
  Vehicle start = truth;
  start.hydrodynamics.added_mass(0, 0) *= 4.0;
  start.hydrodynamics.linear_damping(0, 0) *= 0.3;
  start.hydrodynamics.quadratic_damping(0, 0) *= 2.0;
  IdentificationOptions o;
  o.dofs = {Dof::u};
  const IdentificationResult r = identify_model(start, d, o);
  const IdentifiedModel t = truth_of(truth, {Dof::u}, 0.08);
  EXPECT_NEAR(r.model.inertia[0], t.inertia[0], 0.02 * t.inertia[0]) << r.termination;
  for (double speed : {0.3, 0.8}) {
    const double want = t.linear_damping[0] * speed + t.quadratic_damping[0] * speed * speed;
    const double got = r.model.linear_damping[0] * speed + r.model.quadratic_damping[0] * speed * speed;
    EXPECT_NEAR(got, want, 0.02 * want) << "damping force at " << speed << " m/s";
  }
  EXPECT_NEAR(r.model.lag_s, 0.08, 0.02);
  EXPECT_LT(r.model.delay_s, 0.03);
  EXPECT_TRUE(r.covariance_ok);
  ASSERT_EQ(r.names.size(), 6u);
  EXPECT_EQ(r.names[0], "M_u");
  EXPECT_GT(r.sigma[0], 0.0);
  EXPECT_LT(r.sigma[0], 0.02 * t.inertia[0]);
  // The open-loop prediction with the identified model tracks the log.
  const Eigen::MatrixXd pred = simulate_model(truth, d, r.model, 20, 600);
  double err = 0.0, var = 0.0, mean = d.velocity.col(0).segment(20, 580).mean();
  for (int i = 0; i < 580; ++i) {
    err += std::pow(pred(i, 0) - d.velocity(20 + i, 0), 2);
    var += std::pow(d.velocity(20 + i, 0) - mean, 2);
  }
  EXPECT_LT(std::sqrt(err / var), 0.05);
}

TEST(Identification, CoupledSwayYawOfBlueRov) {
  // Sway and yaw driven together through the four vectored thrusters (independent levels), the
  // vehicle's published linear sway/yaw damping is 0: recovered near 0 with the quadratic terms.
  const Vehicle truth = example("bluerov2_heavy");
  // Sway (+ - + -) and yaw (+ - - +) patterns of the four horizontal thrusters, independent levels.
  IdentificationData d = simulated_log(
      truth, {{{0, 0.4}, {1, -0.4}, {2, 0.4}, {3, -0.4}}, {{0, 0.4}, {1, -0.4}, {2, -0.4}, {3, 0.4}}},
      150.0, 3.0, 5, 0.05, 0.002);
  d.segments = {{20, static_cast<int>(d.velocity.rows())}};
  Vehicle start = truth;
  start.hydrodynamics.added_mass(1, 1) *= 2.0;
  start.hydrodynamics.added_mass(5, 5) *= 0.5;
  start.hydrodynamics.quadratic_damping(1, 1) *= 0.5;
  start.hydrodynamics.quadratic_damping(5, 5) *= 2.0;
  IdentificationOptions o;
  o.dofs = {Dof::v, Dof::r};
  const IdentificationResult r = identify_model(start, d, o);
  const IdentifiedModel t = truth_of(truth, {Dof::v, Dof::r}, 0.05);
  for (int q = 0; q < 2; ++q) {
    EXPECT_NEAR(r.model.inertia[q], t.inertia[q], 0.03 * t.inertia[q]) << q << " " << r.termination;
    EXPECT_NEAR(r.model.quadratic_damping[q], t.quadratic_damping[q], 0.05 * t.quadratic_damping[q]) << q;
    EXPECT_LT(r.model.linear_damping[q], 0.05 * t.quadratic_damping[q]) << q;
  }
}

TEST(Identification, BadInputNamesTheField) {
  const Vehicle v = example("alpha");
  IdentificationData d = simulated_log(v, {{{0, 0.9}}}, 10.0, 2.0, 1, 0.05);
  IdentificationOptions o;
  o.dofs = {Dof::u};
  auto message = [&](const IdentificationData& data, const IdentificationOptions& opt) {
    try {
      identify_model(v, data, opt);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  d.segments = {};
  EXPECT_NE(message(d, o).find("data.segments = []"), std::string::npos) << message(d, o);
  d.segments = {{0, 500}};
  EXPECT_NE(message(d, o).find("data.segments[0] = [0, 500)"), std::string::npos) << message(d, o);
  d.segments = {{0, 200}};
  IdentificationOptions pose = o;
  pose.dofs = {Dof::yaw};
  EXPECT_NE(message(d, pose).find("options.dofs = [yaw]"), std::string::npos) << message(d, pose);
  IdentificationOptions sway = o;
  sway.dofs = {Dof::w};
  EXPECT_NE(message(d, sway).find("data.wrench.w = 0 over every segment"), std::string::npos)
      << message(d, sway);
  IdentificationData bad = d;
  bad.velocity(7, 2) = std::nan("");
  EXPECT_NE(message(bad, o).find("data.velocity[7, 2] = nan: must be finite"), std::string::npos)
      << message(bad, o);
  bad = d;
  bad.wrench.conservativeResize(bad.wrench.rows() - 1, 6);
  EXPECT_NE(message(bad, o).find("data.wrench = shape (199, 6)"), std::string::npos) << message(bad, o);
  IdentificationOptions lag = o;
  lag.lag_s = 5.0;
  EXPECT_NE(message(d, lag).find("options.lag_s = 5"), std::string::npos) << message(d, lag);
}
