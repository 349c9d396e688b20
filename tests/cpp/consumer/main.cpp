// A C++ user of the installed mvp::core (the README's C++ example): loads a vehicle, prints its
// thrusters' reachable forces, allocates a wrench, runs the controller one cycle and allocates its
// output, and converts a geodetic point to local NED (GeographicLib, a dependency of the package).
#include <cmath>
#include <cstdio>

#include "mvp/actuators/thrust_curve.hpp"
#include "mvp/allocation/allocator.hpp"
#include "mvp/config/vehicle_yaml.hpp"
#include "mvp/control/controller.hpp"
#include "mvp/sensors/geodesy.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer VEHICLE.yaml\n");
    return 2;
  }
  try {
    const mvp::Vehicle vehicle = mvp::load_vehicle(argv[1]);
    std::printf("vehicle %s: %zu thrusters\n", vehicle.name.c_str(), vehicle.thrusters.size());
    for (const auto& t : vehicle.thrusters) {
      const mvp::ThrustCurve curve(t.thrust_curve);
      const auto cmd = curve.command(10.0);
      std::printf("  %s: %.2f .. %.2f N, 10 N at u = %.6f\n", t.name.c_str(), curve.min_force_N(),
                  curve.max_force_N(), cmd.command);
    }

    // Allocate 20 N of surge in the flight mode (its other DOFs asked for 0), level, at 20 Hz.
    const mvp::ControlMode* flight = vehicle.find_mode("flight");
    if (flight == nullptr) return 1;
    mvp::Allocator allocator(vehicle);
    mvp::Vector12 tau = mvp::Vector12::Zero();
    tau[mvp::index(mvp::Dof::u)] = 20.0;
    const double dt_s = 0.05;
    const mvp::AllocationResult& a = allocator.allocate(tau, flight->dofs, mvp::Vector3::Zero(), dt_s);
    std::printf("allocate u = 20 N: %s, achieved u = %.6f N, worst residual %.2e\n",
                mvp::to_string(a.status), a.wrench_achieved[mvp::index(mvp::Dof::u)],
                a.residual.cwiseAbs().maxCoeff());
    // `a` refers to the allocator's own result: read it before the next allocate().
    const bool allocated = a.status == mvp::Status::ok &&
                           std::abs(a.wrench_achieved[mvp::index(mvp::Dof::u)] - 20.0) < 1e-6;
    for (int k = 0; k < allocator.num_thrusters(); ++k) {
      std::printf("  %s: %.3f N (command %.4f)\n", vehicle.thrusters[static_cast<std::size_t>(k)].name.c_str(),
                  a.forces_N[k], a.commands[k]);
    }

    // One control cycle: at rest at the surface, level, asked for 2 m depth; its wrench allocated
    // and fed back (anti-windup).
    mvp::Controller controller(vehicle);
    controller.set_mode("flight");
    mvp::Vector12 setpoint = mvp::Vector12::Zero();
    setpoint[mvp::index(mvp::Dof::z)] = 2.0;
    controller.set_setpoint(setpoint);
    const mvp::ControlOutput& out = controller.step(mvp::Vector12::Zero(), dt_s);
    const mvp::AllocationResult& b = allocator.allocate(out.tau, out.dofs, mvp::Vector3::Zero(), dt_s);
    controller.feedback(b.wrench_achieved);
    std::printf("controller z 0 -> 2 m: %s, tau z = %.3f N; allocated: %s, achieved z = %.3f N\n",
                mvp::to_string(out.status), out.tau[mvp::index(mvp::Dof::z)], mvp::to_string(b.status),
                b.wrench_achieved[mvp::index(mvp::Dof::z)]);

    // Geodesy links GeographicLib through the installed package's dependencies.
    const mvp::LocalNed ned(45.0, 10.0, 0.0);
    std::printf("100 m up is down = %.3f m\n", ned.to_ned(45.0, 10.0, 100.0).z());
    return vehicle.thrusters.empty() || !allocated ? 1 : 0;
  } catch (const mvp::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
