#pragma once
// The parameters of one behavior instance, as a mission file gives them: a flat map of named values
// (numbers, booleans, text, lists of numbers or names, tables of numbers such as waypoints). A
// behavior's factory reads them through the typed accessors below, which record every key asked
// for and collect every problem; finish() then reports the keys nobody asked for (unknown) and
// throws one ConfigError listing every violation (`path = value: expected`). Units are in the names
// (`surge_speed_m_s`, `interval_s`).

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mvp/core/error.hpp"

namespace mvp {

struct ParamValue {
  enum class Kind { number, boolean, text, numbers, words, table };
  Kind kind = Kind::number;
  double number = 0.0;
  bool boolean = false;
  std::string text;
  std::vector<double> numbers;               ///< a list of numbers
  std::vector<std::string> words;            ///< a list of names
  std::vector<std::vector<double>> table;    ///< a list of lists of numbers (rows)

  static ParamValue of(double v);
  static ParamValue of_bool(bool v);
  static ParamValue of(std::string v);
  static ParamValue of(std::vector<double> v);
  static ParamValue of(std::vector<std::string> v);
  static ParamValue of(std::vector<std::vector<double>> v);
  /// As written in messages (`1.5`, `true`, `[0, 1]`, `[[0, 0, 5], ...]`).
  std::string to_string() const;
};

/// Range checks of a number.
enum class Range { any, positive, non_negative };

class BehaviorParams {
 public:
  /// `path` prefixes every message (`behaviors.survey_path`).
  explicit BehaviorParams(std::string path = "parameters");
  BehaviorParams& set(const std::string& key, ParamValue value);
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  const std::string& path() const noexcept { return path_; }
  const std::map<std::string, ParamValue>& values() const noexcept { return values_; }

  /// Required number (`what` says its meaning and unit for the message).
  double number(const std::string& key, const std::string& what, Range range = Range::any);
  /// Optional number with a default.
  double number_or(const std::string& key, double fallback, const std::string& what,
                   Range range = Range::any);
  bool boolean_or(const std::string& key, bool fallback, const std::string& what);
  std::string text(const std::string& key, const std::string& what);
  std::string text_or(const std::string& key, const std::string& fallback, const std::string& what);
  std::vector<std::string> words(const std::string& key, const std::string& what);
  std::vector<double> numbers_or(const std::string& key, std::vector<double> fallback,
                                 const std::string& what);
  /// Required table whose rows have `columns` finite numbers; at least `min_rows` rows.
  std::vector<std::vector<double>> table(const std::string& key, int columns, int min_rows,
                                         const std::string& what);
  /// A violation found by the factory itself (cross-field checks).
  void error(const std::string& key, const std::string& value, const std::string& expected);
  /// Reports unknown keys; throws ConfigError listing every violation, if any.
  void finish();

 private:
  const ParamValue* find(const std::string& key, bool required, const std::string& what);
  std::string at(const std::string& key) const { return path_ + "." + key; }

  std::string path_;
  std::map<std::string, ParamValue> values_;
  std::set<std::string> used_;
  std::vector<ConfigIssue> issues_;
};

}  // namespace mvp
