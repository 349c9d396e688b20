#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "mvp/simulation/simulator.hpp"
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

Eigen::Vector4d wxyz(const Quaternion& q) { return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()); }

// A Python-owned Simulator that remembers its thruster names (thrusters by name or index).
struct PySimulator {
  std::vector<std::string> names;
  Simulator sim;
  PySimulator(const Vehicle& v, const SimulatorSettings& s) : sim(v, s) {
    for (const ThrusterConfig& t : v.thrusters) names.push_back(t.name);
  }
  int index(const py::object& which) const {
    if (py::isinstance<py::str>(which)) {
      const std::string name = which.cast<std::string>();
      for (std::size_t k = 0; k < names.size(); ++k) {
        if (names[k] == name) return static_cast<int>(k);
      }
      throw InputError("thruster", name, "unknown thruster");
    }
    return which.cast<int>();
  }
};

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<SimulatorSettings>(m, "SimulatorSettings", "Settings of the simulator.")
      .def(py::init([](double dt, double thruster_time_constant, const py::object& current,
                       std::uint64_t seed) {
             SimulatorSettings s;
             s.dt_s = dt;
             s.thruster_time_constant_s = thruster_time_constant;
             s.current_ned_m_s = py_args::vector<3>(current, "current");
             s.seed = seed;
             return s;
           }),
           py::arg("dt") = 0.001, py::arg("thruster_time_constant") = 0.05,
           py::arg("current") = py::make_tuple(0.0, 0.0, 0.0), py::arg("seed") = 0)
      .def_readwrite("dt_s", &SimulatorSettings::dt_s, "RK4 step, s (> 0).")
      .def_readwrite("thruster_time_constant_s", &SimulatorSettings::thruster_time_constant_s,
                     "First-order lag on thruster force, s (0: instantaneous).")
      .def_property("current_ned_m_s",
                    [](const SimulatorSettings& s) { return s.current_ned_m_s; },
                    [](SimulatorSettings& s, const py::object& c) {
                      s.current_ned_m_s = py_args::vector<3>(c, "current_ned_m_s");
                    },
                    "(3,) ocean current, NED, m/s.")
      .def_readwrite("seed", &SimulatorSettings::seed);

  py::class_<SimState>(m, "SimState", "Simulator state: everything needed to restart a run.")
      .def_readonly("time_s", &SimState::time_s)
      .def_property_readonly("position_m", [](const SimState& s) { return s.position_m; },
                             "(3,) CG position, NED, m.")
      .def_property_readonly("quaternion_wxyz", [](const SimState& s) { return wxyz(s.orientation); },
                             "(4,) orientation body → NED, (w, x, y, z).")
      .def_property_readonly("velocity", [](const SimState& s) { return s.velocity; },
                             "(6,) ν = (u v w p q r), body frame, relative to the ground.")
      .def_property_readonly("thruster_forces_N", [](const SimState& s) { return s.thruster_forces_N; },
                             "(N,) actual (lagged) thruster forces, N.")
      .def_property_readonly("servo_angles_rad", [](const SimState& s) { return s.servo_angles_rad; },
                             "(N,) actual servo angles, rad (0 for fixed thrusters).")
      .def("__repr__", [](const SimState& s) {
        return "SimState(t=" + format_number(s.time_s) + " s, position_m=[" +
               format_short(s.position_m.x()) + ", " + format_short(s.position_m.y()) + ", " +
               format_short(s.position_m.z()) + "])";
      });

  py::class_<PySimulator>(m, "Simulator", R"doc(
6-DOF AUV simulator after Fossen: M ν̇ + C(ν)ν + D(ν_r)ν_r + g(η) = τ with rigid-body and added-mass
Coriolis (Munk moment), linear + quadratic damping and added-mass terms on the velocity relative to the
ocean current, weight at the CG and buoyancy at the CB scaled by the hull's submerged fraction at the
surface; thrusters with a first-order lag on the thrust-curve force, rate- and angle-limited servos,
failure injection; fixed-step RK4. World NED, body FRD about the CG, SI units, radians. The equations
are in cpp/include/mvp/simulation/simulator.hpp.

Simulator(vehicle, dt=0.001, thruster_time_constant=0.05, current=(0, 0, 0), seed=0)
)doc")
      .def(py::init([](const Vehicle& v, double dt, double thruster_time_constant,
                       const py::object& current, std::uint64_t seed) {
             SimulatorSettings s;
             s.dt_s = dt;
             s.thruster_time_constant_s = thruster_time_constant;
             s.current_ned_m_s = py_args::vector<3>(current, "current");
             s.seed = seed;
             return new PySimulator(v, s);
           }),
           py::arg("vehicle"), py::arg("dt") = 0.001, py::arg("thruster_time_constant") = 0.05,
           py::arg("current") = py::make_tuple(0.0, 0.0, 0.0), py::arg("seed") = 0)
      .def(py::init([](const Vehicle& v, const SimulatorSettings& s) { return new PySimulator(v, s); }),
           py::arg("vehicle"), py::arg("settings"))
      .def("reset",
           [](PySimulator& p, const py::object& state) {
             p.sim.reset(state.is_none() ? Vector12::Zero() : py_args::vector<12>(state, "dof_state"));
           },
           py::arg("dof_state") = py::none(),
           "Start from (12,) x y z roll pitch yaw u v w p q r; forces 0, servos 0, t = 0.")
      .def("set_state", [](PySimulator& p, const SimState& s) { p.sim.set_state(s); },
           py::arg("state"), "Restore a state taken from `state`.")
      .def("set_commands",
           [](PySimulator& p, const py::object& commands, const py::object& servo_setpoints) {
             const long n = p.sim.num_thrusters();
             const Eigen::VectorXd c = py_args::dynamic_vector(commands, "commands", n);
             const Eigen::VectorXd s = servo_setpoints.is_none()
                                           ? Eigen::VectorXd(p.sim.servo_setpoints_rad())
                                           : py_args::dynamic_vector(servo_setpoints,
                                                                     "servo_setpoints", n);
             return p.sim.set_commands(c, s);
           },
           py::arg("commands"), py::arg("servo_setpoints") = py::none(),
           "commands: (N,) per thruster, through its thrust curve; servo_setpoints: (N,) rad "
           "(ignored for fixed thrusters; None keeps the current setpoints). NaN stops a thruster / "
           "holds a servo (fallback); out-of-range values are clamped (saturated). Returns a Status.")
      .def("step", [](PySimulator& p, double duration) { return p.sim.step(duration); },
           py::arg("duration"),
           "Advance by duration s in RK4 steps of dt (the last shortened). Returns a Status "
           "(fallback, state unchanged, on a negative or non-finite duration).")
      .def_property_readonly("state", [](const PySimulator& p) { return p.sim.state(); },
                             "SimState (a copy).")
      .def_property_readonly("dof_state", [](const PySimulator& p) { return p.sim.dof_state(); },
                             "(12,) x y z roll pitch yaw u v w p q r.")
      .def_property_readonly("time", [](const PySimulator& p) { return p.sim.state().time_s; },
                             "Simulated time, s.")
      .def_property_readonly("thrust_wrench_body",
                             [](const PySimulator& p) { return p.sim.thrust_wrench_body(); },
                             "(6,) body-frame wrench of the actual thruster forces (N, N·m).")
      .def_property_readonly("restoring_wrench_body",
                             [](const PySimulator& p) { return p.sim.restoring_wrench_body(); },
                             "(6,) body-frame restoring wrench −g(η) (weight and buoyancy).")
      .def_property_readonly("acceleration", [](const PySimulator& p) { return p.sim.acceleration(); },
                             "(6,) ν̇ at the current state.")
      .def_property("current", [](const PySimulator& p) { return p.sim.current(); },
                    [](PySimulator& p, const py::object& c) {
                      const Vector3 v = py_args::vector<3>(c, "current");
                      if (!v.allFinite()) throw InputError("current", "(not finite)", "must be finite");
                      p.sim.set_current(v);
                    },
                    "(3,) ocean current, NED, m/s.")
      .def("set_current",
           [](PySimulator& p, const py::object& c) {
             const Vector3 v = py_args::vector<3>(c, "current");
             if (!v.allFinite()) throw InputError("current", "(not finite)", "must be finite");
             p.sim.set_current(v);
           },
           py::arg("current"), "Set the (3,) NED ocean current, m/s.")
      .def("set_thruster_failed",
           [](PySimulator& p, const py::object& which, bool failed) {
             p.sim.set_thruster_failed(p.index(which), failed);
           },
           py::arg("thruster"), py::arg("failed") = true,
           "Fail (zero force at once) or restore a thruster, by index or name.")
      .def("thruster_failed",
           [](const PySimulator& p, const py::object& which) {
             return p.sim.thruster_failed(p.index(which));
           },
           py::arg("thruster"))
      .def_property_readonly("submerged_fraction",
                             [](const PySimulator& p) { return p.sim.submerged_fraction(); })
      .def_property_readonly("energy", [](const PySimulator& p) { return p.sim.energy_J(); },
                             "½νᵀMν − W z + B₀ Φ(z_b), J.")
      .def_property_readonly("mass_matrix", [](const PySimulator& p) { return p.sim.mass_matrix(); },
                             "(6, 6) M = M_RB + M_A.")
      .def_property_readonly("target_forces_N",
                             [](const PySimulator& p) { return p.sim.target_forces_N(); })
      .def_property_readonly("num_thrusters", [](const PySimulator& p) { return p.sim.num_thrusters(); })
      .def_property_readonly("dt", [](const PySimulator& p) { return p.sim.settings().dt_s; })
      .def_property_readonly("thruster_names", [](const PySimulator& p) { return p.names; });
}
