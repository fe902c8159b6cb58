// Operation modes (Cho et al. 2009, Table 3): each a name, one or more ride limits (the paper's: the peak
// vertical chassis acceleration; any criterion of ride_criteria.h) and a speed cap, read from
// config/modes.yaml. Modes are data: adding one needs no code.
#pragma once

#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/dynamics/ride_criteria.h"

namespace tsa {

/// One limit of a mode: a criterion must stay at or below it.
struct CriterionLimit {
  RideCriterion criterion = RideCriterion::kPeak;
  double limit = 0.0;  ///< in the criterion's unit (the suffix of CriterionKey), finite > 0

  bool operator==(const CriterionLimit& other) const { return criterion == other.criterion && limit == other.limit; }
};

/// One operation mode. Its speed is the highest at which every limit holds.
struct OperationMode {
  std::string name;               ///< unique, non-empty, e.g. "patrol"
  std::string description;        ///< free text, e.g. "slow"
  /// Limit on max |vertical chassis acceleration| [m/s^2], > 0; 0 when the mode limits other criteria only.
  double accel_limit_mps2 = 0.0;
  double speed_cap_mps = 0.0;     ///< the mode's top speed [m/s], > 0
  /// Its limits, one per criterion, the first the mode's reference (ModeLimits). Empty: the peak limit
  /// accel_limit_mps2 alone.
  std::vector<CriterionLimit> limits;
};

/// The mode's limits: `limits`, or {peak, accel_limit_mps2} when empty.
std::vector<CriterionLimit> ModeLimits(const OperationMode& mode);
/// How a criterion grows when every acceleration of the ride grows by a factor k: as k^exponent. 1 for
/// the peak, the RMS, the Wk-weighted RMS and the VDV (linear in the acceleration); 2 for the absorbed
/// power (a mean square); 0 for the crest factor (a ratio of two of them).
int RideScaleExponent(RideCriterion criterion);
/// The mode a model whose accelerations are `ride_scale` times too small must keep, so that the vehicle
/// keeps `mode`'s limits: each limit divided by ride_scale^RideScaleExponent (the peak limit
/// accel_limit_mps2 with it). Throws std::invalid_argument unless ride_scale is finite and > 0.
OperationMode ScaledForRide(const OperationMode& mode, double ride_scale);
/// "a_max_mps2 <= 13.7, absorbed_power_w <= 6": for messages.
std::string DescribeLimits(const std::vector<CriterionLimit>& limits);

/// Result of reading a modes file.
struct OperationModesResult {
  Status status;                     ///< failure naming the entry and field on malformed input
  std::vector<OperationMode> modes;  ///< in file order; valid only when status.ok
};

/// Parses modes YAML: `modes:` a list of {name, description (optional), accel_limit_g (the peak limit,
/// > 0, in g = 9.80665 m/s^2), limits (a map of criterion key to its limit, > 0, in the key's unit),
/// speed_cap_mps (> 0)}; each mode has accel_limit_g or limits or both (not the peak twice); names
/// unique. Never throws on malformed content: the failure names the entry and field.
OperationModesResult ParseOperationModes(const std::string& yaml_text);
/// Reads and parses a modes file.
OperationModesResult LoadOperationModes(const std::string& path);
/// The mode named `name`, or nullptr.
const OperationMode* FindMode(const std::vector<OperationMode>& modes, const std::string& name);
/// "patrol, driving, attack, retreat": for messages that list the known modes.
std::string ModeNames(const std::vector<OperationMode>& modes);

}  // namespace tsa
