#pragma once
// Strict YAML reading shared by the config loaders (vehicle, mission): every access is recorded,
// unread keys are reported as unknown, every problem is collected (never thrown at the first one).
// Private to cpp/src/config.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "mvp/config/config_file.hpp"
#include "mvp/config/vehicle.hpp"
#include "mvp/core/error.hpp"
#include "mvp/core/fields.hpp"
#include "mvp/core/numerics.hpp"

namespace mvp::strict_yaml {

struct Issues {
  std::vector<ConfigIssue> errors;
  std::vector<ConfigIssue> warnings;
  void error(std::string path, std::string value, std::string expected) {
    errors.push_back(ConfigIssue{std::move(path), std::move(value), std::move(expected)});
  }
  void warn(std::string path, std::string value, std::string expected) {
    warnings.push_back(ConfigIssue{std::move(path), std::move(value), std::move(expected)});
  }
};

// --- bounds that make loading finite by construction ------------------------------------------------
// Config text is at most kMaxFileBytes (read_config_file reads only regular files); its tree is walked once,
// aliases expanded, and refused beyond kMaxNodes nodes or kMaxDepth levels, so that no later walk
// (the loaders', render()) can recurse without end (a recursive alias) or for ever (nested aliases).

constexpr std::size_t kMaxFileBytes = kMaxConfigFileBytes;
constexpr std::size_t kMaxNodes = 100000;         // nodes, every alias expansion counted
constexpr int kMaxDepth = 64;                     // nesting levels (the schema needs fewer than 10)
/// Largest magnitude of a finite number in a config file (see core/numerics.hpp).
constexpr double kMaxMagnitude = kMaxConfigMagnitude;

/// Appends the node as flow YAML to `out`, stopping once `out` holds more than `limit` characters or
/// `depth` levels have been entered: the cost is bounded whatever the node.
inline void render_flow(const YAML::Node& node, std::string& out, std::size_t limit, int depth) {
  if (out.size() > limit) return;
  if (!node.IsDefined()) {
    out += "(missing)";
  } else if (node.IsNull()) {
    out += "null";
  } else if (node.IsScalar()) {
    out.append(node.Scalar(), 0, limit + 1 - std::min(limit, out.size()));
  } else if (depth > 8) {
    out += "...";
  } else if (node.IsSequence()) {
    out += "[";
    bool first = true;
    for (const auto& item : node) {
      if (out.size() > limit) return;
      if (!first) out += ", ";
      first = false;
      render_flow(item, out, limit, depth + 1);
    }
    out += "]";
  } else {
    out += "{";
    bool first = true;
    for (const auto& kv : node) {
      if (out.size() > limit) return;
      if (!first) out += ", ";
      first = false;
      render_flow(kv.first, out, limit, depth + 1);
      out += ": ";
      render_flow(kv.second, out, limit, depth + 1);
    }
    out += "}";
  }
}

/// A node as the user wrote it, on one line (shortened when long).
inline std::string render(const YAML::Node& node) {
  std::string text;
  render_flow(node, text, 80, 0);
  if (text.size() > 80) text = text.substr(0, 77) + "...";
  return text;
}

/// Index of the first byte that is not valid UTF-8 or is a control character YAML forbids (C0 other
/// than tab, line feed, carriage return; DEL), or npos.
inline std::size_t first_bad_byte(const std::string& s) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = b[i];
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) return i;
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xbf;  // the allowed range of the second byte
    if (c >= 0xc2 && c <= 0xdf) {
      len = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      len = 3;
      if (c == 0xe0) lo = 0xa0;  // no overlong forms
      if (c == 0xed) hi = 0x9f;  // no surrogates
    } else if (c >= 0xf0 && c <= 0xf4) {
      len = 4;
      if (c == 0xf0) lo = 0x90;
      if (c == 0xf4) hi = 0x8f;  // nothing beyond U+10FFFF
    } else {
      return i;
    }
    if (i + len > n || b[i + 1] < lo || b[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k) {
      if (b[i + k] < 0x80 || b[i + k] > 0xbf) return i;
    }
    i += len;
  }
  return std::string::npos;
}

/// Walks the tree once (aliases expanded): depth and node-count bounds (thrown at once, naming the
/// key), duplicate keys of a mapping (collected).
inline void check_tree(const YAML::Node& node, const std::string& path, int depth,
                       std::size_t& count, std::vector<ConfigIssue>& duplicates) {
  auto where = [&]() { return path.size() > 80 ? path.substr(0, 77) + "..." : path; };
  if (++count > kMaxNodes) {
    throw ConfigError(where(), "more than " + std::to_string(kMaxNodes) + " nodes",
                      "at most " + std::to_string(kMaxNodes) +
                          " YAML nodes in a file, aliases expanded (nested aliases?)");
  }
  if (depth > kMaxDepth) {
    throw ConfigError(where(), "nested deeper than " + std::to_string(kMaxDepth) + " levels",
                      "at most " + std::to_string(kMaxDepth) +
                          " levels of nesting (a recursive alias?)");
  }
  if (node.IsSequence()) {
    std::size_t i = 0;
    for (const auto& item : node) {
      check_tree(item, path + "[" + std::to_string(i++) + "]", depth + 1, count, duplicates);
    }
  } else if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : render(kv.first);
      const std::string at = path.empty() ? key : path + "." + key;
      check_tree(kv.first, at, depth + 1, count, duplicates);
      if (!seen.insert(key).second) {
        duplicates.push_back(ConfigIssue{at, "(given twice)", "each key once in a mapping"});
      }
      check_tree(kv.second, at, depth + 1, count, duplicates);
    }
  }
}

