#include "mvp/core/dof.hpp"

#include "mvp/core/error.hpp"

namespace mvp {
namespace {

constexpr std::array<const char*, kNumDofs> kNames = {"x", "y",     "z", "roll", "pitch", "yaw",
                                                      "u", "v",     "w", "p",    "q",     "r"};

}  // namespace

const char* to_string(Dof dof) noexcept {
  const int i = index(dof);
  return (i >= 0 && i < kNumDofs) ? kNames[static_cast<std::size_t>(i)] : "?";
}

std::optional<Dof> parse_dof(std::string_view name) noexcept {
  for (Dof dof : kAllDofs) {
    if (name == to_string(dof)) return dof;
  }
  if (name == "surge") return Dof::u;
  if (name == "sway") return Dof::v;
  if (name == "heave") return Dof::w;
  if (name == "depth") return Dof::z;
  if (name == "heading") return Dof::yaw;
  return std::nullopt;
}

Dof dof_from_string(std::string_view name, const std::string& path) {
  if (auto dof = parse_dof(name)) return *dof;
  throw InputError(path, std::string(name),
                   "expected a DOF: x y z roll pitch yaw u v w p q r (or surge sway heave depth "
                   "heading)");
}

std::vector<Dof> DofSet::to_vector() const {
  std::vector<Dof> out;
  for (Dof dof : kAllDofs) {
    if (contains(dof)) out.push_back(dof);
  }
  return out;
}

std::string DofSet::to_string() const {
  std::string text = "{";
  for (Dof dof : to_vector()) {
    if (text.size() > 1) text += ", ";
    text += mvp::to_string(dof);
  }
  return text + "}";
}

}  // namespace mvp
