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
#include "numpy_args.hpp"

namespace py = pybind11;
using namespace mvp;

namespace {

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
  if (a.dtype().is(py::dtype::of<std::uint8_t>()) && rgb) depth = CV_8U;
  else if (a.dtype().is(py::dtype::of<std::uint16_t>()) && rgb) depth = CV_16U;
  else if (a.dtype().is(py::dtype::of<float>())) depth = CV_32F;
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

}  // namespace

void bind_imaging(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "imaging", "Underwater colour correction on OpenCV (use mvp_gnc.analysis).");

  py::class_<ColourCorrectionSettings>(m, "ColourCorrectionSettings", R"doc(
Settings of correct_colour() (Ancuti et al., IEEE TIP 27(1), 2018), with the paper's defaults where
it gives them (alpha = 1, delta = 0.1); gamma and sharpen_sigma_px are not given in the paper.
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
      .def_readwrite("sharpen_clip_percent", &ColourCorrectionSettings::sharpen_clip_percent,
                     "% of pixels saturated at each end by the stretch of the unsharp mask, [0, 50) "
                     "(0: min-max).")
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
The whole method: compensation, Gray-World, the two inputs, their weights and the multi-scale fusion.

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
        py::arg("image"), "Stage 2: each channel scaled by grey mean / channel mean, clipped; float32 out.");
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
        "Second input: (I + N{I - G_sigma * I}) / 2, N the per-channel stretch to [0, 1] between "
        "the clip_percent-th and (100 - clip_percent)-th percentiles.");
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
}
#endif  // MVP_HAVE_IMAGING
