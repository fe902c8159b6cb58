// Reading the fields of a parsed YAML document, each error naming the field by its path
// ("chassis.inertia.ixx: expected a number, got 'abc'"). The readers throw YamlFieldError; the loaders
// that use them catch it and return it as their result's status.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace tsa {

/// A missing or malformed field; what() names it.
struct YamlFieldError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Which non-finite numbers a field accepts.
enum class NonFinite {
  kRefuse,    ///< finite only
  kAllowNan,  ///< NaN (".nan") as "no value", infinities refused
  kAllow,     ///< anything a double holds (range checked by the caller)
};

/// "where.key", or "key" at the top level (empty where).
std::string YamlPath(const std::string& where, const std::string& key);

/// parent[key]: "<where>: expected a mapping" when parent is not a map, "<where.key>: missing field"
/// when the key is absent.
YAML::Node YamlField(const YAML::Node& parent, const std::string& key, const std::string& where);

/// The node as a number: "<where>: expected a number[, got '...']", "expected a finite number".
double YamlNumber(const YAML::Node& node, const std::string& where, NonFinite non_finite = NonFinite::kRefuse);
/// A list of numbers, each read as YamlNumber ("<where>[i]: ...").
std::vector<double> YamlNumbers(const YAML::Node& node, const std::string& where, NonFinite non_finite = NonFinite::kRefuse);
/// The node as an integer.
long long YamlInteger(const YAML::Node& node, const std::string& where);
/// The node as a string (a scalar).
std::string YamlString(const YAML::Node& node, const std::string& where);

}  // namespace tsa
