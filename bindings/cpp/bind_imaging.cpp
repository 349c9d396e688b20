// mvp_gnc._core.imaging: underwater colour correction on OpenCV (mvp/imaging/*.hpp), numpy in and
// out. Images are (height, width, 3) RGB arrays of uint8, uint16 or float32 (in [0, 1]); weight maps
// are (height, width) float32.
// Compiled only with the imaging component: its header needs OpenCV, which the vehicle build lacks.
#ifdef MVP_HAVE_IMAGING
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <string>
#include <vector>

#include "mvp/core/error.hpp"
#include "mvp/imaging/colour_correction.hpp"
#ifdef MVP_HAVE_MOSAIC
#include "mvp/imaging/mosaic.hpp"
#endif
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

// The array's elements are T in this machine's byte order (numpy's equivalence test). An identity
// test on the dtype object would refuse an equal dtype that is another object, as after pickle.
template <typename T>
bool has_dtype(const py::array& a) {
  return py::isinstance<py::array_t<T>>(a);
}

// A view of a numpy array as a cv::Mat (no copy); `holder` keeps the C-ordered buffer alive.
cv::Mat mat_of(const py::handle& obj, const std::string& name, bool rgb, py::array& holder) {
  if (!py::isinstance<py::array>(obj))
    throw InputError(name, py_args::repr_short(obj), "expected a numpy array");
  py::array a = py::reinterpret_borrow<py::array>(obj);
  const bool shape_ok = rgb ? (a.ndim() == 3 && a.shape(2) == 3) : a.ndim() == 2;
  if (!shape_ok || a.size() == 0)
    throw InputError(name, "shape " + py_args::shape_text(a),
                     rgb ? "expected (height, width, 3) RGB with height, width >= 1"
                         : "expected (height, width) with height, width >= 1");
  int depth = -1;
  if (has_dtype<std::uint8_t>(a) && rgb) depth = CV_8U;
  else if (has_dtype<std::uint16_t>(a) && rgb) depth = CV_16U;
  else if (has_dtype<float>(a)) depth = CV_32F;
  if (depth < 0)
    throw InputError(name, "dtype " + py::str(a.dtype()).cast<std::string>(),
                     rgb ? "expected uint8, uint16 or float32" : "expected float32");
  holder = py::array::ensure(a, py::array::c_style);
  if (a.shape(0) > (1 << 20) || a.shape(1) > (1 << 20))
    throw InputError(name, "shape " + py_args::shape_text(a), "expected sides of at most 2^20 px");
  return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)),
                 CV_MAKETYPE(depth, rgb ? 3 : 1), holder.mutable_data());
}

py::array array_of(const cv::Mat& m) {
  py::dtype dt = m.depth() == CV_8U    ? py::dtype::of<std::uint8_t>()
                 : m.depth() == CV_16U ? py::dtype::of<std::uint16_t>()
                                       : py::dtype::of<float>();
  std::vector<py::ssize_t> shape{m.rows, m.cols};
  if (m.channels() > 1) shape.push_back(m.channels());
  py::array out(dt, shape);
  const size_t row_bytes = m.cols * m.elemSize();
  auto* dst = static_cast<unsigned char*>(out.mutable_data());
  for (int y = 0; y < m.rows; ++y) std::memcpy(dst + y * row_bytes, m.ptr(y), row_bytes);
  return out;
}

// An RGB image argument as float32 in [0, 1] (the stage functions' working form).
cv::Mat unit_of(const py::handle& obj, const std::string& name) {
  py::array holder;
  const cv::Mat m = mat_of(obj, name, true, holder);
  return to_unit_float(m);  // copies
}

std::vector<cv::Mat> unit_list(const std::vector<py::object>& objs, const std::string& name) {
  std::vector<cv::Mat> out;
  for (size_t k = 0; k < objs.size(); ++k) out.push_back(unit_of(objs[k], name + "[" + std::to_string(k) + "]"));
  return out;
}

