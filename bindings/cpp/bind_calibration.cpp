// mvp_gnc._core.calibration: the Ceres fits of the calibration tools (mvp/calibration/*.hpp).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>

#include "mvp/calibration/sensor_calibration.hpp"
#include "mvp/calibration/thrust_fit.hpp"
#include "mvp/calibration/track_alignment.hpp"
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

/// An (n, cols) float array (n = -1: any), else InputError naming the argument and the shape.
Eigen::MatrixXd rows_of(const py::handle& obj, const std::string& name, long n, long cols) {
  auto a = py_args::as_array(obj, name);
  if (!a || a.ndim() != 2 || a.shape(1) != cols || (n >= 0 && a.shape(0) != n)) {
    throw InputError(name, a ? "shape " + py_args::shape_text(a) : py_args::repr_short(obj),
                     "expected shape (" + (n >= 0 ? std::to_string(n) : std::string("n")) + ", " +
                         std::to_string(cols) + ")");
  }
  Eigen::MatrixXd m(a.shape(0), cols);
  for (py::ssize_t r = 0; r < a.shape(0); ++r)
    for (py::ssize_t c = 0; c < cols; ++c) m(r, c) = a.at(r, c);
  return m;
}

py::list parameter_list(const std::vector<CalibrationParameter>& parameters) {
  py::list params;
  for (const auto& p : parameters) {
    py::dict one;
    one["name"] = p.name;
    one["unit"] = p.unit;
    one["nominal"] = p.nominal;
    one["estimate"] = p.estimate;
    one["std"] = p.std;
    one["prior_std"] = p.prior_std;
    one["estimated"] = p.estimated;
    params.append(one);
  }
  return params;
}

py::dict result_dict(const SensorCalibrationResult& r, const std::vector<std::string>& ref_names) {
  py::dict d;
  d["parameters"] = parameter_list(r.parameters);
  d["correlation"] = r.correlation;
  const Quaternion& q = r.dvl_mount_orientation;
  d["dvl_mount_rpy_rad"] = Vector3(euler_from_quaternion(q));
  d["dvl_error_rpy_rad"] = Vector3(r.dvl_error_rpy_rad);
  d["dvl_scale"] = r.dvl_scale;
  d["dvl_time_offset_s"] = r.dvl_time_offset_s;
  d["dvl_lever_arm_m"] = Vector3(r.dvl_lever_arm_m);
  py::dict arms;
  for (std::size_t i = 0; i < r.reference_lever_arm_m.size(); ++i) arms[py::str(ref_names[i])] = Vector3(r.reference_lever_arm_m[i]);
  d["reference_lever_arm_m"] = arms;
  d["depth_offset_m"] = r.depth_offset_m;
  d["depth_scale"] = r.depth_scale;
  d["variance_factor"] = r.variance_factor;
  d["fix_time_s"] = r.fix_time_s;
  d["fix_reference_ne"] = r.fix_reference_ne;
  d["fix_before_ne"] = r.fix_before_ne;
  d["fix_after_ne"] = r.fix_after_ne;
  d["fix_segment"] = r.fix_segment;
  d["fix_source"] = r.fix_source;
  d["depth_window_time_s"] = r.depth_window_time_s;
  d["depth_window_before_m"] = r.depth_window_before_m;
  d["depth_window_after_m"] = r.depth_window_after_m;
  d["depth_window_sigma_m"] = r.depth_window_sigma_m;
  d["chi2_fixes"] = r.chi2_fixes;
  d["chi2_windows"] = r.chi2_windows;
  d["chi2_zeros"] = r.chi2_zeros;
  d["depth_zero_time_s"] = r.depth_zero_time_s;
  d["depth_zero_before_m"] = r.depth_zero_before_m;
  d["depth_zero_after_m"] = r.depth_zero_after_m;
  d["segments"] = r.segments;
  d["iterations"] = r.iterations;
  d["converged"] = r.converged;
  d["message"] = r.message;
  return d;
}

}  // namespace