/// Parses config text into a tree that every later walk can afford: UTF-8 text, valid YAML, within
/// the bounds above, without duplicate keys, a mapping at the top. `what` names the document
/// ("a vehicle", "a mission") in messages. Throws ConfigError naming `source` and the line or key.
inline YAML::Node parse_document(const std::string& text, const std::string& source,
                                 const std::string& what) {
  if (text.size() > kMaxFileBytes) {
    throw ConfigError(source, std::to_string(text.size()) + " bytes",
                      "at most " + std::to_string(kMaxFileBytes >> 20) + " MB of YAML");
  }
  const std::size_t bad = first_bad_byte(text);
  if (bad != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n');
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned char>(text[bad]));
    throw ConfigError(source, "line " + std::to_string(line) + ": byte " + hex,
                      "expected UTF-8 text without control characters");
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, "line " + std::to_string(e.mark.line + 1) + ", column " +
                                  std::to_string(e.mark.column + 1),
                      "not valid YAML: " + e.msg);
  }
  std::size_t count = 0;
  std::vector<ConfigIssue> duplicates;
  check_tree(root, "", 0, count, duplicates);
  if (!duplicates.empty()) throw ConfigError(std::move(duplicates));
  if (!root.IsMap()) {
    // Never echo the content: the file may be any file (a mission's vehicle path, say).
    const std::string kind = !root.IsDefined() || root.IsNull() ? "null"
                             : root.IsScalar()                  ? "(text)"
                                                                : "(a list)";
    throw ConfigError(source, kind, "expected a mapping of keys (" + what + ")");
  }
  return root;
}

inline std::optional<double> parse_number(const YAML::Node& node) {
  if (!node.IsDefined() || !node.IsScalar()) return std::nullopt;
  std::string s = node.Scalar();
  if (node.Tag() == "!") return std::nullopt;  // a quoted string is not a number
  if (s == ".inf" || s == ".Inf" || s == "inf" || s == "+.inf") return kInf;
  if (s == "-.inf" || s == "-.Inf" || s == "-inf") return -kInf;
  if (s == ".nan" || s == ".NaN" || s == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == nullptr || *end != '\0') return std::nullopt;
  return v;
}

inline std::string vec_text(const std::vector<double>& v) {
  std::string text = "[";
  for (std::size_t i = 0; i < v.size(); ++i) text += (i ? ", " : "") + format_number(v[i]);
  return text + "]";
}

