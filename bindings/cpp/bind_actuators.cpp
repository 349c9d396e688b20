#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "mvp/actuators/thrust_curve.hpp"
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

void bind_actuators(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "actuators", "Actuators: thrust curves (command <-> force; shapes, Bernstein pieces, "
      "current) and thrust commands.");
  m.attr("MAX_CURVE_PIECES") = kMaxCurvePieces;
  py::class_<ThrustCurvePieces>(m, "ThrustCurvePieces", R"doc(
A piecewise thrust-curve branch in Bernstein form (YAML: ``forward: {knots, bernstein}``).

knots: commands k0..kP from the dead-band side outwards (increasing forward, decreasing reverse),
the last the end of the command range; bernstein[j]: coefficients (N) of the piece between k_j and
k_j+1, F = sum_i b_i C(n, i) s^i (1 - s)^(n - i) with s = (u - k_j) / (k_j+1 - k_j). Coefficients
moving away from 0 make the branch monotone; consecutive pieces share their end coefficient.
)doc")
      .def(py::init<>())
      .def(py::init([](std::vector<double> knots, std::vector<std::vector<double>> bernstein) {
             ThrustCurvePieces p;
             p.knots = std::move(knots);
             p.bernstein = std::move(bernstein);
             return p;
           }),
           py::arg("knots"), py::arg("bernstein"))
      .def_readwrite("knots", &ThrustCurvePieces::knots, "Commands between the pieces.")
      .def_readwrite("bernstein", &ThrustCurvePieces::bernstein,
                     "Bernstein coefficients of each piece, N.")
      .def("empty", &ThrustCurvePieces::empty, "True when not used.")
      .def("__eq__", [](const ThrustCurvePieces& a, const ThrustCurvePieces& b) { return a == b; });

  py::class_<ThrustCurveCurrent>(m, "ThrustCurveCurrent", R"doc(
Supply current against command at one voltage (YAML: ``current: {command, current_A}``), from a
bench table's current column: linear between rows, held at the end rows.
)doc")
      .def(py::init<>())
      .def(py::init([](std::vector<double> command, std::vector<double> current_A) {
             ThrustCurveCurrent c;
             c.command = std::move(command);
             c.current_A = std::move(current_A);
             return c;
           }),
           py::arg("command"), py::arg("current_A"))
      .def_readwrite("command", &ThrustCurveCurrent::command,
                     "Commands (normalised), strictly increasing.")
      .def_readwrite("current_A", &ThrustCurveCurrent::current_A,
                     "Supply current at each command, A.")
      .def("empty", &ThrustCurveCurrent::empty, "True when not given.")
      .def("__eq__", [](const ThrustCurveCurrent& a, const ThrustCurveCurrent& b) { return a == b; });

  py::class_<ThrustCurveShape>(m, "ThrustCurveShape",
                               "A thrust curve at one supply voltage, as in the vehicle YAML.")
      .def(py::init<>())
      .def_readwrite("coefficients", &ThrustCurveShape::coefficients,
                     "One polynomial for both directions: N per u^i, low -> high degree.")
      .def_readwrite("forward", &ThrustCurveShape::forward, "Forward-branch polynomial.")
      .def_readwrite("reverse", &ThrustCurveShape::reverse, "Reverse-branch polynomial.")
      .def_readwrite("forward_pieces", &ThrustCurveShape::forward_pieces,
                     "Forward branch as pieces (instead of the polynomial; empty: not used).")
      .def_readwrite("reverse_pieces", &ThrustCurveShape::reverse_pieces,
                     "Reverse branch as pieces (instead of the polynomial; empty: not used).")
      .def_readwrite("dead_band_min", &ThrustCurveShape::dead_band_min, "Command, <= 0.")
      .def_readwrite("dead_band_max", &ThrustCurveShape::dead_band_max, "Command, >= 0.")
      .def_readwrite("voltage_V", &ThrustCurveShape::voltage_V, "Supply voltage, V (nan: unstated).")
      .def_readwrite("current", &ThrustCurveShape::current,
                     "Supply current against command at voltage_V (empty: no power model).");

  py::class_<ThrustCurveSpec>(m, "ThrustCurveSpec", "The `thrust_curve` block of a thruster.")
      .def(py::init<>())
      .def_readwrite("command_min", &ThrustCurveSpec::command_min)
      .def_readwrite("command_max", &ThrustCurveSpec::command_max)
      .def_readwrite("shapes", &ThrustCurveSpec::shapes,
                     "One shape (plain curve) or several at increasing voltage_V.")
      .def_readwrite("nominal_voltage_V", &ThrustCurveSpec::nominal_voltage_V)
      .def_property_readonly("voltage_aware", &ThrustCurveSpec::voltage_aware);

  py::class_<ThrustCommand>(m, "ThrustCommand", "What ThrustCurve.command() gives.")
      .def_readonly("command", &ThrustCommand::command, "Command to send (normalised).")
      .def_readonly("force_N", &ThrustCommand::force_N, "Force that command gives, N.")
      .def_readonly("saturated", &ThrustCommand::saturated,
                    "True when the requested force was not reachable.")
      .def_readonly("status", &ThrustCommand::status)
      .def("__iter__", [](const ThrustCommand& c) {
        return py::iter(py::make_tuple(c.command, c.force_N, c.saturated));
      })
      .def("__repr__", [](const ThrustCommand& c) {
        return "ThrustCommand(command=" + std::to_string(c.command) +
               ", force_N=" + std::to_string(c.force_N) +
               ", saturated=" + (c.saturated ? "True" : "False") + ")";
      });

  py::class_<ThrustCurve>(m, "ThrustCurve", R"doc(
Static thrust curve F(u) of a thruster: force in N for a normalised command u.

F is a polynomial in u (coefficients low -> high degree, paper Eq. 4), or separate forward and
reverse branches (polynomials, or piecewise Bernstein: ThrustCurvePieces), with an optional dead band [d-, d+] of commands that give no thrust. Only the
monotone part of each branch next to the dead band is used for inversion; its ends give the
achievable range [min_force_N, max_force_N]. command(F) inverts exactly (1e-9 N) where F is
reachable, else returns the nearest reachable force flagged saturated; 0 N gives u = 0.
)doc")
      .def(py::init([](const std::vector<double>& coefficients, std::pair<double, double> range,
                       std::pair<double, double> dead_band) {
             ThrustCurveSpec spec;
             spec.command_min = range.first;
             spec.command_max = range.second;
             ThrustCurveShape shape;
             shape.coefficients = coefficients;
             shape.dead_band_min = dead_band.first;
             shape.dead_band_max = dead_band.second;
             spec.shapes.push_back(shape);
             return ThrustCurve(spec);
           }),
           py::arg("coefficients"), py::arg("command_range") = std::pair<double, double>(-1.0, 1.0),
           py::arg("dead_band") = std::pair<double, double>(0.0, 0.0),
           R"doc(A polynomial curve.

Parameters
----------
coefficients : sequence of float
    N per uⁱ, low -> high degree (|c| <= 1e9).
command_range : (float, float)
    (min, max) command, min <= 0 <= max.
dead_band : (float, float)
    (min, max) commands with no thrust.

Raises
------
ConfigError
    On a bad curve, naming the field.
)doc")
      .def(py::init<const ThrustCurveSpec&, const std::string&>(), py::arg("spec"),
           py::arg("path") = "thrust_curve", R"doc(A curve from a vehicle's thrust-curve block.

Parameters
----------
spec : ThrustCurveSpec
    Shapes (polynomial or Bernstein branches, dead band, voltage), command range.
path : str
    Named in the ConfigError of a bad curve.
)doc")
      .def("force",
           [](const ThrustCurve& c, const py::object& u) {
             return py_args::map_scalar_or_array(u, "command", [&c](double x) { return c.force(x); });
           },
           py::arg("command"), R"doc(Force for a command.

Parameters
----------
command : float or array_like
    Normalised command u; clamped to the command range first.

Returns
-------
float or numpy.ndarray
    F(u), N (same shape as command; 0 inside the dead band and at u = 0).
)doc")
      .def("slope",
           [](const ThrustCurve& c, const py::object& u) {
             return py_args::map_scalar_or_array(u, "command", [&c](double x) { return c.slope(x); });
           },
           py::arg("command"), R"doc(Slope of the curve.

Parameters
----------
command : float or array_like
    Normalised command u.

Returns
-------
float or numpy.ndarray
    dF/du, N per unit command (0 inside the dead band).
)doc")
      .def("current_A",
           [](const ThrustCurve& c, const py::object& u) {
             return py_args::map_scalar_or_array(u, "command", [&c](double x) { return c.current_A(x); });
           },
           py::arg("command"), R"doc(Supply current the thruster draws at a command.

Parameters
----------
command : float or array_like
    Normalised command u (clamped to the command range).

Returns
-------
float or numpy.ndarray
    Current, A: the shape's current table interpolated linearly in u (and between the two nearest
    voltages of a voltage-aware curve); NaN when the curve has no current table (has_current).
)doc")
      .def("power_W",
           [](const ThrustCurve& c, const py::object& u) {
             return py_args::map_scalar_or_array(u, "command", [&c](double x) { return c.power_W(x); });
           },
           py::arg("command"), R"doc(Electrical power the thruster draws at a command.

Parameters
----------
command : float or array_like
    Normalised command u.

Returns
-------
float or numpy.ndarray
    current_A(u) times the curve's voltage (voltage_V), W; NaN without a current table or a voltage.
)doc")
      .def_property_readonly("has_current", &ThrustCurve::has_current,
                             "True when the curve carries current tables (a power model).")
      .def("command", &ThrustCurve::command, py::arg("force_N"), R"doc(The command for a force request.

Parameters
----------
force_N : float
    Requested force, N (along the thrust axis; negative in reverse).

Returns
-------
ThrustCommand
    (command, force_N achieved, saturated): an unreachable force gives the nearest reachable one,
    flagged; exact to 1e-9 N otherwise.
)doc")
      .def("command_array",
           [](const ThrustCurve& c, const py::object& forces) {
             const Eigen::VectorXd f = py_args::dynamic_vector(forces, "force_N");
             py::array_t<double> u(f.size()), achieved(f.size());
             py::array_t<bool> sat(f.size());
             auto pu = u.mutable_unchecked<1>();
             auto pf = achieved.mutable_unchecked<1>();
             auto ps = sat.mutable_unchecked<1>();
             for (Eigen::Index i = 0; i < f.size(); ++i) {
               const ThrustCommand r = c.command(f[i]);
               pu(i) = r.command;
               pf(i) = r.force_N;
               ps(i) = r.saturated;
             }
             return py::make_tuple(u, achieved, sat);
           },
           py::arg("force_N"), R"doc(Vectorised command().

Parameters
----------
force_N : array_like, shape (n,)
    Requested forces, N.

Returns
-------
tuple of numpy.ndarray, each shape (n,)
    Commands, achieved forces (N) and saturated flags.
)doc")
      .def_property_readonly("min_force_N", &ThrustCurve::min_force_N, "Most negative force, N.")
      .def_property_readonly("max_force_N", &ThrustCurve::max_force_N, "Largest force, N.")
      .def_property_readonly("min_forward_force_N", &ThrustCurve::min_forward_force_N,
                             "Force at the forward dead-band edge, N.")
      .def_property_readonly("max_reverse_force_N", &ThrustCurve::max_reverse_force_N,
                             "Force at the reverse dead-band edge, N.")
      .def_property_readonly("min_usable_command", &ThrustCurve::min_usable_command,
                             "Command where min_force_N is reached.")
      .def_property_readonly("max_usable_command", &ThrustCurve::max_usable_command,
                             "Command where max_force_N is reached.")
      .def_property_readonly("dead_band", [](const ThrustCurve& c) {
        return std::make_pair(c.dead_band_min(), c.dead_band_max());
      }, "(min, max) commands of the dead band at the current voltage.")
      .def_property_readonly("command_range", [](const ThrustCurve& c) {
        return std::make_pair(c.command_min(), c.command_max());
      })
      .def_property_readonly("voltage_aware", &ThrustCurve::voltage_aware)
      .def_property_readonly("voltage_V", &ThrustCurve::voltage_V, "Current supply voltage, V.")
      .def("set_voltage", &ThrustCurve::set_voltage, py::arg("voltage_V"),
           R"doc(Re-evaluate a voltage-aware curve at a supply voltage (a plain curve ignores it).

Parameters
----------
voltage_V : float
    Supply voltage, V.

Returns
-------
Status
    ok; saturated outside the table's voltages (the nearest is used); fallback for a non-finite V
    (curve unchanged).
)doc")
      .def_property_readonly("spec", &ThrustCurve::spec)
      .def("__repr__", [](const ThrustCurve& c) {
        return "ThrustCurve(force " + std::to_string(c.min_force_N()) + " .. " +
               std::to_string(c.max_force_N()) + " N)";
      });
}
