#include "mvp/core/status.hpp"

namespace mvp {

const char* to_string(Status status) noexcept {
  switch (status) {
    case Status::ok: return "ok";
    case Status::saturated: return "saturated";
    case Status::fallback: return "fallback";
    case Status::rejected: return "rejected";
  }
  return "unknown";
}

}  // namespace mvp
