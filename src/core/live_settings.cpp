#include "terrain_speed_arbiter/core/live_settings.h"

#include <cmath>

#include <yaml-cpp/yaml.h>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/units.h"

namespace tsa {
namespace {

// Numbers as the settings read back (DescribeValue's 10 digits).
std::string Number(double value) { return DescribeValue(value); }

bool FinitePositive(double value) { return std::isfinite(value) && value > 0.0; }

// `value` unless it reads as `standing` does (DescribeModeLimits' 10 digits): the settings read back
// unchanged keep the exact value that stands.
double Changed(double value, double standing) { return Number(value) == Number(standing) ? standing : value; }

// Applies one mode's changes (`entry`, a YAML map) to `mode`; false with `why` on anything malformed.
bool ApplyModeChange(const YAML::Node& entry, OperationMode* mode, std::string* why) {
  const std::string named = "mode_limits." + mode->name;
  if (!entry.IsMap()) return Invalid(why, named + ": expected a map of accel_limit_g, limits, speed_cap_mps");
  for (const auto& item : entry) {
    const std::string key = item.first.as<std::string>("");
    if (key == "accel_limit_g" || key == "speed_cap_mps") {
      if (!item.second.IsScalar()) return Invalid(why, named + "." + key + ": expected a number");
      const double value = item.second.as<double>();
      if (!FinitePositive(value)) return Invalid(why, named + "." + key + ": expected a finite value > 0, got " + Number(value));
      if (key == "speed_cap_mps") {
        mode->speed_cap_mps = Changed(value, mode->speed_cap_mps);
        continue;
      }
      bool found = false;
      for (CriterionLimit& limit : mode->limits) {
        if (limit.criterion == RideCriterion::kPeak) {
          limit.limit = Changed(value * kStandardGravity_mps2, limit.limit);
          found = true;
        }
      }
      if (!found && !mode->limits.empty()) return Invalid(why, named + ".accel_limit_g: the mode has no peak limit to change");
      mode->accel_limit_mps2 = Changed(value * kStandardGravity_mps2, mode->accel_limit_mps2);
    } else if (key == "limits") {
      if (!item.second.IsMap()) return Invalid(why, named + ".limits: expected a map of criterion to limit");
      for (const auto& limit_item : item.second) {
        const std::string criterion_key = limit_item.first.as<std::string>("");
        RideCriterion criterion;
        if (!ParseCriterionKey(criterion_key, &criterion)) return Invalid(why, named + ".limits." + criterion_key + ": unknown criterion");
        if (!limit_item.second.IsScalar()) return Invalid(why, named + ".limits." + criterion_key + ": expected a number");
        const double value = limit_item.second.as<double>();
        if (!FinitePositive(value)) {
          return Invalid(why, named + ".limits." + criterion_key + ": expected a finite value > 0, got " + Number(value));
        }
        std::vector<CriterionLimit> limits = ModeLimits(*mode);
        bool found = false;
        for (CriterionLimit& limit : limits) {
          if (limit.criterion == criterion) {
            limit.limit = Changed(value, limit.limit);
            found = true;
          }
        }
        if (!found) return Invalid(why, named + ".limits." + criterion_key + ": the mode does not limit it (a limit cannot be added)");
        mode->limits = limits;
        if (criterion == RideCriterion::kPeak) mode->accel_limit_mps2 = Changed(value, mode->accel_limit_mps2);
      }
    } else {
      return Invalid(why, named + "." + key + ": unknown field (expected accel_limit_g, limits, speed_cap_mps)");
    }
  }
  return true;
}

}  // namespace

std::string DescribeModeLimits(const std::vector<OperationMode>& modes) {
  std::string text = "{";
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const OperationMode& mode = modes[m];
    text += (m > 0 ? ", " : "") + mode.name + ": {";
    if (mode.limits.empty()) {
      text += "accel_limit_g: " + Number(mode.accel_limit_mps2 / kStandardGravity_mps2);
    } else {
      text += "limits: {";
      for (std::size_t i = 0; i < mode.limits.size(); ++i) {
        text += (i > 0 ? ", " : "") + std::string(CriterionKey(mode.limits[i].criterion)) + ": " + Number(mode.limits[i].limit);
      }
      text += "}";
    }
    text += ", speed_cap_mps: " + Number(mode.speed_cap_mps) + "}";
  }
  return text + "}";
}

