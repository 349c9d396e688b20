// libFuzzer target: any bytes from the motor board's link. The reader must never crash, read out of
// bounds or deliver a message whose fields break the protocol's ranges; what it delivers must
// survive a write and a parse again. Split reads (the same bytes in two pieces) deliver the same.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mvp/runtime/mcu_protocol.hpp"

using namespace mvp::mcu;

namespace {

void check(const Message& m) {
  if (m.channel >= kMaxChannels) __builtin_trap();
  for (double v : m.value)
    if (!std::isfinite(v) || std::abs(v) > 1e7) __builtin_trap();
  char out[96];
  std::size_t n = 0;
  switch (m.type) {
    case MessageType::pwmc: n = write_pwmc(m.channel, m.value[0], out, sizeof(out)); break;
    case MessageType::pwmr: n = write_pwmr(m.channel, m.value[0], m.mode, m.enabled, out, sizeof(out)); break;
    case MessageType::safr: n = write_safr(m.enabled, out, sizeof(out)); break;
    default: return;
  }
  Message back;
  if (n < 2 || parse_line(out, n - 2, back) != LineError::ok || back.type != m.type || back.channel != m.channel)
    __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* bytes = reinterpret_cast<const char*>(data);
  Message m;
  if (parse_line(bytes, size, m) == LineError::ok) check(m);
  std::vector<int> whole, split;
  LineReader a, b;
  a.feed(bytes, size, [&](const Message& x) { check(x); whole.push_back(static_cast<int>(x.type)); }, [](LineError) {});
  const std::size_t cut = size / 2;
  b.feed(bytes, cut, [&](const Message& x) { split.push_back(static_cast<int>(x.type)); }, [](LineError) {});
  b.feed(bytes + cut, size - cut, [&](const Message& x) { split.push_back(static_cast<int>(x.type)); }, [](LineError) {});
  if (whole != split || a.counts().bytes != static_cast<long>(size)) __builtin_trap();
  return 0;
}