std::vector<cv::Mat> map_list(const std::vector<py::object>& objs, const std::string& name) {
  std::vector<cv::Mat> out;
  for (size_t k = 0; k < objs.size(); ++k) {
    py::array holder;
    out.push_back(mat_of(objs[k], name + "[" + std::to_string(k) + "]", false, holder).clone());
  }
  return out;
}

py::list arrays_of(const std::vector<cv::Mat>& mats) {
  py::list out;
  for (const cv::Mat& m : mats) out.append(array_of(m));
  return out;
}

// A pyramid level list: float32 (h, w, 3) or (h, w) arrays.
std::vector<cv::Mat> level_list(const std::vector<py::object>& objs, const std::string& name) {
  std::vector<cv::Mat> out;
  for (size_t k = 0; k < objs.size(); ++k) {
    py::array holder;
    const std::string item = name + "[" + std::to_string(k) + "]";
    if (!py::isinstance<py::array>(objs[k]))
      throw InputError(item, py_args::repr_short(objs[k]), "expected a numpy array");
    const bool rgb = py::reinterpret_borrow<py::array>(objs[k]).ndim() == 3;
    cv::Mat m = mat_of(objs[k], item, rgb, holder);
    if (m.depth() != CV_32F) throw InputError(item + ".dtype", "not float32", "expected float32");
    out.push_back(m.clone());
  }
  return out;
}

#ifdef MVP_HAVE_MOSAIC
// A frame argument: (height, width) or (height, width, 3) uint8, copied.
cv::Mat frame_of(const py::handle& obj, const std::string& name) {
  if (!py::isinstance<py::array>(obj))
    throw InputError(name, py_args::repr_short(obj), "expected a numpy array");
  py::array a = py::reinterpret_borrow<py::array>(obj);
  if (!(a.ndim() == 2 || (a.ndim() == 3 && a.shape(2) == 3)) || a.size() == 0)
    throw InputError(name, "shape " + py_args::shape_text(a),
                     "expected (height, width) grey or (height, width, 3) RGB");
  if (!has_dtype<std::uint8_t>(a))
    throw InputError(name, "dtype " + py::str(a.dtype()).cast<std::string>(), "expected uint8");
  if (a.shape(0) > (1 << 16) || a.shape(1) > (1 << 16))
    throw InputError(name, "shape " + py_args::shape_text(a), "expected sides of at most 65536 px");
  py::array c = py::array::ensure(a, py::array::c_style);
  return cv::Mat(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)),
                 a.ndim() == 3 ? CV_8UC3 : CV_8UC1, c.mutable_data()).clone();
}

std::vector<cv::Mat> frames_of(const py::handle& obj) {
  if (py::isinstance<py::array>(obj) || py::isinstance<py::str>(obj) || !py::isinstance<py::sequence>(obj))
    throw InputError("frames", py_args::repr_short(obj), "expected a list of uint8 arrays");
  std::vector<cv::Mat> out;
  const auto seq = py::reinterpret_borrow<py::sequence>(obj);
  for (std::size_t k = 0; k < seq.size(); ++k) out.push_back(frame_of(seq[k], "frames[" + std::to_string(k) + "]"));
  return out;
}

// (n, 3, 3) float64 transforms, or None for none.
std::vector<cv::Matx33d> transforms_of(const py::handle& obj, const std::string& name, long n) {
  std::vector<cv::Matx33d> out;
  if (obj.is_none()) return out;
  const auto a = py_args::as_array(obj, name);
  if (a.ndim() != 3 || a.shape(0) != n || a.shape(1) != 3 || a.shape(2) != 3)
    throw InputError(name, "shape " + py_args::shape_text(a),
                     "expected (" + std::to_string(n) + ", 3, 3): one transform per frame");
  for (long k = 0; k < n; ++k) {
    cv::Matx33d m;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m(r, c) = a.at(k, r, c);
    out.push_back(m);
  }
  return out;
}

