// libFuzzer target: any bytes from an operator channel's client, cut into lines as the channel's
// thread cuts them (a line longer than max_message_bytes drops the client: skipped here). The
// message check must never crash or read out of bounds, and what it hands to the loop must be a
// command the protocol allows: only with the exact token, names of the vocabulary (NUL-ended),
// the mode's DOFs with finite setpoints, a teleop duration in (0, teleop_max_s].
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "mvp/runtime/operator_channel.hpp"

using namespace mvp;

namespace {

const std::string kToken = "0123456789abcdef0123456789abcdef";

const OperatorVocabulary& vocabulary() {
  static const OperatorVocabulary v = [] {
    OperatorVocabulary w;
    w.helm_states = {"gps_fix", "survey", "surface", "finished"};
    w.mode_names = {"flight5", "hold"};
    w.mode_dofs = {DofSet{Dof::u, Dof::z, Dof::roll, Dof::pitch, Dof::yaw},
                   DofSet{Dof::x, Dof::y, Dof::z, Dof::roll, Dof::pitch, Dof::yaw}};
    w.power_ports = {"camera", "light"};
    w.start_state = "survey";
    w.stop_state = "surface";
    w.teleop_max_s = 2.0;
    w.max_message_bytes = 1024;
    return w;
  }();
  return v;
}

bool named(const char* name, const std::vector<std::string>& names) {
  if (std::memchr(name, '\0', kOperatorNameBytes) == nullptr) return false;
  for (const auto& n : names)
    if (n == name) return true;
  return false;
}

void check(std::string_view line) {
  const OperatorVocabulary& v = vocabulary();
  const ParsedMessage m = parse_operator_message(line, v, kToken);
  if (m.kind != MessageKind::command) {
    if (m.kind != MessageKind::query && m.error.empty()) __builtin_trap();  // a refusal says why
    return;
  }
  if (line.find(kToken) == std::string_view::npos) __builtin_trap();  // never without the token
  const OperatorCommand& c = m.command;
  switch (c.kind) {
    case OperatorCommand::Kind::helm:
      if (!named(c.name, v.helm_states)) __builtin_trap();
      break;
    case OperatorCommand::Kind::power:
      if (!named(c.name, v.power_ports)) __builtin_trap();
      break;
    case OperatorCommand::Kind::teleop: {
      if (c.duration_s == 0.0) break;  // teleop_stop
      if (!(c.duration_s > 0.0 && c.duration_s <= v.teleop_max_s)) __builtin_trap();
      if (c.mode < 0 || c.mode >= static_cast<int>(v.mode_names.size())) __builtin_trap();
      const DofSet allowed = v.mode_dofs[static_cast<std::size_t>(c.mode)];
      if (c.dofs == 0) __builtin_trap();
      for (Dof d : kAllDofs) {
        if (!((c.dofs >> index(d)) & 1u)) continue;
        if (!allowed.contains(d) || !std::isfinite(c.setpoint[index(d)])) __builtin_trap();
      }
      break;
    }
    case OperatorCommand::Kind::abort: break;
    default: __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  std::size_t start = 0;
  while (start <= all.size()) {
    std::size_t end = all.find('\n', start);
    if (end == std::string_view::npos) end = all.size();
    if (end - start <= static_cast<std::size_t>(vocabulary().max_message_bytes)) check(all.substr(start, end - start));
    start = end + 1;
  }
  // The token comparison on the input's halves: equal only when they are.
  const std::string_view a = all.substr(0, size / 2), b = all.substr(size / 2);
  if (tokens_equal(a, b) != (!b.empty() && a == b)) __builtin_trap();
  return 0;
}
