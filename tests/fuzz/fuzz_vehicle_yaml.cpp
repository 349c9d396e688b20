// libFuzzer target: any bytes as a vehicle file. Only ConfigError may come out; a crash, a hang, a
// sanitizer report or another exception is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "mvp/config/vehicle_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mvp::Vehicle v = mvp::load_vehicle_from_string(text, "fuzz.yaml");
    // What loads must save and load back to the same vehicle.
    if (!(mvp::load_vehicle_from_string(mvp::vehicle_to_yaml(v), "saved.yaml") == v)) __builtin_trap();
  } catch (const mvp::ConfigError&) {
  }
  return 0;
}
