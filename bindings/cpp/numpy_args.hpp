#pragma once
// numpy arguments with their shapes checked: a wrong shape raises ValueError in the one message form
// (`rpy = shape (2,): expected shape (3,)`), not pybind11's generic TypeError.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <limits>
#include <string>

#include "mvp/core/error.hpp"

namespace mvp::py_args {

namespace py = pybind11;

inline std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    s += std::to_string(a.shape(i));
    if (a.ndim() == 1 || i + 1 < a.ndim()) s += a.ndim() == 1 ? "," : ", ";
  }
  return s + ")";
}

inline std::string repr_short(const py::handle& obj) {
  std::string r;
  try {
    r = py::repr(obj).cast<std::string>();
  } catch (const py::error_already_set&) {
    r = "<unprintable " + std::string(Py_TYPE(obj.ptr())->tp_name) + ">";
  }
  return r.size() > 80 ? r.substr(0, 77) + "..." : r;
}

/// `obj` as a C-ordered float64 array, never null: anything numpy cannot convert to numbers (text,
/// bytes, dicts, complex numbers, objects) raises InputError (ValueError) naming the argument. None
/// too: numpy would turn it into NaN, and a NaN command is a missing one, not a number.
inline py::array_t<double, py::array::c_style | py::array::forcecast> as_array(
    const py::handle& obj, const std::string& name) {
  // Complex values would be cast with their imaginary part dropped (and a warning): refuse them.
  if (obj.is_none() || PyComplex_Check(obj.ptr()) || PyBytes_Check(obj.ptr()) || PyUnicode_Check(obj.ptr())) {
    throw InputError(name, repr_short(obj), "expected an array of real numbers");
  }
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    if (py::isinstance<py::array>(obj) &&
        py::array::ensure(obj).dtype().kind() == 'c') {
      throw InputError(name, repr_short(obj), "expected an array of real numbers");
    }
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a) {
    PyErr_Clear();  // ensure() leaves numpy's own conversion error set
    throw InputError(name, repr_short(obj), "expected an array of real numbers");
  }
  return a;
}

/// A Python number as a double (bool, int, float, numpy scalars); anything else raises InputError
/// (ValueError) naming the argument, never pybind11's untyped cast error.
inline double number(const py::handle& obj, const std::string& name) {
  if (!PyComplex_Check(obj.ptr()) && (PyFloat_Check(obj.ptr()) || PyLong_Check(obj.ptr()) ||
                                      PyNumber_Check(obj.ptr()))) {
    const double x = PyFloat_AsDouble(obj.ptr());
    if (!(x == -1.0 && PyErr_Occurred())) return x;
    PyErr_Clear();
  }
  throw InputError(name, repr_short(obj), "expected a real number");
}

/// A Python integer (not a float) within int range, else InputError naming the argument.
inline int integer(const py::handle& obj, const std::string& name) {
  if (PyLong_Check(obj.ptr()) || PyIndex_Check(obj.ptr())) {
    int overflow = 0;
    py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(obj.ptr()));
    if (index) {
      const long v = PyLong_AsLongAndOverflow(index.ptr(), &overflow);
      if (!overflow && !(v == -1 && PyErr_Occurred()) && v >= std::numeric_limits<int>::min() &&
          v <= std::numeric_limits<int>::max())
        return static_cast<int>(v);
    }
    PyErr_Clear();
  }
  throw InputError(name, repr_short(obj), "expected an integer");
}

/// A fixed-size vector from any 1-D array-like of length N.
template <int N>
Eigen::Matrix<double, N, 1> vector(const py::handle& obj, const std::string& name) {
  auto a = as_array(obj, name);
  if (!a || a.ndim() != 1 || a.shape(0) != N) {
    throw InputError(name, a ? "shape " + shape_text(a) : repr_short(obj),
                     "expected shape (" + std::to_string(N) + ",)");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = a.at(i);
  return v;
}

/// A fixed-size matrix from a 2-D array-like of shape (R, C).
template <int R, int C>
Eigen::Matrix<double, R, C> matrix(const py::handle& obj, const std::string& name) {
  auto a = as_array(obj, name);
  if (!a || a.ndim() != 2 || a.shape(0) != R || a.shape(1) != C) {
    throw InputError(name, a ? "shape " + shape_text(a) : repr_short(obj),
                     "expected shape (" + std::to_string(R) + ", " + std::to_string(C) + ")");
  }
  Eigen::Matrix<double, R, C> m;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) m(r, c) = a.at(r, c);
  return m;
}

/// A 1-D vector of any length (or of length `n` when n >= 0).
inline Eigen::VectorXd dynamic_vector(const py::handle& obj, const std::string& name, long n = -1) {
  auto a = as_array(obj, name);
  if (!a || a.ndim() != 1 || (n >= 0 && a.shape(0) != n)) {
    throw InputError(name, a ? "shape " + shape_text(a) : repr_short(obj),
                     n >= 0 ? "expected shape (" + std::to_string(n) + ",)"
                            : std::string("expected a 1-D array"));
  }
  Eigen::VectorXd v(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) v[i] = a.at(i);
  return v;
}

/// f applied to a float (returns a float) or elementwise to an array (returns an array of its shape).
template <typename F>
py::object map_scalar_or_array(const py::object& obj, const std::string& name, F&& f) {
  if (py::isinstance<py::float_>(obj) || py::isinstance<py::int_>(obj)) {
    const double x = PyFloat_AsDouble(obj.ptr());  // an int beyond double raises OverflowError
    if (x == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      throw InputError(name, repr_short(obj), "expected a number within double range");
    }
    return py::float_(f(x));
  }
  auto in = as_array(obj, name);
  py::array_t<double> out(std::vector<py::ssize_t>(in.shape(), in.shape() + in.ndim()));
  const double* src = in.data();
  double* dst = out.mutable_data();
  for (py::ssize_t i = 0; i < in.size(); ++i) dst[i] = f(src[i]);
  if (in.ndim() == 0) return py::float_(dst[0]);
  return std::move(out);
}

}  // namespace mvp::py_args