LiveSettings CurrentSettings(const LiveConfiguration& current) {
  LiveSettings settings;
  settings.active_mode = current.active_mode;
  settings.mode_limits = DescribeModeLimits(current.modes);
  settings.preview_length_m = current.options.tracks.preview_length_m;
  settings.verification = current.options.decision.verify;
  settings.time_budget_s = current.options.decision.decision_budget_s;
  settings.fallback_speed_mps = current.options.fail_safe.fallback_speed_mps;
  settings.unknown_terrain_speed_mps = current.options.decision.unknown_terrain_speed_mps;
  settings.hold_time_s = current.options.fail_safe.governor.hold_time_s;
  settings.rise_rate_mps2 = current.options.fail_safe.governor.rise_rate_mps2;
  return settings;
}

LiveChange ApplyLiveSettings(const LiveConfiguration& current, const LiveSettings& settings) {
  LiveChange change;
  LiveConfiguration next = current;
  std::string why;
  const auto refuse = [&change](const std::string& reason) {
    change.status = Status::Failure(reason);
    return change;
  };
  // The modes.
  if (!settings.mode_limits.empty()) {
    YAML::Node root;
    try {
      root = YAML::Load(settings.mode_limits);
    } catch (const YAML::Exception& error) {
      return refuse(std::string("mode_limits: malformed YAML: ") + error.what());
    }
    if (!root.IsNull() && !root.IsMap()) return refuse("mode_limits: expected a map of mode name to its changes");
    try {
      for (const auto& item : root) {
        const std::string name = item.first.as<std::string>("");
        OperationMode* mode = nullptr;
        for (OperationMode& m : next.modes) {
          if (m.name == name) mode = &m;
        }
        if (mode == nullptr) return refuse("mode_limits." + name + ": no such mode (known: " + ModeNames(next.modes) + ")");
        if (!ApplyModeChange(item.second, mode, &why)) return refuse(why);
      }
    } catch (const YAML::Exception& error) {
      return refuse(std::string("mode_limits: ") + error.what());
    }
  }
  if (FindMode(next.modes, settings.active_mode) == nullptr) {
    return refuse("active_mode: '" + settings.active_mode + "' is not one of " + ModeNames(next.modes));
  }
  next.active_mode = settings.active_mode;
  // The options, checked as at start.
  const std::pair<const char*, double> positives[] = {{"preview_length", settings.preview_length_m},
                                                      {"time_budget", settings.time_budget_s},
                                                      {"rise_rate", settings.rise_rate_mps2}};
  for (const auto& [name, value] : positives) {
    if (!FinitePositive(value)) return refuse(std::string(name) + ": expected a finite value > 0, got " + Number(value));
  }
  const std::pair<const char*, double> non_negatives[] = {{"fallback_speed", settings.fallback_speed_mps},
                                                          {"unknown_terrain_speed", settings.unknown_terrain_speed_mps},
                                                          {"hold_time", settings.hold_time_s}};
  for (const auto& [name, value] : non_negatives) {
    if (!(std::isfinite(value) && value >= 0.0)) return refuse(std::string(name) + ": expected a finite value >= 0, got " + Number(value));
  }
  next.options.tracks.preview_length_m = settings.preview_length_m;
  next.options.decision.verify = settings.verification;
  next.options.decision.decision_budget_s = settings.time_budget_s;
  next.options.decision.unknown_terrain_speed_mps = settings.unknown_terrain_speed_mps;
  next.options.fail_safe.fallback_speed_mps = settings.fallback_speed_mps;
  next.options.fail_safe.governor.hold_time_s = settings.hold_time_s;
  next.options.fail_safe.governor.rise_rate_mps2 = settings.rise_rate_mps2;
  if (!next.options.IsValid(&why)) return refuse(why);
  change.arbiter_changed = DescribeModeLimits(next.modes) != DescribeModeLimits(current.modes) ||
                           next.options.tracks.preview_length_m != current.options.tracks.preview_length_m ||
                           next.options.decision.verify != current.options.decision.verify ||
                           next.options.decision.decision_budget_s != current.options.decision.decision_budget_s ||
                           next.options.decision.unknown_terrain_speed_mps != current.options.decision.unknown_terrain_speed_mps;
  change.next = std::move(next);
  change.status = Status::Ok();
  return change;
}

}  // namespace tsa
