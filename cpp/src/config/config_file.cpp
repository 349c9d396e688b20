#include "mvp/config/config_file.hpp"

#include <filesystem>
#include <fstream>

#include "mvp/core/error.hpp"

namespace mvp {

std::string read_config_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw ConfigError("file", path, "cannot be opened for reading");
  if (!std::filesystem::is_regular_file(status)) {
    throw ConfigError("file", path, "expected a regular file (not a device, pipe or folder)");
  }
  const auto size = std::filesystem::file_size(path, ec);
  const std::string cap = std::to_string(kMaxConfigFileBytes >> 20) + " MB";
  if (ec) throw ConfigError("file", path, "cannot be read");
  if (size > kMaxConfigFileBytes) {
    throw ConfigError("file", path, std::to_string(size) + " bytes: expected at most " + cap);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("file", path, "cannot be opened for reading");
  std::string text(kMaxConfigFileBytes + 1, '\0');
  in.read(&text[0], static_cast<std::streamsize>(text.size()));  // bounded even if it grew since
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxConfigFileBytes) {
    throw ConfigError("file", path, "grew while read: expected at most " + cap);
  }
  return text;
}

}  // namespace mvp
