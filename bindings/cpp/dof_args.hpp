#pragma once
// DOF sets from Python: a control mode's name (looked up in the vehicle), one DOF name, or a
// sequence of DOF names / mvp_gnc.Dof values (aliases accepted). Unknown names raise ValueError
// naming `path` (the Python parameter); a name that is neither a mode nor a DOF lists the modes.

#include <pybind11/pybind11.h>

#include <string>

#include "mvp/config/vehicle.hpp"
#include "mvp/core/dof.hpp"

namespace mvp::py_args {

namespace py = pybind11;

inline DofSet dofs(const py::object& obj, const Vehicle* vehicle, const std::string& path = "dofs") {
  DofSet set;
  if (py::isinstance<py::str>(obj)) {
    const std::string name = obj.cast<std::string>();
    if (vehicle != nullptr) {
      if (const ControlMode* mode = vehicle->find_mode(name)) return mode->dofs;
      if (!parse_dof(name)) {  // neither: name both kinds of valid value
        std::string modes;
        for (const ControlMode& m : vehicle->control_modes) modes += (modes.empty() ? "" : ", ") + m.name;
        throw InputError(path, name,
                         "expected a control mode of the vehicle (" + modes +
                             ") or DOF names: x y z roll pitch yaw u v w p q r (or surge sway "
                             "heave depth heading)");
      }
    }
    set.insert(dof_from_string(name, path));
    return set;
  }
  for (const py::handle& item : obj) {
    if (py::isinstance<Dof>(item)) {
      set.insert(item.cast<Dof>());
    } else {
      set.insert(dof_from_string(py::str(item).cast<std::string>(), path));
    }
  }
  return set;
}

}  // namespace mvp::py_args
