#pragma once
// DOF sets from Python: a control mode's name (looked up in the vehicle), one DOF name, or a
// sequence of DOF names / mvp_gnc.Dof values (aliases accepted). Unknown names raise ValueError.

#include <pybind11/pybind11.h>

#include <string>

#include "mvp/config/vehicle.hpp"
#include "mvp/core/dof.hpp"

namespace mvp::py_args {

namespace py = pybind11;

inline DofSet dofs(const py::object& obj, const Vehicle* vehicle) {
  DofSet set;
  if (py::isinstance<py::str>(obj)) {
    const std::string name = obj.cast<std::string>();
    if (vehicle != nullptr) {
      if (const ControlMode* mode = vehicle->find_mode(name)) return mode->dofs;
    }
    set.insert(dof_from_string(name, "dofs"));
    return set;
  }
  for (const py::handle& item : obj) {
    if (py::isinstance<Dof>(item)) {
      set.insert(item.cast<Dof>());
    } else {
      set.insert(dof_from_string(py::str(item).cast<std::string>(), "dofs"));
    }
  }
  return set;
}

}  // namespace mvp::py_args
