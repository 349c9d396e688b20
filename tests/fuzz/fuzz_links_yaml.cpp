// libFuzzer target: any bytes as a links.yaml for the articulated AUV. Only ConfigError may come
// out; what loads must map every thruster once and use no channel twice.
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>

#include "mvp/config/links.hpp"
#include "mvp/config/vehicle_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const mvp::Vehicle vehicle = mvp::load_vehicle(MVP_ROOT_DIR "/examples/articulated_auv/vehicle.yaml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mvp::LinksConfig c = mvp::load_links_from_string(text, vehicle, "fuzz.yaml");
    std::set<int> channels;
    for (const auto& t : c.motor.thrusters)
      if (!channels.insert(t.channel).second || t.thruster_index < 0) __builtin_trap();
    for (const auto& s : c.motor.servos)
      if (!channels.insert(s.channel).second || s.thruster_index < 0) __builtin_trap();
    if (c.motor.thrusters.size() != vehicle.thrusters.size()) __builtin_trap();
  } catch (const mvp::ConfigError&) {
  }
  return 0;
}
