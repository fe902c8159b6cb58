#include "terrain_speed_arbiter/core/decision/operation_modes.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/text_file.h"
#include "terrain_speed_arbiter/core/common/units.h"

namespace tsa {

namespace {

OperationModesResult ParseModes(const std::string& yaml_text) {
  OperationModesResult result;
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    if (!root.IsMap() || !root["modes"] || !root["modes"].IsSequence()) {
      result.status = Status::Failure("modes: expected a map with a list 'modes'");
      return result;
    }
    const YAML::Node list = root["modes"];
    if (list.size() == 0) {
      result.status = Status::Failure("modes: expected at least one mode");
      return result;
    }
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node entry = list[i];
      const std::string where = "modes[" + std::to_string(i) + "]";
      if (!entry.IsMap()) {
        result.status = Status::Failure(where + ": expected a map");
        return result;
      }
      for (const char* key : {"name", "accel_limit_g", "speed_cap_mps"}) {
        if (!entry[key] || !entry[key].IsScalar()) {
          result.status = Status::Failure(where + "." + key + ": missing");
          return result;
        }
      }
      OperationMode mode;
      mode.name = entry["name"].Scalar();
      mode.description = entry["description"] ? entry["description"].as<std::string>() : "";
      const double limit_g = entry["accel_limit_g"].as<double>();
      mode.speed_cap_mps = entry["speed_cap_mps"].as<double>();
      if (mode.name.empty()) {
        result.status = Status::Failure(where + ".name: expected a non-empty name");
        return result;
      }
      if (!names.insert(mode.name).second) {
        result.status = Status::Failure(where + ".name: '" + mode.name + "' is defined twice");
        return result;
      }
      if (!(std::isfinite(limit_g) && limit_g > 0.0)) {
        result.status = Status::Failure(where + ".accel_limit_g: expected a finite value > 0, got " + DescribeValue(limit_g));
        return result;
      }
      if (!(std::isfinite(mode.speed_cap_mps) && mode.speed_cap_mps > 0.0)) {
        result.status = Status::Failure(where + ".speed_cap_mps: expected a finite value > 0, got " + DescribeValue(mode.speed_cap_mps));
        return result;
      }
      mode.accel_limit_mps2 = limit_g * kStandardGravity_mps2;
      if (!std::isfinite(mode.accel_limit_mps2)) {  // 1e308 g is finite, its value in m/s^2 is not
        result.status = Status::Failure(where + ".accel_limit_g: expected a value whose m/s^2 is finite, got " +
                                        DescribeValue(limit_g));
        return result;
      }
      result.modes.push_back(mode);
    }
    result.status = Status::Ok();
  } catch (const YAML::Exception& error) {
    result.modes.clear();
    result.status = Status::Failure(std::string("modes: malformed YAML or value: ") + error.what());
  }
  return result;
}

}  // namespace

OperationModesResult ParseOperationModes(const std::string& yaml_text) {
  OperationModesResult result = ParseModes(yaml_text);
  if (!result.status.ok) result.modes.clear();  // never a partial list
  return result;
}

OperationModesResult LoadOperationModes(const std::string& path) {
  return ParseTextFile<OperationModesResult>(path, "modes", [](const std::string& text) { return ParseOperationModes(text); });
}

const OperationMode* FindMode(const std::vector<OperationMode>& modes, const std::string& name) {
  for (const OperationMode& mode : modes) {
    if (mode.name == name) return &mode;
  }
  return nullptr;
}

std::string ModeNames(const std::vector<OperationMode>& modes) {
  std::string names;
  for (const OperationMode& mode : modes) names += (names.empty() ? "" : ", ") + mode.name;
  return names;
}

}  // namespace tsa
