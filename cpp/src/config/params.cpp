#include "mvp/config/params.hpp"

#include <cmath>

namespace mvp {

ParamValue ParamValue::of(double v) {
  ParamValue p;
  p.kind = Kind::number;
  p.number = v;
  return p;
}
ParamValue ParamValue::of_bool(bool v) {
  ParamValue p;
  p.kind = Kind::boolean;
  p.boolean = v;
  return p;
}
ParamValue ParamValue::of(std::string v) {
  ParamValue p;
  p.kind = Kind::text;
  p.text = std::move(v);
  return p;
}
ParamValue ParamValue::of(std::vector<double> v) {
  ParamValue p;
  p.kind = Kind::numbers;
  p.numbers = std::move(v);
  return p;
}
ParamValue ParamValue::of(std::vector<std::string> v) {
  ParamValue p;
  p.kind = Kind::words;
  p.words = std::move(v);
  return p;
}
ParamValue ParamValue::of(std::vector<std::vector<double>> v) {
  ParamValue p;
  p.kind = Kind::table;
  p.table = std::move(v);
  return p;
}

namespace {
std::string list_text(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
  return s + "]";
}
}  // namespace

std::string ParamValue::to_string() const {
  switch (kind) {
    case Kind::number: return format_number(number);
    case Kind::boolean: return boolean ? "true" : "false";
    case Kind::text: return text;
    case Kind::numbers: return list_text(numbers);
    case Kind::words: {
      std::string s = "[";
      for (std::size_t i = 0; i < words.size(); ++i) s += (i ? ", " : "") + words[i];
      return s + "]";
    }
    case Kind::table: {
      std::string s = "[";
      for (std::size_t i = 0; i < table.size() && i < 3; ++i) s += (i ? ", " : "") + list_text(table[i]);
      if (table.size() > 3) s += ", ...";
      return s + "]";
    }
  }
  return "?";
}

BehaviorParams::BehaviorParams(std::string path) : path_(std::move(path)) {}

BehaviorParams& BehaviorParams::set(const std::string& key, ParamValue value) {
  values_[key] = std::move(value);
  return *this;
}

const ParamValue* BehaviorParams::find(const std::string& key, bool required,
                                       const std::string& what) {
  used_.insert(key);
  auto it = values_.find(key);
  if (it == values_.end()) {
    if (required) issues_.push_back({at(key), "(missing)", "required: " + what});
    return nullptr;
  }
  return &it->second;
}

static bool check_range(double v, Range range) {
  switch (range) {
    case Range::any: return std::isfinite(v);
    case Range::positive: return std::isfinite(v) && v > 0.0;
    case Range::non_negative: return std::isfinite(v) && v >= 0.0;
  }
  return false;
}

static const char* range_text(Range range) {
  switch (range) {
    case Range::any: return "a finite number";
    case Range::positive: return "a number > 0";
    case Range::non_negative: return "a number >= 0";
  }
  return "";
}

double BehaviorParams::number(const std::string& key, const std::string& what, Range range) {
  const ParamValue* v = find(key, true, what);
  if (!v) return 0.0;
  if (v->kind != ParamValue::Kind::number || !check_range(v->number, range)) {
    issues_.push_back({at(key), v->to_string(), std::string("expected ") + range_text(range) + ": " + what});
    return 0.0;
  }
  return v->number;
}

double BehaviorParams::number_or(const std::string& key, double fallback, const std::string& what,
                                 Range range) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return number(key, what, range);
}

bool BehaviorParams::boolean_or(const std::string& key, bool fallback, const std::string& what) {
  const ParamValue* v = find(key, false, what);
  if (!v) return fallback;
  if (v->kind != ParamValue::Kind::boolean) {
    issues_.push_back({at(key), v->to_string(), "expected true or false: " + what});
    return fallback;
  }
  return v->boolean;
}

std::string BehaviorParams::text(const std::string& key, const std::string& what) {
  const ParamValue* v = find(key, true, what);
  if (!v) return "";
  if (v->kind != ParamValue::Kind::text) {
    issues_.push_back({at(key), v->to_string(), "expected text: " + what});
    return "";
  }
  return v->text;
}

std::string BehaviorParams::text_or(const std::string& key, const std::string& fallback,
                                    const std::string& what) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return text(key, what);
}

std::vector<std::string> BehaviorParams::words(const std::string& key, const std::string& what) {
  const ParamValue* v = find(key, true, what);
  if (!v) return {};
  if (v->kind == ParamValue::Kind::text) return {v->text};
  if (v->kind != ParamValue::Kind::words || v->words.empty()) {
    issues_.push_back({at(key), v->to_string(), "expected a non-empty list of names: " + what});
    return {};
  }
  return v->words;
}

std::vector<double> BehaviorParams::numbers_or(const std::string& key, std::vector<double> fallback,
                                               const std::string& what) {
  const ParamValue* v = find(key, false, what);
  if (!v) return fallback;
  if (v->kind == ParamValue::Kind::number) return {v->number};
  bool ok = v->kind == ParamValue::Kind::numbers && !v->numbers.empty();
  if (ok) {
    for (double x : v->numbers) ok = ok && std::isfinite(x);
  }
  if (!ok) {
    issues_.push_back({at(key), v->to_string(), "expected a list of finite numbers: " + what});
    return fallback;
  }
  return v->numbers;
}

std::vector<std::vector<double>> BehaviorParams::table(const std::string& key, int columns,
                                                       int min_rows, const std::string& what) {
  const ParamValue* v = find(key, true, what);
  if (!v) return {};
  const std::string expect = "expected at least " + std::to_string(min_rows) + " rows of " +
                             std::to_string(columns) + " finite numbers: " + what;
  bool ok = v->kind == ParamValue::Kind::table && static_cast<int>(v->table.size()) >= min_rows;
  if (ok) {
    for (const auto& row : v->table) {
      ok = ok && static_cast<int>(row.size()) == columns;
      for (double x : row) ok = ok && std::isfinite(x);
    }
  }
  if (!ok) {
    issues_.push_back({at(key), v->to_string(), expect});
    return {};
  }
  return v->table;
}

void BehaviorParams::error(const std::string& key, const std::string& value,
                           const std::string& expected) {
  issues_.push_back({at(key), value, expected});
}

void BehaviorParams::finish() {
  std::string known;
  for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
  for (const auto& kv : values_) {
    if (used_.count(kv.first) == 0) {
      issues_.push_back({at(kv.first), kv.second.to_string(),
                         "unknown parameter (expected one of: " + (known.empty() ? "none" : known) + ")"});
    }
  }
  if (!issues_.empty()) {
    std::vector<ConfigIssue> all;
    all.swap(issues_);
    throw ConfigError(std::move(all));
  }
}

}  // namespace mvp