void bind_calibration(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "calibration", "Ceres fits of the calibration tools (use mvp_gnc.calibration).");

  py::enum_<RobustLoss>(m, "RobustLoss", "Robust loss of the thrust fit.")
      .value("none", RobustLoss::none, "plain least squares")
      .value("huber", RobustLoss::huber, "quadratic below the scale, linear above")
      .value("cauchy", RobustLoss::cauchy, "log(1 + r²/a²): strong outlier rejection")
      .value("soft_l1", RobustLoss::soft_l1, "smooth L1")
      .def("__str__", [](RobustLoss l) { return std::string(to_string(l)); });

  py::enum_<ThrustObjective>(m, "ThrustObjective", "What the final thrust fit minimises.")
      .value("least_squares", ThrustObjective::least_squares, "the robust least-squares cost")
      .value("minimax", ThrustObjective::minimax,
             "the largest error over the inliers (Lawson's reweighting after the robust fit)")
      .def("__str__", [](ThrustObjective o) { return std::string(to_string(o)); });

  py::class_<ThrustFitOptions>(m, "ThrustFitOptions", "Settings of fit_thrust_curve().")
      .def(py::init<>())
      .def_readwrite("degree", &ThrustFitOptions::degree,
                     "Bernstein degree in u per branch (1..15); 0: chosen by cross-validation.")
      .def_readwrite("min_degree", &ThrustFitOptions::min_degree, "Lowest degree tried by CV.")
      .def_readwrite("max_degree", &ThrustFitOptions::max_degree, "Highest degree tried by CV (<= 15).")
      .def_readwrite("folds", &ThrustFitOptions::folds, "K of the K-fold cross-validation.")
      .def_readwrite("degree_tolerance", &ThrustFitOptions::degree_tolerance,
                     "Lowest degree whose CV score is within (1 + tol) x the best.")
      .def_readwrite("degree_voltage", &ThrustFitOptions::degree_voltage,
                     "Polynomial degree of the surface in V; -1: min(2, voltages - 1).")
      .def_readwrite("dead_band_degree_voltage", &ThrustFitOptions::dead_band_degree_voltage,
                     "Degree (0 or 1) of the dead-band edges in V.")
      .def_readwrite("loss", &ThrustFitOptions::loss, "RobustLoss.")
      .def_readwrite("loss_scale", &ThrustFitOptions::loss_scale,
                     "Robust-loss scale, a fraction of the branch's full thrust.")
      .def_readwrite("objective", &ThrustFitOptions::objective, "ThrustObjective.")
      .def_readwrite("outlier_threshold", &ThrustFitOptions::outlier_threshold,
                     "Minimax: robust-fit residuals above this fraction of full thrust are outliers.")
      .def_readwrite("minimax_iterations", &ThrustFitOptions::minimax_iterations,
                     "Lawson iterations of the minimax refinement.")
      .def_readwrite("minimax_absolute", &ThrustFitOptions::minimax_absolute,
                     "Minimax tolerance band: sigma = clip(relative |F|, absolute / 4, absolute), "
                     "fractions of full thrust.")
      .def_readwrite("minimax_relative", &ThrustFitOptions::minimax_relative)
      .def_readwrite("fit_dead_band", &ThrustFitOptions::fit_dead_band,
                     "Fit the dead band (False: use dead_band_min/max).")
      .def_readwrite("dead_band_min", &ThrustFitOptions::dead_band_min, "Command, <= 0.")
      .def_readwrite("dead_band_max", &ThrustFitOptions::dead_band_max, "Command, >= 0.")
      .def_readwrite("continuous_at_dead_band", &ThrustFitOptions::continuous_at_dead_band,
                     "Force -> 0 at the dead-band edge (no jump).")
      .def_readwrite("monotone_from_forward", &ThrustFitOptions::monotone_from_forward,
                     "|command| from which the forward branch is certified monotone (at most its "
                     "dead-band edge; nan: the edge).")
      .def_readwrite("monotone_from_reverse", &ThrustFitOptions::monotone_from_reverse,
                     "|command| from which the reverse branch is certified monotone (nan: the edge).")
      .def_readwrite("command_min", &ThrustFitOptions::command_min, "Lowest command (<= 0).")
      .def_readwrite("command_max", &ThrustFitOptions::command_max, "Highest command (> 0).")
      .def_readwrite("max_iterations", &ThrustFitOptions::max_iterations, "Ceres iterations per solve.")
      .def_readwrite("max_pieces", &ThrustFitOptions::max_pieces,
                     "Most pieces per branch (1: one polynomial); single-voltage fits only.")
      .def_readwrite("piece_target", &ThrustFitOptions::piece_target,
                     "Knots are added while the branch's max error over its inliers exceeds this "
                     "fraction of full thrust.");

  py::class_<ThrustBranchFit>(m, "ThrustBranchFit", R"doc(
One fitted branch (forward u > 0 or reverse u < 0): F = sign * sum_kj C[k, j] B_k^n(s) B_j^p(t),
s = (|u| - base) / (extent - base), t = (V - V_lo) / (V_hi - V_lo); 0 inside the dead band.
)doc")
      .def_readonly("sign", &ThrustBranchFit::sign, "+1 forward, -1 reverse.")
      .def_readonly("present", &ThrustBranchFit::present, "False: no branch (one-way thruster).")
      .def_readonly("degree", &ThrustBranchFit::degree, "Bernstein degree n in u.")
      .def_readonly("degree_voltage", &ThrustBranchFit::degree_voltage, "Degree p in V.")
      .def_readonly("extent", &ThrustBranchFit::extent, "|command| at the end of the range.")
      .def_readonly("base", &ThrustBranchFit::base, "|command| where the Bernstein domain starts.")
      .def_readonly("force_scale_N", &ThrustBranchFit::force_scale_N, "Largest |F| in the data, N.")
      .def_readonly("coefficients_N", &ThrustBranchFit::coefficients_N,
                    "Bernstein coefficients C, N, shape (n + 1, p + 1); non-decreasing in k.")
      .def_readonly("knots", &ThrustBranchFit::knots,
                    "|command| knots base < ... < extent of the pieces (two: one piece).")
      .def_readonly("pieces", &ThrustBranchFit::pieces,
                    "Bernstein coefficients (N, sign * F) of each piece (single-voltage fits).")
      .def_readonly("dead_band_coefficients", &ThrustBranchFit::dead_band_coefficients,
                    "|dead-band edge|(t), monomial coefficients in t.")
      .def_readonly("dead_band_voltages_V", &ThrustBranchFit::dead_band_voltages_V)
      .def_readonly("dead_band_estimates", &ThrustBranchFit::dead_band_estimates,
                    "|command| of each voltage's profiled dead-band edge.")
      .def_readonly("cv_degrees", &ThrustBranchFit::cv_degrees, "Degrees tried (empty: given).")
      .def_readonly("cv_scores", &ThrustBranchFit::cv_scores,
                    "Mean held-out robust loss of each degree (units of full thrust squared).")
      .def_readonly("samples", &ThrustBranchFit::samples)
      .def_readonly("rms_N", &ThrustBranchFit::rms_N, "RMS residual on this side, N.")
      .def_readonly("max_abs_N", &ThrustBranchFit::max_abs_N, "Largest |residual| on this side, N.")
      .def_readonly("outliers", &ThrustBranchFit::outliers,
                    "Samples left out of the minimax refinement.")
      .def_readonly("iterations", &ThrustBranchFit::iterations)
      .def_readonly("termination", &ThrustBranchFit::termination, "Ceres termination message.");

  py::class_<ThrustFit>(m, "ThrustFit", "A fitted thrust surface F(u, V) (see fit_thrust_curve).")
      .def_readonly("forward", &ThrustFit::forward)
      .def_readonly("reverse", &ThrustFit::reverse)
      .def_property_readonly("command_range", [](const ThrustFit& f) {
        return std::make_pair(f.command_min, f.command_max);
      })
      .def_property_readonly("voltage_range", [](const ThrustFit& f) {
        return std::make_pair(f.voltage_min_V, f.voltage_max_V);
      }, "(min, max) data voltage, V (nan: single unknown voltage).")
      .def_readonly("voltages_V", &ThrustFit::voltages_V, "Distinct data voltages, V.")
      .def_property_readonly("voltage_aware", &ThrustFit::voltage_aware)
      .def("force",
           [](const ThrustFit& f, const py::object& command, double voltage_V) {
             return py_args::map_scalar_or_array(
                 command, "command", [&](double u) { return f.force(u, voltage_V); });
           },
           py::arg("command"), py::arg("voltage_V") = std::nan(""),
           "F(u, V) in N (command scalar or array; V in volts, ignored without voltages).")
      .def("dead_band", &ThrustFit::dead_band, py::arg("voltage_V") = std::nan(""),
           "(min, max) commands of the dead band at V.")
      .def("shape", &ThrustFit::shape, py::arg("voltage_V") = std::nan(""),
           "The slice at V as a ThrustCurveShape (monomial forward/reverse in u, low -> high).")
      .def("spec", &ThrustFit::spec, py::arg("voltages") = std::vector<double>{},
           py::arg("nominal_voltage_V") = std::nan(""),
           "A ThrustCurveSpec: one shape, or a voltage table at `voltages` (V, increasing; "
           "default: the data voltages).");

  m.def(
      "fit_thrust_curve",
      [](const py::object& command, const py::object& force_N, const py::object& voltage_V,
         const ThrustFitOptions& options) {
        ThrustData d;
        d.command = py_args::dynamic_vector(command, "command");
        d.force_N = py_args::dynamic_vector(force_N, "force_N", static_cast<long>(d.command.size()));
        if (!voltage_V.is_none())
          d.voltage_V = py_args::dynamic_vector(voltage_V, "voltage_V", static_cast<long>(d.command.size()));
        py::gil_scoped_release release;
        return fit_thrust_curve(d, options);
      },
      py::arg("command"), py::arg("force_N"), py::arg("voltage_V") = py::none(),
      py::arg("options") = ThrustFitOptions(), R"doc(
Fit a monotone thrust surface F(u, V) with Ceres.

command: normalised commands u, shape (n,); force_N: forces in N, shape (n,), negative in
reverse; voltage_V: supply voltage of each sample in V, shape (n,), or None (one unknown voltage).
Returns a ThrustFit. Raises ValueError naming the problem on bad input.
)doc");

  m.def(
      "calibrate_sensors",
      [](const py::object& attitude_time_s, const py::object& attitude_rpy_rad, const py::object& attitude_rate_rad_s,
         double attitude_noise_rad, const py::object& dvl_time_s, const py::object& dvl_velocity_m_s,
         double dvl_noise_m_s, const py::object& dvl_mount_position_m, const py::object& dvl_mount_rpy_rad,
         const py::list& references, const py::object& depth_time_s, const py::object& depth_m, double depth_noise_m,
         const py::object& depth_lever_arm_m, const py::dict& estimate, const RobustLoss loss, double loss_scale,
         double surface_z_m, double max_time_offset_s, double max_dvl_gap_s, int min_fixes,
         double heading_noise_rad, double knot_spacing_s, double depth_window_s) {
        AttitudeTrack att;
        att.time_s = py_args::dynamic_vector(attitude_time_s, "attitude_time_s");
        const long na = static_cast<long>(att.time_s.size());
        att.rpy_rad = rows_of(attitude_rpy_rad, "attitude_rpy_rad", na, 3);
        att.rate_rad_s = rows_of(attitude_rate_rad_s, "attitude_rate_rad_s", na, 3);
        att.roll_pitch_noise_rad = attitude_noise_rad;
        att.heading_noise_rad = heading_noise_rad;
        DvlTrack dvl;
        dvl.time_s = py_args::dynamic_vector(dvl_time_s, "dvl_time_s");
        dvl.velocity_m_s = rows_of(dvl_velocity_m_s, "dvl_velocity_m_s", static_cast<long>(dvl.time_s.size()), 3);
        dvl.noise_m_s = dvl_noise_m_s;
        dvl.mount = Pose::from_rpy(py_args::vector<3>(dvl_mount_position_m, "dvl_mount_position_m"),
                                   py_args::vector<3>(dvl_mount_rpy_rad, "dvl_mount_rpy_rad"));
        std::vector<PositionFixes> refs;
        std::vector<std::string> names;
        for (std::size_t i = 0; i < references.size(); ++i) {
          const std::string path = "references[" + std::to_string(i) + "]";
          if (!py::isinstance<py::dict>(references[i]))
            throw InputError(path, py_args::repr_short(references[i]),
                             "expected a dict {name, time_s, position_ned_m, horizontal_std_m, height_std_m, lever_arm_m}");
          const py::dict r = references[i].cast<py::dict>();
          for (const char* key : {"name", "time_s", "position_ned_m", "horizontal_std_m", "lever_arm_m"})
            if (!r.contains(key)) throw InputError(path + "." + key, "(missing)", "required");
          PositionFixes f;
          f.name = py::str(r["name"]).cast<std::string>();
          f.time_s = py_args::dynamic_vector(r["time_s"], path + ".time_s");
          const long n = static_cast<long>(f.time_s.size());
          f.position_ned_m = rows_of(r["position_ned_m"], path + ".position_ned_m", n, 3);
          f.horizontal_std_m = py_args::dynamic_vector(r["horizontal_std_m"], path + ".horizontal_std_m", n);
          if (r.contains("height_std_m") && !r["height_std_m"].is_none())
            f.height_std_m = py_args::dynamic_vector(r["height_std_m"], path + ".height_std_m", n);
          f.lever_arm_m = py_args::vector<3>(r["lever_arm_m"], path + ".lever_arm_m");
          names.push_back(f.name);
          refs.push_back(std::move(f));
        }
        DepthTrack depth;
        const bool has_depth = !depth_time_s.is_none();
        if (has_depth) {
          depth.time_s = py_args::dynamic_vector(depth_time_s, "depth_time_s");
          depth.depth_m = py_args::dynamic_vector(depth_m, "depth_m", static_cast<long>(depth.time_s.size()));
          depth.noise_m = depth_noise_m;
          depth.lever_arm_m = py_args::vector<3>(depth_lever_arm_m, "depth_lever_arm_m");
        }
        SensorCalibrationOptions o;
        o.loss = loss;
        o.loss_scale = loss_scale;
        o.surface_z_m = surface_z_m;
        o.max_time_offset_s = max_time_offset_s;
        o.max_dvl_gap_s = max_dvl_gap_s;
        o.min_fixes = min_fixes;
        o.knot_spacing_s = knot_spacing_s;
        o.depth_window_s = depth_window_s;
        bool* flags[] = {&o.dvl_rotation, &o.dvl_scale, &o.dvl_lever_arm, &o.dvl_time_offset,
                         &o.reference_lever_arm, &o.depth_offset, &o.depth_scale, &o.vertical_lever_arms};
        const char* keys[] = {"dvl_rotation", "dvl_scale", "dvl_lever_arm", "dvl_time_offset",
                              "reference_lever_arm", "depth_offset", "depth_scale", "vertical_lever_arms"};
        for (auto kv : estimate) {
          const std::string key = py::str(kv.first).cast<std::string>();
          bool found = false;
          for (int i = 0; i < 8; ++i)
            if (key == keys[i]) {
              *flags[i] = kv.second.cast<bool>();
              found = true;
            }
          if (!found)
            throw InputError("estimate." + key, py_args::repr_short(kv.second),
                             "expected one of dvl_rotation, dvl_scale, dvl_lever_arm, dvl_time_offset, "
                             "reference_lever_arm, depth_offset, depth_scale, vertical_lever_arms");
        }
        SensorCalibrationResult res;
        {
          py::gil_scoped_release release;
          res = calibrate_sensors(att, dvl, refs, has_depth ? &depth : nullptr, o);
        }
        return result_dict(res, names);
      },
      py::arg("attitude_time_s"), py::arg("attitude_rpy_rad"), py::arg("attitude_rate_rad_s"),
      py::arg("attitude_noise_rad"), py::arg("dvl_time_s"), py::arg("dvl_velocity_m_s"), py::arg("dvl_noise_m_s"),
      py::arg("dvl_mount_position_m"), py::arg("dvl_mount_rpy_rad"), py::arg("references"),
      py::arg("depth_time_s") = py::none(), py::arg("depth_m") = py::none(), py::arg("depth_noise_m") = 0.01,
      py::arg("depth_lever_arm_m") = py::make_tuple(0.0, 0.0, 0.0), py::arg("estimate") = py::dict(),
      py::arg("loss") = RobustLoss::huber, py::arg("loss_scale") = 3.0, py::arg("surface_z_m") = 0.0,
      py::arg("max_time_offset_s") = 1.0, py::arg("max_dvl_gap_s") = 2.0, py::arg("min_fixes") = 20,
      py::arg("heading_noise_rad") = 0.0035, py::arg("knot_spacing_s") = 10.0,
      py::arg("depth_window_s") = SensorCalibrationOptions{}.depth_window_s,
      R"doc(
Batch calibration of the DVL mounting (rotation error on SO(3), scale, lever arm, time offset), the
position references' lever arms and the depth sensor's zero offset and scale, with Ceres
(mvp/calibration/sensor_calibration.hpp). Use mvp_gnc.calibration.calibrate_sensors, which builds
these arrays from sensor streams. Returns a dict of the estimates, per-parameter σ, correlations
and residuals before/after. Raises ValueError naming what is missing on bad input.
)doc");

  py::class_<TrackAlignmentOptions>(m, "TrackAlignmentOptions", "Settings of align_tracks().")
      .def(py::init<>())
      .def_readwrite("estimate_time_offset", &TrackAlignmentOptions::estimate_time_offset,
                     "estimate the time offset (timed tracks only)")
      .def_readwrite("max_time_offset_s", &TrackAlignmentOptions::max_time_offset_s,
                     "|time offset| searched and bounded, s")
      .def_readwrite("max_track_gap_s", &TrackAlignmentOptions::max_track_gap_s,
                     "a fix is used where the track's samples around it are at most this far apart, s")
      .def_readwrite("loss", &TrackAlignmentOptions::loss, "robust loss on each fix")
      .def_readwrite("loss_scale", &TrackAlignmentOptions::loss_scale, "robust-loss scale, units of sigma")
      .def_readwrite("noise_m", &TrackAlignmentOptions::noise_m,
                     "1 sigma of a fix per axis, m; 0: estimated from the residuals (MAD)")
      .def_readwrite("outlier_sigmas", &TrackAlignmentOptions::outlier_sigmas,
                     "a residual beyond this many sigma after the fit is an outlier")
      .def_readwrite("min_pairs", &TrackAlignmentOptions::min_pairs, "fewest fixes overlapping the track");

  py::class_<TrackAlignment>(m, "TrackAlignment", R"doc(
The similarity and time offset that carry a track onto a reference (see align_tracks): reference =
scale * R(rotation) * track(t + time_offset) + translation, rotation positive clockwise seen from
above (about NED +z), north, east in m.
)doc")
      .def_readonly("rotation_rad", &TrackAlignment::rotation_rad, "track frame -> reference frame, rad")
      .def_readonly("scale", &TrackAlignment::scale)
      .def_readonly("translation_m", &TrackAlignment::translation_m, "(2,) north, east, m")
      .def_readonly("time_offset_s", &TrackAlignment::time_offset_s,
                    "the track's stamp minus the reference's clock, s (0 when not estimated)")
      .def_readonly("time_offset_estimated", &TrackAlignment::time_offset_estimated)
      .def_readonly("rotation_std_rad", &TrackAlignment::rotation_std_rad)
      .def_readonly("scale_std", &TrackAlignment::scale_std)
      .def_readonly("translation_std_m", &TrackAlignment::translation_std_m, "(2,) m")
      .def_readonly("time_offset_std_s", &TrackAlignment::time_offset_std_s)
      .def_readonly("correlation", &TrackAlignment::correlation, "(5, 5) of rotation, scale, north, east, time offset")
      .def_readonly("noise_m", &TrackAlignment::noise_m, "the fix sigma used (given or estimated), m")
      .def_readonly("chi2_scale", &TrackAlignment::chi2_scale, "factor applied to the covariance (>= 1)")
      .def_readonly("pairs", &TrackAlignment::pairs, "fixes used (overlapping the track)")
      .def_readonly("outliers", &TrackAlignment::outliers)
      .def_readonly("rms_before_m", &TrackAlignment::rms_before_m, "residual RMS of the tracks as logged, m")
      .def_readonly("rms_after_m", &TrackAlignment::rms_after_m, "residual RMS over the inliers after, m")
      .def_readonly("median_after_m", &TrackAlignment::median_after_m)
      .def_readonly("residual_m", &TrackAlignment::residual_m, "(reference rows,) |residual| after, m; NaN: unused")
      .def_readonly("outlier", &TrackAlignment::outlier, "(reference rows,) 1 for an outlier")
      .def_readonly("iterations", &TrackAlignment::iterations)
      .def_readonly("termination", &TrackAlignment::termination);

  m.def(
      "align_tracks",
      [](const py::object& track_ne_m, const py::object& reference_ne_m, const py::object& track_time_s,
         const py::object& reference_time_s, const TrackAlignmentOptions& options) {
        HorizontalTrack track, ref;
        track.ne_m = rows_of(track_ne_m, "track_ne_m", -1, 2);
        ref.ne_m = rows_of(reference_ne_m, "reference_ne_m", -1, 2);
        if (!track_time_s.is_none())
          track.time_s = py_args::dynamic_vector(track_time_s, "track_time_s", static_cast<long>(track.ne_m.rows()));
        if (!reference_time_s.is_none())
          ref.time_s = py_args::dynamic_vector(reference_time_s, "reference_time_s", static_cast<long>(ref.ne_m.rows()));
        py::gil_scoped_release release;
        return align_tracks(track, ref, options);
      },
      py::arg("track_ne_m"), py::arg("reference_ne_m"), py::arg("track_time_s") = py::none(),
      py::arg("reference_time_s") = py::none(), py::arg("options") = TrackAlignmentOptions(), R"doc(
2-D track-to-track alignment with Ceres (mvp/calibration/track_alignment.hpp): the rotation, scale,
translation and time offset that carry the track onto the reference, robust to outlying fixes,
with the 1 sigma of each.

track_ne_m: (n, 2) north, east, m; reference_ne_m: (m, 2) north, east, m (the fixes);
track_time_s, reference_time_s: (n,), (m,) strictly increasing, s, on clocks within
options.max_time_offset_s of each other, or both None (then row k pairs with row k). Returns a
TrackAlignment. Raises ValueError naming the field on bad input. mvp_gnc.calibration.align_tracks
reads them from a CSV.
)doc");

  m.def("apply_alignment",
        [](const TrackAlignment& a, const py::object& ne_m) { return apply_alignment(a, rows_of(ne_m, "ne_m", -1, 2)); },
        py::arg("alignment"), py::arg("ne_m"),
        "(n, 2) north, east in the reference's frame, m, of (n, 2) track positions.");

  m.def(
      "calibrate_magnetometer",
      [](const py::object& attitude_time_s, const py::object& attitude_rpy_rad, double attitude_noise_rad,
         double heading_noise_rad, const py::object& mag_time_s, const py::object& mag_field_T, double mag_noise_T,
         const py::object& mag_mount_rpy_rad, double field_T, double declination_rad, double inclination_rad,
         double prior_inclination_rad, bool rotation, const RobustLoss loss, double loss_scale, int min_samples) {
        AttitudeTrack att;
        att.time_s = py_args::dynamic_vector(attitude_time_s, "attitude_time_s");
        const long na = static_cast<long>(att.time_s.size());
        att.rpy_rad = rows_of(attitude_rpy_rad, "attitude_rpy_rad", na, 3);
        att.rate_rad_s = Eigen::MatrixXd::Zero(na, 3);  // not used by the magnetometer's fit
        att.roll_pitch_noise_rad = attitude_noise_rad;
        att.heading_noise_rad = heading_noise_rad;
        MagnetometerTrack mag;
        mag.time_s = py_args::dynamic_vector(mag_time_s, "mag_time_s");
        mag.field_T = rows_of(mag_field_T, "mag_field_T", static_cast<long>(mag.time_s.size()), 3);
        mag.noise_T = mag_noise_T;
        mag.mount = Pose::from_rpy(Vector3::Zero(), py_args::vector<3>(mag_mount_rpy_rad, "mag_mount_rpy_rad"));
        MagnetometerCalibrationOptions o;
        o.field_T = field_T;
        o.declination_rad = declination_rad;
        o.inclination_rad = inclination_rad;
        o.prior_inclination_rad = prior_inclination_rad;
        o.rotation = rotation;
        o.loss = loss;
        o.loss_scale = loss_scale;
        o.min_samples = min_samples;
        MagnetometerCalibrationResult r;
        {
          py::gil_scoped_release release;
          r = calibrate_magnetometer(att, mag, o);
        }
        py::dict d;
        d["parameters"] = parameter_list(r.parameters);
        d["correlation"] = r.correlation;
        d["hard_iron_T"] = Vector3(r.hard_iron_T);
        d["soft_iron"] = Matrix3(r.soft_iron);
        d["correction"] = Matrix3(r.correction);
        d["mount_rpy_rad"] = Vector3(euler_from_quaternion(r.mount_orientation));
        d["mount_error_rpy_rad"] = Vector3(r.mount_error_rpy_rad);
        d["inclination_rad"] = r.inclination_rad;
        d["time_s"] = r.time_s;
        d["raw_T"] = r.raw_T;
        d["calibrated_T"] = r.calibrated_T;
        d["heading_before_rad"] = r.heading_before_rad;
        d["heading_after_rad"] = r.heading_after_rad;
        d["heading_reference_rad"] = r.heading_reference_rad;
        d["radius_rms_before_T"] = r.radius_rms_before_T;
        d["radius_rms_after_T"] = r.radius_rms_after_T;
        d["variance_factor_ellipsoid"] = r.variance_factor_ellipsoid;
        d["variance_factor_rotation"] = r.variance_factor_rotation;
        d["converged"] = r.converged;
        d["message"] = r.message;
        return d;
      },
      py::arg("attitude_time_s"), py::arg("attitude_rpy_rad"), py::arg("attitude_noise_rad"),
      py::arg("heading_noise_rad"), py::arg("mag_time_s"), py::arg("mag_field_T"), py::arg("mag_noise_T"),
      py::arg("mag_mount_rpy_rad"), py::arg("field_T"), py::arg("declination_rad"), py::arg("inclination_rad"),
      py::arg("prior_inclination_rad") = MagnetometerCalibrationOptions{}.prior_inclination_rad,
      py::arg("rotation") = MagnetometerCalibrationOptions{}.rotation, py::arg("loss") = RobustLoss::huber,
      py::arg("loss_scale") = MagnetometerCalibrationOptions{}.loss_scale,
      py::arg("min_samples") = MagnetometerCalibrationOptions{}.min_samples,
      R"doc(
The magnetometer's calibration (mvp/calibration/sensor_calibration.hpp): the ellipsoid (hard iron h
and a positive-definite soft iron W, Ceres) and the mount rotation to the body through the attitude
source (declination given, inclination estimated). Use mvp_gnc.calibration.calibrate_sensors with
only=("mag",), which builds these arrays from sensor streams. Returns a dict: parameters (with σ),
correlation, hard_iron_T (3,), soft_iron (3, 3), correction (3, 3) = W⁻¹, mount_rpy_rad,
mount_error_rpy_rad, inclination_rad, per sample time_s, raw_T and calibrated_T (n, 3) T, the
tilt-compensated heading before / after and the attitude's (rad), the radius RMS before / after
(T), the stages' reduced χ², converged, message. Raises ValueError naming what is missing.
)doc");

  m.def("bernstein_to_monomial", &bernstein_to_monomial, py::arg("bernstein"),
        "Bernstein coefficients on [0, 1] -> monomial coefficients, low -> high.");
  m.attr("MIN_INCREMENT") = kMinIncrement;
}