py::array matrix_array(const cv::Matx33d& m) {
  py::array_t<double> out({3, 3});
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.mutable_at(r, c) = m(r, c);
  return out;
}

py::array points_array(const std::vector<cv::Point2d>& pts) {
  py::array_t<double> out({static_cast<py::ssize_t>(pts.size()), static_cast<py::ssize_t>(2)});
  for (std::size_t k = 0; k < pts.size(); ++k) {
    out.mutable_at(k, 0) = pts[k].x;
    out.mutable_at(k, 1) = pts[k].y;
  }
  return out;
}

py::dict pair_dict(const PairMatch& pm) {
  py::dict d;
  d["i"] = pm.i;
  d["j"] = pm.j;
  d["h_ij"] = matrix_array(pm.h_ij);
  d["points_i"] = points_array(pm.points_i);
  d["points_j"] = points_array(pm.points_j);
  d["inliers"] = static_cast<int>(pm.points_i.size());
  d["candidates"] = pm.candidates;
  d["rms_px"] = pm.rms_px;
  d["constrained"] = pm.constrained;
  return d;
}

void bind_mosaic(py::module_& m) {
  py::enum_<PairModel>(m, "PairModel", "Transform fitted by RANSAC to each pair's matches.")
      .value("similarity", PairModel::similarity)
      .value("homography", PairModel::homography);
  py::class_<MosaicSettings>(m, "MosaicSettings", R"doc(
Settings of build_mosaic() (mvp/imaging/mosaic.hpp states the method). Pixel quantities are frame
pixels; prior_sigma_px is in mosaic-plane pixels.
)doc")
      .def(py::init<>())
      .def_readwrite("max_features", &MosaicSettings::max_features, "ORB keypoints per frame, >= 10.")
      .def_readwrite("match_ratio", &MosaicSettings::match_ratio, "Lowe's ratio test threshold, (0, 1].")
      .def_readwrite("ransac_threshold_px", &MosaicSettings::ransac_threshold_px,
                     "RANSAC inlier distance, px, > 0.")
      .def_readwrite("min_inliers", &MosaicSettings::min_inliers, "Inliers for a pair to count, >= 4.")
      .def_readwrite("inlier_fraction", &MosaicSettings::inlier_fraction,
                     "Share of a pair's candidate matches that must be RANSAC inliers, [0, 1).")
      .def_readwrite("pair_model", &MosaicSettings::pair_model, "PairModel.similarity or .homography.")
      .def_readwrite("prior_radius_px", &MosaicSettings::prior_radius_px,
                     "Search radius around the navigation prior's prediction, px, > 0.")
      .def_readwrite("prior_sigma_px", &MosaicSettings::prior_sigma_px,
                     "1-sigma of the navigation prior's position, mosaic px, > 0.")
      .def_readwrite("prior_heading_sigma_rad", &MosaicSettings::prior_heading_sigma_rad,
                     "1-sigma of the navigation prior's heading (rotation on the plane), rad, > 0.")
      .def_readwrite("prior_scale_sigma", &MosaicSettings::prior_scale_sigma,
                     "1-sigma of the navigation prior's scale (altitude), relative, > 0.")
      .def_readwrite("min_overlap", &MosaicSettings::min_overlap,
                     "Footprint overlap (fraction of the smaller) of a candidate pair, (0, 1].")
      .def_readwrite("huber_px", &MosaicSettings::huber_px, "Huber loss scale of the adjustment, px, > 0.")
      .def_readwrite("max_pair_points", &MosaicSettings::max_pair_points,
                     "Inliers per pair kept for the adjustment, >= 4.")
      .def_readwrite("max_iterations", &MosaicSettings::max_iterations, "Levenberg-Marquardt iterations, >= 1.")
      .def_readwrite("canvas_scale", &MosaicSettings::canvas_scale,
                     "Output px per mosaic-plane px, (0, 4].")
      .def_readwrite("blend_bands", &MosaicSettings::blend_bands, "Multi-band blending bands, 0 (feather) ... 10.")
      .def_readwrite("exposure_compensation", &MosaicSettings::exposure_compensation,
                     "Block gain compensation before blending.")
      .def_readwrite("find_seams", &MosaicSettings::find_seams, "Dynamic-programming seams before blending.")
      .def("validate", &MosaicSettings::validate, "Raises ValueError naming the first bad field.");

  m.def(
      "register_pair",
      [](const py::object& frame_i, const py::object& frame_j, const MosaicSettings& s,
         const py::object& prior_ij) -> py::object {
        s.validate();
        const cv::Mat a = frame_of(frame_i, "frame_i"), b = frame_of(frame_j, "frame_j");
        check_frames({a, b});
        std::vector<cv::Matx33d> prior;
        if (!prior_ij.is_none()) {
          const auto p = py_args::as_array(prior_ij, "prior_ij");
          if (p.ndim() != 2 || p.shape(0) != 3 || p.shape(1) != 3)
            throw InputError("prior_ij", "shape " + py_args::shape_text(p), "expected (3, 3)");
          cv::Matx33d h;
          for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) h(r, c) = p.at(r, c);
          prior.push_back(h);
        }
        PairMatch pm;
        pm.j = 1;
        bool ok = false;
        {
          py::gil_scoped_release release;
          ok = match_pair(detect_features(a, s), detect_features(b, s), a.size(), s,
                          prior.empty() ? nullptr : &prior[0], pm);
        }
        if (!ok) return py::none();
        return pair_dict(pm);
      },
      py::arg("frame_i"), py::arg("frame_j"), py::arg("settings") = MosaicSettings(),
      py::arg("prior_ij") = py::none(), R"doc(
ORB features of both frames, matched (within settings.prior_radius_px of prior_ij's prediction when
given) and verified by RANSAC. frame_i, frame_j: (height, width) or (height, width, 3) uint8 of one
size. prior_ij: (3, 3) frame-j pixel -> frame-i pixel, or None. Returns None when the pair does not
verify, else a dict: h_ij (3, 3, frame j -> frame i), points_i, points_j ((n, 2) inliers, px),
inliers, candidates, rms_px, constrained.
)doc");

  m.def(
      "build_mosaic",
      [](const py::object& frames_obj, const py::object& priors_obj, const MosaicSettings& s,
         const py::object& progress, bool compose) {
        s.validate();
        const std::vector<cv::Mat> frames = frames_of(frames_obj);
        const auto priors = transforms_of(priors_obj, "priors", static_cast<long>(frames.size()));
        MosaicProgress cb;
        if (!progress.is_none()) {
          cb = [&progress](const std::string& stage, int done, int total) {
            py::gil_scoped_acquire acquire;
            progress(stage, done, total);
          };
        }
        MosaicResult r;
        {
          py::gil_scoped_release release;
          r = build_mosaic(frames, priors, s, cb, compose);
        }
        py::dict d;
        const auto n = static_cast<py::ssize_t>(frames.size());
        py::array_t<double> transforms({n, py::ssize_t(3), py::ssize_t(3)});
        py::array_t<bool> placed(n);
        for (py::ssize_t k = 0; k < n; ++k) {
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) transforms.mutable_at(k, a, b) = r.adjustment.transforms[k](a, b);
          placed.mutable_at(k) = r.adjustment.placed[k];
        }
        d["transforms"] = transforms;
        d["placed"] = placed;
        py::list pairs;
        for (const auto& pm : r.pairs) pairs.append(pair_dict(pm));
        d["pairs"] = pairs;
        d["attempted_pairs"] = r.attempted_pairs;
        d["mean_error_px"] = r.adjustment.mean_error_px;
        d["rms_error_px"] = r.adjustment.rms_error_px;
        d["initial_rms_px"] = r.adjustment.initial_rms_px;
        d["residual_pairs"] = r.adjustment.residual_pairs;
        d["iterations"] = r.adjustment.iterations;
        if (compose) {
          d["image"] = array_of(r.composite.image);
          d["mask"] = array_of(r.composite.mask);
          py::array_t<double> origin(2);
          origin.mutable_at(0) = r.composite.origin.x;
          origin.mutable_at(1) = r.composite.origin.y;
          d["origin"] = origin;
          d["scale"] = r.composite.scale;
        }
        return d;
      },
      py::arg("frames"), py::arg("priors") = py::none(), py::arg("settings") = MosaicSettings(),
      py::arg("progress") = py::none(), py::arg("compose") = true, R"doc(
