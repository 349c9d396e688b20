#pragma once
// The helm's states as a mission declares them (plain data; the helm, guidance/helm.hpp, checks them
// against the vehicle's control modes and the behaviors when it is built). Loaded from a mission's
// `states:` and `initial:` (config/mission_yaml.hpp).

#include <string>
#include <utility>
#include <vector>

#include "mvp/core/types.hpp"
#include "mvp/core/dof.hpp"

namespace mvp {

/// A behavior attached to a state.
struct HelmAttachment {
  std::string behavior;   ///< instance name
  int priority = 0;       ///< higher wins
  std::string on_done;    ///< state to enter when it reports done ("" = stay)
  std::string on_failed;  ///< state to enter when it reports failed ("" = stay)
};

struct HelmStateConfig {
  std::string name;
  std::string mode;                      ///< a control mode of the vehicle
  std::vector<std::string> transitions;  ///< states the operator may switch to from here
  std::vector<HelmAttachment> behaviors;
  double max_duration_s = kInf;          ///< after this long, go to timeout_state (inf = never)
  std::string timeout_state;             ///< required when max_duration_s is finite
  std::vector<std::pair<Dof, double>> hold;  ///< declared hold values of unowned mode DOFs
};

struct HelmConfig {
  std::vector<HelmStateConfig> states;
  std::string initial;  ///< initial state name
};

}  // namespace mvp
