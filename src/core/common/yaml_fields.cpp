#include "terrain_speed_arbiter/core/common/yaml_fields.h"

#include <cmath>

namespace tsa {

std::string YamlPath(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }

YAML::Node YamlField(const YAML::Node& parent, const std::string& key, const std::string& where) {
  if (!parent.IsMap()) throw YamlFieldError((where.empty() ? std::string("document") : where) + ": expected a mapping");
  const YAML::Node node = parent[key];
  if (!node) throw YamlFieldError(YamlPath(where, key) + ": missing field");
  return node;
}

double YamlNumber(const YAML::Node& node, const std::string& where, NonFinite non_finite) {
  if (!node.IsScalar()) throw YamlFieldError(where + ": expected a number, got a non-scalar");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    throw YamlFieldError(where + ": expected a number, got '" + node.Scalar() + "'");
  }
  const bool refused = non_finite == NonFinite::kRefuse ? !std::isfinite(value)
                       : non_finite == NonFinite::kAllowNan ? std::isinf(value)
                                                            : false;
  if (refused) throw YamlFieldError(where + ": expected a finite number, got '" + node.Scalar() + "'");
  return value;
}

std::vector<double> YamlNumbers(const YAML::Node& node, const std::string& where, NonFinite non_finite) {
  if (!node.IsSequence()) throw YamlFieldError(where + ": expected a list of numbers");
  std::vector<double> values;
  values.reserve(node.size());
  for (std::size_t i = 0; i < node.size(); ++i) {
    values.push_back(YamlNumber(node[i], where + "[" + std::to_string(i) + "]", non_finite));
  }
  return values;
}

long long YamlInteger(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw YamlFieldError(where + ": expected an integer");
  try {
    return node.as<long long>();
  } catch (const YAML::Exception&) {
    throw YamlFieldError(where + ": expected an integer, got '" + node.Scalar() + "'");
  }
}

std::string YamlString(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw YamlFieldError(where + ": expected a string");
  return node.Scalar();
}

}  // namespace tsa
