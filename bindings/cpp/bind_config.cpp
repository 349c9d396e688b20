#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>

#include "mvp/config/vehicle.hpp"
#include "mvp/config/config_file.hpp"
#include "mvp/config/vehicle_yaml.hpp"

#include "field_binding.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

Eigen::Vector4d wxyz(const Quaternion& q) { return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()); }

py::dict gains_dict(const ControlMode& mode) {
  py::dict d;
  for (Dof dof : mode.dofs.to_vector()) d[to_string(dof)] = mode.gain(dof);
  return d;
}

}  // namespace

void bind_config(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "config", "Configuration: the vehicle description (thrusters, body, sensors, control modes) "
      "and its YAML.");
  py::class_<Limits>(m, "Limits", "A closed interval [min, max].")
      .def(py::init<double, double>(), py::arg("min"), py::arg("max"))
      .def_readonly("min", &Limits::min)
      .def_readonly("max", &Limits::max)
      .def("__iter__", [](const Limits& l) { return py::iter(py::make_tuple(l.min, l.max)); })
      .def("__repr__", [](const Limits& l) {
        return "Limits(" + format_number(l.min) + ", " + format_number(l.max) + ")";
      });

  py::class_<Pose>(m, "Pose", "A frame's pose in its parent: p_parent = position_m + R·p_child.")
      .def_property_readonly("position_m", [](const Pose& p) { return p.position_m; },
                             "Origin in the parent frame, m, shape (3,).")
      .def_property_readonly("quaternion_wxyz", [](const Pose& p) { return wxyz(p.orientation); },
                             "Orientation (w, x, y, z), shape (4,).")
      .def_property_readonly("rpy", &Pose::rpy, "ZYX Euler angles (roll, pitch, yaw), rad.")
      .def_property_readonly("rotation", &Pose::rotation, "Rotation matrix child → parent (3, 3).");

  py::enum_<ThrusterKind>(m, "ThrusterKind")
      .value("fixed", ThrusterKind::fixed)
      .value("articulated", ThrusterKind::articulated);

  py::class_<Articulation>(m, "Articulation", "The servo of an articulated thruster.")
      .def_property_readonly("axis", [](const Articulation& a) { return a.axis; },
                             "Servo axis (unit) in the thruster's base frame.")
      .def_readonly("angle_limits_rad", &Articulation::angle_limits_rad)
      .def_readonly("speed_rad_s", &Articulation::speed_rad_s, "Servo slew rate, rad/s.")
      .def_readonly("reversible", &Articulation::reversible);

  py::class_<ThrusterConfig>(m, "Thruster", "A thruster of the vehicle (body frame, FRD, about the CG).")
      .def_readonly("name", &ThrusterConfig::name)
      .def_readonly("kind", &ThrusterConfig::kind)
      .def_readonly("pose", &ThrusterConfig::pose,
                    "Pose in the body frame; thrust along its +x (base frame at servo angle 0).")
      .def_property_readonly("direction",
                             [](const ThrusterConfig& t) {
                               // A read-only array: the direction follows from the pose, so a
                               // write to it would silently change nothing.
                               py::array a = py::cast(Vector3(t.direction()));
                               a.attr("setflags")(py::arg("write") = false);
                               return a;
                             },
                             "Unit thrust direction in the body frame, shape (3,), read-only "
                             "(it follows from the pose).")
      .def_readonly("thrust_curve", &ThrusterConfig::thrust_curve, "The thrust-curve block.")
      .def("curve", [](const ThrusterConfig& t) { return ThrustCurve(t.thrust_curve); },
           "A ThrustCurve built from this thruster's block.")
      .def_readonly("limits_N", &ThrusterConfig::limits_N, "Force limits as configured, N.")
      .def_readonly("effective_limits_N", &ThrusterConfig::effective_limits_N,
                    "Force limits within what the thrust curve can give, N.")
      .def_readonly("slew_N_per_s", &ThrusterConfig::slew_N_per_s,
                    "Largest change of force per second (inf: unlimited).")
      .def_readonly("articulation", &ThrusterConfig::articulation, "Servo, or None when fixed.");

  py::enum_<HullShape>(m, "HullShape").value("cylinder", HullShape::cylinder).value("box", HullShape::box);
  py::class_<Hull>(m, "Hull", "Hull dimensions, m (a cylinder lies along body x).")
      .def_readonly("shape", &Hull::shape)
      .def_readonly("length_m", &Hull::length_m)
      .def_readonly("diameter_m", &Hull::diameter_m)
      .def_readonly("width_m", &Hull::width_m)
      .def_readonly("height_m", &Hull::height_m);

  py::class_<RigidBody>(m, "RigidBody", "Mass properties about the CG, body frame.")
      .def_readonly("mass_kg", &RigidBody::mass_kg)
      .def_property_readonly("inertia_kg_m2", [](const RigidBody& b) { return b.inertia_kg_m2; },
                             "Inertia about the CG, kg m², shape (3, 3).")
      .def_property_readonly("cb_m", [](const RigidBody& b) { return b.cb_m; },
                             "Centre of buoyancy relative to the CG, m, shape (3,).")
      .def_readonly("volume_m3", &RigidBody::volume_m3, "Displaced volume, m³.")
      .def_readonly("water_density_kg_m3", &RigidBody::water_density_kg_m3)
      .def_readonly("hull", &RigidBody::hull)
      .def_property_readonly("weight_N", &RigidBody::weight_N)
      .def_property_readonly("buoyancy_N", &RigidBody::buoyancy_N, "Buoyancy fully submerged, N.");

  py::class_<Hydrodynamics>(m, "Hydrodynamics",
                            "Fossen's matrices over (u v w p q r), positive magnitudes, (6, 6).")
      .def_property_readonly("added_mass", [](const Hydrodynamics& h) { return h.added_mass; })
      .def_property_readonly("linear_damping", [](const Hydrodynamics& h) { return h.linear_damping; })
      .def_property_readonly("quadratic_damping",
                             [](const Hydrodynamics& h) { return h.quadratic_damping; });

  py::enum_<SensorType>(m, "SensorType")
      .value("imu", SensorType::imu).value("dvl", SensorType::dvl).value("depth", SensorType::depth)
      .value("gps", SensorType::gps).value("ahrs", SensorType::ahrs).value("usbl", SensorType::usbl)
      .value("camera", SensorType::camera).value("magnetometer", SensorType::magnetometer);
  py::class_<ReadingCalibration> calibration(m, "ReadingCalibration", R"doc(
What a calibration found about a sensor's readings (a vehicle file sensor entry's ``calibration:``,
written by ``mvp-gnc calibrate-sensors``); the navigation filter undoes them on every reading, the
simulator's sensor models do not read them. Defaults: no correction.
)doc");
  field_binding::bind_fields(calibration).def("is_default", &ReadingCalibration::is_default);
  py::class_<SensorConfig>(m, "Sensor", "A sensor and its mount in the body frame.")
      .def_readonly("name", &SensorConfig::name)
      .def_readonly("type", &SensorConfig::type)
      .def_readonly("mount", &SensorConfig::mount)
      .def_readonly("rate_Hz", &SensorConfig::rate_Hz)
      .def_readonly("preset", &SensorConfig::preset)
      .def_readonly("calibration", &SensorConfig::calibration,
                    "Corrections of its readings (ReadingCalibration; defaults: none).")
      .def_property_readonly("specs", [](const SensorConfig& s) {
        py::dict d;
        for (const auto& [k, v] : s.specs) d[k.c_str()] = v;
        return d;
      });

  py::class_<PidGains> gains(m, "PidGains", "PID gains of one DOF.");
  field_binding::bind_fields(gains);

  py::class_<ControlMode>(m, "ControlMode", "A named set of DOFs with PID gains per DOF.")
      .def_readonly("name", &ControlMode::name)
      .def_property_readonly("dofs", [](const ControlMode& c) {
        py::list names;
        for (Dof d : c.dofs.to_vector()) names.append(to_string(d));
        return names;
      }, "Canonical DOF names in DOF order.")
      .def_property_readonly("gains", &gains_dict, "DOF name → PidGains.");

  py::class_<Vehicle>(m, "Vehicle", R"doc(
A vehicle description loaded from YAML (see docs/vehicle_config.md): body frame FRD with its origin
at the CG, SI units. `warnings` lists suspicious but legal values (`path = value: expected`).
)doc")
      .def_readonly("name", &Vehicle::name)
      .def_readonly("description", &Vehicle::description)
      .def_readonly("body", &Vehicle::body)
      .def_readonly("hydrodynamics", &Vehicle::hydrodynamics)
      .def_readonly("thrusters", &Vehicle::thrusters)
      .def_readonly("sensors", &Vehicle::sensors)
      .def_readonly("control_modes", &Vehicle::control_modes)
      .def_readonly("warnings", &Vehicle::warnings)
      .def_property_readonly("num_allocation_columns", &Vehicle::num_allocation_columns,
                             "N fixed + 2 M articulated thrusters (paper Eq. 5).")
      .def("mode", [](const Vehicle& v, const std::string& name) {
        const ControlMode* mode = v.find_mode(name);
        if (mode == nullptr) {
          std::string known;
          for (const auto& c : v.control_modes) known += (known.empty() ? "" : ", ") + c.name;
          throw InputError("mode", name, "unknown control mode (defined: " + known + ")");
        }
        return *mode;
      }, py::arg("name"), R"doc(A control mode by name.

Parameters
----------
name : str
    The mode's name as in control_modes.

Returns
-------
ControlMode
    Its DOFs and PID gains (a copy). ValueError, listing the defined modes, if there is none.
)doc")
      .def("thruster", [](const Vehicle& v, const std::string& name) {
        const ThrusterConfig* t = v.find_thruster(name);
        if (t == nullptr) throw InputError("thruster", name, "unknown thruster");
        return *t;
      }, py::arg("name"), R"doc(A thruster by name.

Parameters
----------
name : str
    The thruster's name as in thrusters[].

Returns
-------
Thruster
    Its pose, curve, limits (a copy); ``.curve()`` gives the ThrustCurve. ValueError if unknown.
)doc")
      .def("to_yaml", &vehicle_to_yaml, R"doc(The vehicle as canonical YAML.

Returns
-------
str
    YAML with poses in the body frame; loading it gives the same vehicle.
)doc")
      .def("__eq__", &Vehicle::operator==)
      .def("__repr__", [](const Vehicle& v) {
        return "Vehicle(" + v.name + ", " + std::to_string(v.thrusters.size()) + " thrusters)";
      });

  m.def("load_vehicle",
        [](const std::filesystem::path& path) { return load_vehicle(path.string()); },
        py::arg("path"), R"doc(Load and validate a vehicle YAML file (docs/vehicle_config.md).

Parameters
----------
path : str or os.PathLike
    The vehicle file.

Returns
-------
Vehicle
    Body, hydrodynamics, thrusters, sensors, control_modes; ``warnings`` lists legal but suspicious
    values (each ``path = value: expected``).

Raises
------
ConfigError
    Listing every violation, each as ``path = value: expected``.
)doc");
  m.def("read_config_file",
        [](const std::filesystem::path& path) { return py::bytes(read_config_file(path.string())); },
        py::arg("path"),
        "The bytes of a config file: only a regular file (not a device, pipe or folder) of at most "
        "MAX_CONFIG_FILE_BYTES. Raises ConfigError (path `file`) otherwise, never echoing content.");
  m.attr("MAX_CONFIG_FILE_BYTES") = kMaxConfigFileBytes;
  // The loops' and the plant's defaults (one place: config/vehicle.hpp).
  m.attr("DEFAULT_CONTROL_RATE_HZ") = kDefaultControlRate_Hz;
  m.attr("DEFAULT_PHYSICS_RATE_HZ") = kDefaultPhysicsRate_Hz;
  m.attr("DEFAULT_THRUSTER_TIME_CONSTANT_S") = kDefaultThrusterTimeConstant_s;
  m.def("load_vehicle_string", &load_vehicle_from_string, py::arg("text"),
        py::arg("source") = "<string>", R"doc(Load and validate a vehicle from YAML text.

Parameters
----------
text : str
    The vehicle YAML.
source : str
    Name used in error messages.

Returns
-------
Vehicle
    As load_vehicle(); ConfigError on violations.
)doc");
  m.def("save_vehicle",
        [](const Vehicle& v, const std::filesystem::path& path) { save_vehicle(v, path.string()); },
        py::arg("vehicle"), py::arg("path"), R"doc(Write the vehicle's canonical YAML to a file.

Parameters
----------
vehicle : Vehicle
    The vehicle to save.
path : str or os.PathLike
    The file to write (replaced).
)doc");
}