Registers, adjusts and (compose=True) blends frames into one mosaic.

frames: list of (height, width) or (height, width, 3) uint8 arrays, all of one shape (at least 2).
priors: None, or (n, 3, 3) float64: frame pixel -> mosaic-plane pixel, from the navigation.
progress: None or a callable (stage, done, total). Returns a dict: transforms (n, 3, 3) frame pixel
-> mosaic-plane pixel, placed (n,) bool, pairs (list of register_pair dicts), attempted_pairs,
mean_error_px / rms_error_px (inlier distances after adjustment), initial_rms_px, residual_pairs,
iterations, and with compose: image (H, W, 3) uint8, mask (H, W) uint8, origin (2,) mosaic-plane
coordinates of the image's top-left corner, scale (output px per mosaic px).
)doc");
}
#endif  // MVP_HAVE_MOSAIC

}  // namespace

void bind_imaging(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "imaging", "Underwater colour correction on OpenCV (use mvp_gnc.analysis).");

  py::class_<ColourCorrectionSettings>(m, "ColourCorrectionSettings", R"doc(
Settings of correct_colour() (Ancuti et al., IEEE TIP 27(1), 2018), with the paper's defaults where
it gives them (alpha = 1, delta = 0.1); gamma, sharpen_sigma_px, the clip percentages and the range
normalisation (stretch_range) are not in the paper.
)doc")
      .def(py::init<>())
      .def_readwrite("red_alpha", &ColourCorrectionSettings::red_alpha,
                     "alpha of the red compensation from green (paper Eq. 4: 1), >= 0.")
      .def_readwrite("compensate_blue", &ColourCorrectionSettings::compensate_blue,
                     "Also compensate blue from green (turbid water).")
      .def_readwrite("blue_alpha", &ColourCorrectionSettings::blue_alpha,
                     "alpha of the blue compensation, >= 0.")
      .def_readwrite("gamma", &ColourCorrectionSettings::gamma,
                     "Exponent of the first fusion input I**gamma, > 0.")
      .def_readwrite("sharpen_sigma_px", &ColourCorrectionSettings::sharpen_sigma_px,
                     "Standard deviation of the unsharp-masking Gaussian, px, > 0.")
      .def_readwrite("stretch_range", &ColourCorrectionSettings::stretch_range,
                     "Normalise the balanced image's range with N{} before the two inputs (not in "
                     "the paper; without it the results keep the water's veil, grey and flat).")
      .def_readwrite("range_clip_percent", &ColourCorrectionSettings::range_clip_percent,
                     "% of the channel values saturated at each end by the range normalisation, "
                     "[0, 50) (0: min-max).")
      .def_readwrite("sharpen_clip_percent", &ColourCorrectionSettings::sharpen_clip_percent,
                     "% of the channel values saturated at each end by the stretch of the unsharp "
                     "mask, [0, 50) (0: min-max).")
      .def_readwrite("delta", &ColourCorrectionSettings::delta,
                     "delta of the weight normalisation (paper: 0.1), > 0.")
      .def_readwrite("levels", &ColourCorrectionSettings::levels,
                     "Laplacian-pyramid levels, >= 1; 0: pyramid_levels(rows, cols).")
      .def("validate", &ColourCorrectionSettings::validate,
           "Raises ValueError naming the first bad field.")
      .def("__repr__", [](const ColourCorrectionSettings& s) {
        return "ColourCorrectionSettings(red_alpha=" + format_number(s.red_alpha) +
               ", compensate_blue=" + (s.compensate_blue ? "True" : "False") +
               ", blue_alpha=" + format_number(s.blue_alpha) + ", gamma=" + format_number(s.gamma) +
               ", sharpen_sigma_px=" + format_number(s.sharpen_sigma_px) +
               ", stretch_range=" + (s.stretch_range ? "True" : "False") +
               ", range_clip_percent=" + format_number(s.range_clip_percent) +
               ", sharpen_clip_percent=" + format_number(s.sharpen_clip_percent) +
               ", delta=" + format_number(s.delta) + ", levels=" + std::to_string(s.levels) + ")";
      });

  m.def(
      "correct_colour",
      [](const py::object& image, const ColourCorrectionSettings& settings) {
        py::array holder;
        const cv::Mat in = mat_of(image, "image", true, holder);
        cv::Mat out;
        {
          py::gil_scoped_release release;
          out = correct_colour(in, settings);
        }
        return array_of(out);
      },
      py::arg("image"), py::arg("settings") = ColourCorrectionSettings(), R"doc(
The whole method: compensation, Gray-World, the range normalisation, the two inputs, their weights
and the multi-scale fusion.

image: (height, width, 3) RGB, uint8, uint16 or float32 in [0, 1]. Returns an array of the same
shape and dtype. Releases the GIL (threads may correct several images at once).
)doc");

  m.def("compensate_channels",
        [](const py::object& image, const ColourCorrectionSettings& s) {
          return array_of(compensate_channels(unit_of(image, "image"), s));
        },
        py::arg("image"), py::arg("settings") = ColourCorrectionSettings(),
        "Stage 1: I_rc = I_r + alpha (mean_g - mean_r)(1 - I_r) I_g (and blue if asked); float32 out.");
  m.def("gray_world", [](const py::object& image) { return array_of(gray_world(unit_of(image, "image"))); },
        py::arg("image"), "Stage 2: Gray-World in linear light: each channel's sRGB-decoded values scaled by grey mean / "
        "channel mean, clipped, encoded again; float32 out.");
  m.def("white_balance",
        [](const py::object& image, const ColourCorrectionSettings& s) {
          return array_of(white_balance(unit_of(image, "image"), s));
        },
        py::arg("image"), py::arg("settings") = ColourCorrectionSettings(), "Stages 1 and 2; float32 out.");
  m.def("gamma_input",
        [](const py::object& image, double gamma) {
          return array_of(gamma_input(unit_of(image, "image"), gamma));
        },
        py::arg("image"), py::arg("gamma") = ColourCorrectionSettings().gamma, "First input: I**gamma.");
  m.def("sharpened_input",
        [](const py::object& image, double sigma_px, double clip_percent) {
          return array_of(sharpened_input(unit_of(image, "image"), sigma_px, clip_percent));
        },
        py::arg("image"), py::arg("sigma_px") = ColourCorrectionSettings().sharpen_sigma_px,
        py::arg("clip_percent") = ColourCorrectionSettings().sharpen_clip_percent,
        "Second input: (I + N{I - G_sigma * I}) / 2, N the stretch to [0, 1] of all channels at "
        "once (normalize_range).");
  m.def("normalize_range",
        [](const py::object& image, double clip_percent, double max_gain) {
          return array_of(normalize_range(unit_of(image, "image"), clip_percent, max_gain));
        },
        py::arg("image"), py::arg("clip_percent") = ColourCorrectionSettings().range_clip_percent,
        py::arg("max_gain") = kMaxStretchGain,
        "N{}: one shift and scale for all channels taking the clip_percent-th percentile of all "
        "values to 0 and the (100 - clip_percent)-th to 1, gain at most max_gain (the room left "
        "shared as it was; a constant image unchanged), clipped; float32 out.");
  m.def("weight_maps",
        [](const py::object& image) { return arrays_of(weight_maps(unit_of(image, "image"))); },
        py::arg("image"),
        "[laplacian, saliency, saturation] weight maps of one input, (height, width) float32 each.");
  m.def("fusion_weight",
        [](const py::object& image) { return array_of(fusion_weight(unit_of(image, "image"))); },
        py::arg("image"), "W_L + W_S + W_Sat of one input, (height, width) float32.");
  m.def("normalized_weights",
        [](const std::vector<py::object>& weights, double delta) {
          return arrays_of(normalized_weights(map_list(weights, "weights"), delta));
        },
        py::arg("weights"), py::arg("delta") = ColourCorrectionSettings().delta,
        "(W_k + delta) / (sum_j W_j + K delta) for each (height, width) float32 map.");
  m.def("pyramid_levels", &pyramid_levels, py::arg("rows"), py::arg("cols"),
        "Default pyramid depth: 1 + floor(log2(min(rows, cols) / 8)), at least 1.");
  m.def("gaussian_pyramid",
        [](const py::object& image, int levels) {
          return arrays_of(gaussian_pyramid(unit_of(image, "image"), levels));
        },
        py::arg("image"), py::arg("levels"), "Gaussian pyramid (float32 RGB levels, finest first).");
  m.def("laplacian_pyramid",
        [](const py::object& image, int levels) {
          return arrays_of(laplacian_pyramid(unit_of(image, "image"), levels));
        },
        py::arg("image"), py::arg("levels"),
        "Laplacian pyramid (float32 levels, finest first; the last is the coarsest Gaussian level).");
  m.def("collapse_pyramid",
        [](const std::vector<py::object>& pyramid) {
          return array_of(collapse_pyramid(level_list(pyramid, "pyramid")));
        },
        py::arg("pyramid"), "Inverse of laplacian_pyramid.");
  m.def("fuse",
        [](const std::vector<py::object>& inputs, const std::vector<py::object>& weights, int levels) {
          return array_of(fuse(unit_list(inputs, "inputs"), map_list(weights, "weights"), levels));
        },
        py::arg("inputs"), py::arg("weights"), py::arg("levels"),
        "Multi-scale fusion: sum over levels and inputs of G_l{weight} * L_l{input}, clipped to [0, 1].");
  m.def(
      "clahe_lightness",
      [](const py::object& image, double clip_limit, int tiles) {
        py::array holder;
        return array_of(clahe_lightness(mat_of(image, "image", true, holder), clip_limit, tiles));
      },
      py::arg("image"), py::arg("clip_limit") = 2.0, py::arg("tiles") = 8,
      "Baseline: OpenCV's CLAHE on the L* of an 8-bit RGB image (tiles x tiles tiles).");
  m.def(
      "read_image",
      [](const std::string& path) {
        cv::Mat img;
        {
          py::gil_scoped_release release;
          img = read_image(path);
        }
        return array_of(img);
      },
      py::arg("path"),
      "(height, width, 3) RGB uint8 or uint16 (as stored), turned upright by its EXIF orientation.");
  m.def(
      "write_image",
      [](const std::string& path, const py::object& image) {
        py::array holder;
        const cv::Mat img = mat_of(image, "image", true, holder);
        py::gil_scoped_release release;
        write_image(path, img);
      },
      py::arg("path"), py::arg("image"), "Writes a (height, width, 3) RGB uint8 or uint16 image.");
#ifdef MVP_HAVE_MOSAIC
  bind_mosaic(m);
#endif
}
#endif  // MVP_HAVE_IMAGING
