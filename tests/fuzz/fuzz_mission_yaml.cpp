// libFuzzer target: any bytes as a mission file (its vehicle path is not followed). Only ConfigError
// may come out.
#include <cstddef>
#include <cstdint>
#include <string>

#include "mvp/config/mission_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)mvp::load_mission_from_string(text, "fuzz.yaml", "/nonexistent");
  } catch (const mvp::ConfigError&) {
  }
  return 0;
}
