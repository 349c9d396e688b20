#pragma once
// A settings struct bound from its field list (core/fields.hpp), so that its fields, docs and
// defaults are written once, in C++: each field a read-write attribute with its doc (a 3-vector
// read as a numpy copy and written from any sequence of 3 numbers, its shape checked); keyword
// construction from the fields (the others keep their C++ defaults; an unknown keyword or a value
// of the wrong type is an InputError, a ValueError, naming the field); __eq__ over the fields and a
// __repr__ listing them.

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <type_traits>

#include "mvp/core/error.hpp"
#include "mvp/core/fields.hpp"
#include "numpy_args.hpp"

namespace mvp::field_binding {

namespace py = pybind11;

/// The names of S's fields, comma separated (for messages).
template <class S>
std::string field_names() {
  std::string names;
  for_each_field<S>([&](const auto& f) { names += (names.empty() ? "" : ", ") + std::string(f.name); });
  return names;
}

/// `value` converted to a field's type, or an InputError naming the field.
template <class T>
T field_value(const py::handle& value, const char* name) {
  if constexpr (std::is_same_v<T, double>) {
    return py_args::number(value, name);
  } else if constexpr (std::is_same_v<T, Vector3>) {
    return py_args::vector<3>(value, name);
  } else {
    try {
      return value.template cast<T>();
    } catch (const py::cast_error&) {
      throw InputError(name, py_args::repr_short(value),
                       std::string("expected ") + py::type_id<T>() + " (" + py::str(py::type::of(value)).cast<std::string>() + " given)");
    }
  }
}

/// An S from keyword arguments named as its fields; the others keep their defaults.
template <class S>
S from_kwargs(const py::kwargs& kwargs, const char* type_name) {
  S s;
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    bool found = false;
    for_each_field<S>([&](const auto& f) {
      if (found || key != f.name) return;
      found = true;
      using T = typename std::decay_t<decltype(f)>::Type;
      s.*f.member = field_value<T>(item.second, f.name);
    });
    if (!found) {
      throw InputError(key, py_args::repr_short(item.second),
                       std::string("unknown keyword of ") + type_name + " (expected one of: " + field_names<S>() + ")");
    }
  }
  return s;
}

/// A field's value as __repr__ shows it.
template <class T>
std::string repr_value(const T& value) {
  if constexpr (std::is_same_v<T, double>) {
    return format_number(value);
  } else if constexpr (std::is_same_v<T, Vector3>) {
    return field_value_text(value);
  } else {
    return std::string(py::repr(py::cast(value)));
  }
}

/// The fields of S as attributes of `cls`, each with its doc.
template <class S, class... Options>
void def_fields(py::class_<S, Options...>& cls) {
  for_each_field<S>([&](const auto& f) {
    using T = typename std::decay_t<decltype(f)>::Type;
    const auto member = f.member;
    if constexpr (std::is_same_v<T, Vector3>) {
      const char* name = f.name;
      cls.def_property(
          f.name, [member](const S& s) { return Vector3(s.*member); },
          [member, name](S& s, const py::object& v) { s.*member = py_args::vector<3>(v, name); }, f.doc);
    } else {
      cls.def_readwrite(f.name, member, f.doc);
    }
  });
}

/// Binds S as a struct: keyword construction (`validate`, if given, checks the result), its
/// fields as attributes, __eq__ and __repr__.
template <class S, class... Options, class Validate = std::nullptr_t>
py::class_<S, Options...>& bind_fields(py::class_<S, Options...>& cls, Validate validate = nullptr) {
  const std::string type_name = py::str(cls.attr("__name__"));
  std::string defaults;
  const S d{};
  for_each_field<S>([&](const auto& f) {
    defaults += (defaults.empty() ? "" : ", ") + std::string(f.name) + "=" + repr_value(d.*f.member);
  });
  const std::string init_doc = "Keyword arguments named as the fields; the others keep their defaults (" +
                               defaults + ").";
  cls.def(py::init([type_name, validate](const py::kwargs& kwargs) {
            S s = from_kwargs<S>(kwargs, type_name.c_str());
            if constexpr (!std::is_same_v<Validate, std::nullptr_t>) validate(s);
            return s;
          }),
          init_doc.c_str());
  def_fields(cls);
  cls.def("__eq__", [](const S& a, const S& b) { return fields_equal(a, b); }, py::is_operator());
  cls.def("__repr__", [type_name](const S& s) {
    std::string text = type_name + "(";
    bool first = true;
    for_each_field<S>([&](const auto& f) {
      text += (first ? "" : ", ") + std::string(f.name) + "=" + repr_value(s.*f.member);
      first = false;
    });
    return text + ")";
  });
  return cls;
}

}  // namespace mvp::field_binding