class Map {
 public:
  Map(const YAML::Node& node, std::string path, Issues& issues)
      : node_(node), path_(std::move(path)), issues_(&issues) {
    ok_ = node.IsDefined() && node.IsMap();
    if (!ok_) issues.error(path_, render(node), "expected a mapping of keys");
  }
  bool ok() const { return ok_; }
  const std::string& path() const { return path_; }
  std::string at(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  Issues& issues() const { return *issues_; }

  bool has(const std::string& key) {
    if (!ok_) return false;
    used_.insert(key);
    const YAML::Node n = lookup(key);
    return n.IsDefined() && !n.IsNull();
  }
  YAML::Node get(const std::string& key) {
    used_.insert(key);
    return ok_ ? lookup(key) : YAML::Node();
  }
  bool missing(const std::string& key, bool required, const std::string& what) {
    if (has(key)) return false;
    if (required && ok_) issues_->error(at(key), "(missing)", "required: " + what);
    return true;
  }

  std::optional<double> number(const std::string& key, bool required, const std::string& what) {
    if (missing(key, required, what)) return std::nullopt;
    const YAML::Node n = get(key);
    auto v = parse_number(n);
    if (!v || std::isnan(*v)) {
      issues_->error(at(key), render(n), "expected a number: " + what);
      return std::nullopt;
    }
    if (std::isfinite(*v) && std::abs(*v) > kMaxMagnitude) {
      issues_->error(at(key), format_number(*v),
                     "beyond any physical value (|x| <= 1e9 in SI units): " + what);
      return std::nullopt;
    }
    return v;
  }
  double number_or(const std::string& key, double fallback, const std::string& what) {
    return number(key, false, what).value_or(fallback);
  }
  std::optional<std::string> string(const std::string& key, bool required,
                                    const std::string& what) {
    if (missing(key, required, what)) return std::nullopt;
    const YAML::Node n = get(key);
    if (!n.IsScalar()) {
      issues_->error(at(key), render(n), "expected text: " + what);
      return std::nullopt;
    }
    return n.Scalar();
  }
  std::optional<bool> boolean(const std::string& key, bool required, const std::string& what) {
    if (missing(key, required, what)) return std::nullopt;
    const YAML::Node n = get(key);
    const std::string s = n.IsScalar() ? n.Scalar() : "";
    if (s == "true" || s == "True" || s == "yes") return true;
    if (s == "false" || s == "False" || s == "no") return false;
    issues_->error(at(key), render(n), "expected true or false: " + what);
    return std::nullopt;
  }
  /// A list of numbers; `size` < 0 means any non-empty length.
  std::optional<std::vector<double>> numbers(const std::string& key, bool required, int size,
                                             const std::string& what) {
    if (missing(key, required, what)) return std::nullopt;
    return numbers_of(get(key), at(key), size, what);
  }
  std::optional<std::vector<double>> numbers_of(const YAML::Node& n, const std::string& where,
                                                int size, const std::string& what) {
    const std::string expect = (size > 0 ? "expected a list of " + std::to_string(size) + " numbers"
                                         : std::string("expected a non-empty list of numbers")) +
                               ": " + what;
    if (!n.IsSequence() || (size > 0 && static_cast<int>(n.size()) != size) || n.size() == 0) {
      issues_->error(where, render(n), expect);
      return std::nullopt;
    }
    std::vector<double> out;
    for (const auto& item : n) {
      auto v = parse_number(item);
      if (!v || !std::isfinite(*v) || std::abs(*v) > kMaxMagnitude) {
        issues_->error(where, render(n), expect + " (finite, |x| <= 1e9)");
        return std::nullopt;
      }
      out.push_back(*v);
    }
    return out;
  }
  /// An integer within [lo, hi] (checked before any conversion, so never undefined behaviour).
  std::optional<int> integer(const std::string& key, bool required, int lo, int hi,
                             const std::string& what) {
    const auto v = number(key, required, what);
    if (!v) return std::nullopt;
    return integer_in(*v, at(key), lo, hi, what, *issues_);
  }
  static std::optional<int> integer_in(double v, const std::string& where, int lo, int hi,
                                       const std::string& what, Issues& issues) {
    if (!(v >= lo && v <= hi && v == std::floor(v))) {
      issues.error(where, format_number(v),
                   "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "]: " + what);
      return std::nullopt;
    }
    return static_cast<int>(v);
  }
  /// Reports every key that was never asked for.
  void finish() {
    if (!ok_) return;
    std::vector<std::string> known(used_.begin(), used_.end());
    for (const auto& kv : node_) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : render(kv.first);
      if (used_.count(key) == 0) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        issues_->error(at(key), render(kv.second), "unknown key (expected one of: " + list + ")");
      }
    }
  }

 private:
  YAML::Node node_;
  std::string path_;
  Issues* issues_;
  bool ok_ = false;
  std::set<std::string> used_;

  /// The value of `key` without changing the mapping: yaml-cpp's non-const operator[] adds a
  /// missing key, which reallocates the mapping under any iteration in progress (a use after free
  /// that fuzzing found with a non-scalar key in `hold`).
  YAML::Node lookup(const std::string& key) const {
    const YAML::Node& node = node_;
    return node[key];
  }
};

/// Reads into `s` the fields of S (core/fields.hpp) whose tags have a bit of `tags` from the
/// mapping `m`: a number, or a list of 3 for a Vector3, or true / false, each within its declared
/// range; absent ones keep their value, missing required ones are reported (the field's doc says
/// what it is). Keys of other fields are left to Map::finish (unknown keys). Every problem is
/// reported; returns false if a value was out of its range.
template <class S>
bool read_fields(Map& m, S& s, std::uint32_t tags = ~std::uint32_t{0}) {
  bool ok = true;
  for_each_field<S>([&](const auto& f) {
    if (!(f.tags & tags)) return;
    using T = typename std::decay_t<decltype(f)>::Type;
    if constexpr (std::is_same_v<T, double>) {
      const auto x = m.number(f.name, f.required, f.doc);
      if (!x) return;
      s.*f.member = *x;
      if (!in_field_range(f.range, *x)) {
        m.issues().error(m.at(f.name), format_number(*x), f.expected());
        ok = false;
      }
    } else if constexpr (std::is_same_v<T, Vector3>) {
      const auto x = m.numbers(f.name, f.required, 3, f.doc);
      if (!x) return;
      const Vector3 v((*x)[0], (*x)[1], (*x)[2]);
      s.*f.member = v;
      if (!in_field_range(f.range, v)) {
        m.issues().error(m.at(f.name), field_value_text(v), f.expected());
        ok = false;
      }
    } else if constexpr (std::is_same_v<T, bool>) {
      if (const auto x = m.boolean(f.name, f.required, f.doc)) s.*f.member = *x;
    } else {
      static_assert(std::is_same_v<T, double>, "read_fields reads numbers, 3-vectors and booleans");
    }
  });
  return ok;
}

inline std::string indexed(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

inline bool valid_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

}  // namespace mvp::strict_yaml
