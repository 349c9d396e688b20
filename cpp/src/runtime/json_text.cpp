#include "json_text.hpp"

#include <cmath>
#include <new>

namespace mvp::json_text {

const char* to_string(Outcome outcome) noexcept {
  switch (outcome) {
    case Outcome::ok: return "ok";
    case Outcome::empty: return "empty";
    case Outcome::too_large: return "too large";
    case Outcome::too_deep: return "nested too deep";
    case Outcome::malformed: return "malformed";
    case Outcome::no_memory: return "out of memory";
  }
  return "unknown";
}

int nesting_depth(std::string_view text, int stop_at) noexcept {
  int depth = 0;
  int deepest = 0;
  bool in_string = false;
  bool escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > deepest) {
        deepest = depth;
        if (deepest >= stop_at) return stop_at;
      }
    } else if ((c == '}' || c == ']') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

Outcome parse(std::string_view text, const Limits& limits, nlohmann::json& out) noexcept {
  out = nullptr;
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ' ||
                           text.back() == '\t')) {
    text.remove_suffix(1);
  }
  if (text.empty()) return Outcome::empty;
  if (text.size() > limits.max_bytes) return Outcome::too_large;
  if (nesting_depth(text, limits.max_depth + 1) > limits.max_depth) return Outcome::too_deep;
  try {
    nlohmann::json value = nlohmann::json::parse(text.begin(), text.end(), /*cb=*/nullptr,
                                                 /*allow_exceptions=*/false);
    if (value.is_discarded()) return Outcome::malformed;
    out = std::move(value);
    return Outcome::ok;
  } catch (const std::bad_alloc&) {
    return Outcome::no_memory;
  } catch (...) {
    return Outcome::malformed;
  }
}

namespace {
const nlohmann::json* member(const nlohmann::json& object, const char* key) noexcept {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}
}  // namespace

bool get(const nlohmann::json& object, const char* key, double& out) noexcept {
  const nlohmann::json* v = member(object, key);
  if (v == nullptr || !v->is_number()) return false;
  const double d = v->get<double>();
  if (!std::isfinite(d)) return false;
  out = d;
  return true;
}

bool get(const nlohmann::json& object, const char* key, bool& out) noexcept {
  const nlohmann::json* v = member(object, key);
  if (v == nullptr || !v->is_boolean()) return false;
  out = v->get<bool>();
  return true;
}

bool get(const nlohmann::json& object, const char* key, std::string_view& out) noexcept {
  const nlohmann::json* v = member(object, key);
  if (v == nullptr || !v->is_string()) return false;
  out = v->get_ref<const std::string&>();
  return true;
}

bool get(const nlohmann::json& object, const char* key, long long lo, long long hi,
         long long& out) noexcept {
  const nlohmann::json* v = member(object, key);
  if (v == nullptr || !v->is_number()) return false;
  long long n = 0;
  if (v->is_number_integer()) {
    n = v->get<long long>();
    if (v->is_number_unsigned() && v->get<unsigned long long>() > static_cast<unsigned long long>(hi)) {
      return false;
    }
  } else {
    const double d = v->get<double>();
    if (!std::isfinite(d) || d != std::floor(d) || d < static_cast<double>(lo) ||
        d > static_cast<double>(hi)) {
      return false;
    }
    n = static_cast<long long>(d);
  }
  if (n < lo || n > hi) return false;
  out = n;
  return true;
}

}  // namespace mvp::json_text
