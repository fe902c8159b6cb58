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
      for (const char* key : {"name", "speed_cap_mps"}) {
        if (!entry[key] || !entry[key].IsScalar()) {
          result.status = Status::Failure(where + "." + key + ": missing");
          return result;
        }
      }
      OperationMode mode;
      mode.name = entry["name"].Scalar();
      mode.description = entry["description"] ? entry["description"].as<std::string>() : "";
      mode.speed_cap_mps = entry["speed_cap_mps"].as<double>();
      if (mode.name.empty()) {
        result.status = Status::Failure(where + ".name: expected a non-empty name");
        return result;
      }
      if (!names.insert(mode.name).second) {
        result.status = Status::Failure(where + ".name: '" + mode.name + "' is defined twice");
        return result;
      }
      if (!(std::isfinite(mode.speed_cap_mps) && mode.speed_cap_mps > 0.0)) {
        result.status = Status::Failure(where + ".speed_cap_mps: expected a finite value > 0, got " + DescribeValue(mode.speed_cap_mps));
        return result;
      }
      const std::string named = where + " (" + mode.name + ")";
      if (entry["accel_limit_g"]) {
        if (!entry["accel_limit_g"].IsScalar()) {
          result.status = Status::Failure(named + ".accel_limit_g: expected a number");
          return result;
        }
        const double limit_g = entry["accel_limit_g"].as<double>();
        if (!(std::isfinite(limit_g) && limit_g > 0.0)) {
          result.status = Status::Failure(named + ".accel_limit_g: expected a finite value > 0, got " + DescribeValue(limit_g));
          return result;
        }
        const double limit_mps2 = limit_g * kStandardGravity_mps2;
        if (!std::isfinite(limit_mps2)) {  // 1e308 g is finite, its value in m/s^2 is not
          result.status = Status::Failure(named + ".accel_limit_g: expected a value whose m/s^2 is finite, got " +
                                          DescribeValue(limit_g));
          return result;
        }
        mode.limits.push_back({RideCriterion::kPeak, limit_mps2});
      }
      if (const YAML::Node limits = entry["limits"]) {
        if (!limits.IsMap() || limits.size() == 0) {
          result.status = Status::Failure(named + ".limits: expected a map of criterion to limit");
          return result;
        }
        for (const auto& item : limits) {
          const std::string key = item.first.as<std::string>("");
          RideCriterion criterion;
          if (!ParseCriterionKey(key, &criterion)) {
            std::string known;
            for (const RideCriterion c : AllRideCriteria()) known += (known.empty() ? "" : ", ") + std::string(CriterionKey(c));
            result.status = Status::Failure(named + ".limits." + key + ": unknown criterion (expected one of " + known + ")");
            return result;
          }
          if (!item.second.IsScalar()) {
            result.status = Status::Failure(named + ".limits." + key + ": expected a number");
            return result;
          }
          const double limit = item.second.as<double>();
          if (!(std::isfinite(limit) && limit > 0.0)) {
            result.status = Status::Failure(named + ".limits." + key + ": expected a finite value > 0, got " + DescribeValue(limit));
            return result;
          }
          for (const CriterionLimit& given : mode.limits) {
            if (given.criterion == criterion) {
              result.status = Status::Failure(named + ".limits." + key + ": limited twice" +
                                              (criterion == RideCriterion::kPeak ? " (accel_limit_g is the same limit)" : ""));
              return result;
            }
          }
          mode.limits.push_back({criterion, limit});
        }
      }
      if (mode.limits.empty()) {
        result.status = Status::Failure(named + ": no limit (expected accel_limit_g or limits)");
        return result;
      }
      for (const CriterionLimit& limit : mode.limits) {
        if (limit.criterion == RideCriterion::kPeak) mode.accel_limit_mps2 = limit.limit;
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

std::vector<CriterionLimit> ModeLimits(const OperationMode& mode) {
  if (!mode.limits.empty()) return mode.limits;
  return {CriterionLimit{RideCriterion::kPeak, mode.accel_limit_mps2}};
}

int RideScaleExponent(RideCriterion criterion) {
  switch (criterion) {
    case RideCriterion::kAbsorbedPower:
      return 2;
    case RideCriterion::kCrestFactor:
      return 0;
    default:
      return 1;
  }
}

OperationMode ScaledForRide(const OperationMode& mode, double ride_scale) {
  Require(std::isfinite(ride_scale) && ride_scale > 0.0, "ScaledForRide ride_scale", "a finite value > 0", ride_scale);
  OperationMode scaled = mode;
  scaled.accel_limit_mps2 = mode.accel_limit_mps2 / ride_scale;
  for (CriterionLimit& limit : scaled.limits) limit.limit /= std::pow(ride_scale, RideScaleExponent(limit.criterion));
  return scaled;
}

std::string DescribeLimits(const std::vector<CriterionLimit>& limits) {
  std::string text;
  for (const CriterionLimit& limit : limits) {
    text += (text.empty() ? "" : ", ") + std::string(CriterionKey(limit.criterion)) + " <= " + DescribeValue(limit.limit);
  }
  return text;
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
