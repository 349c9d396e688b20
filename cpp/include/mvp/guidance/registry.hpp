#pragma once
// Constructing behaviors by type name from a parameter map (mission YAML, Python). A factory reads
// its parameters through BehaviorParams (strict: unknown and missing ones are named in the error)
// and returns the instance. builtin_registry() holds the built-in behaviors (behaviors.hpp);
// default_registry() starts as a copy of it and is where plugins (C++ or Python) add their types.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mvp/guidance/behavior.hpp"
#include "mvp/config/params.hpp"

namespace mvp {

class BehaviorRegistry {
 public:
  /// (instance name, parameters) → behavior; throws ConfigError for bad parameters.
  using Factory =
      std::function<std::shared_ptr<Behavior>(const std::string& name, BehaviorParams& params)>;

  /// Adds a type; throws InputError when the name is taken (unless `replace`) or empty.
  void add(const std::string& type, Factory factory, const std::string& description = "",
           bool replace = false);
  bool contains(const std::string& type) const { return factories_.count(type) != 0; }
  /// Type names, sorted.
  std::vector<std::string> types() const;
  const std::string& description(const std::string& type) const;
  /// Builds an instance; unknown type → ConfigError naming `params.path().type` and the known
  /// types; then the factory's own checks, then params.finish() (unknown keys).
  std::shared_ptr<Behavior> create(const std::string& type, const std::string& name,
                                   BehaviorParams& params) const;

 private:
  struct Entry {
    Factory factory;
    std::string description;
  };
  std::map<std::string, Entry> factories_;
};

/// The built-in behaviors only.
const BehaviorRegistry& builtin_registry();
/// The process-wide registry missions use: the built-ins plus every registered plugin.
BehaviorRegistry& default_registry();

}  // namespace mvp
