// Loads a vehicle through the installed mvp::core and prints its thrusters' reachable forces, and
// converts a geodetic point to local NED (GeographicLib, a dependency of the installed package).
#include <cstdio>

#include "mvp/actuators/thrust_curve.hpp"
#include "mvp/config/vehicle_yaml.hpp"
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
    // Geodesy links GeographicLib through the installed package's dependencies.
    const mvp::LocalNed ned(45.0, 10.0, 0.0);
    std::printf("100 m up is down = %.3f m\n", ned.to_ned(45.0, 10.0, 100.0).z());
    return vehicle.thrusters.empty() ? 1 : 0;
  } catch (const mvp::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
