#include "terrain_speed_arbiter/core/arbiter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/sha256.h"

namespace tsa {
namespace {

constexpr double kTrackWidthToleranceM = 1e-3;

// The options with the one track width in both places that use it.
ArbiterOptions WithTrackWidth(ArbiterOptions options, double track_width_m) {
  options.tracks.track_width_m = track_width_m;
  options.decision.features.track_width_m = track_width_m;
  return options;
}

}  // namespace

bool ArbiterOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(track_width_m) && track_width_m >= 0.0)) {
    return Invalid(why, "track_width_m: expected a finite value >= 0 (0: the vehicle's), got " + DescribeValue(track_width_m));
  }
  // The track width is checked where it is resolved (Arbiter): the sub-options' own may be anything.
  const ArbiterOptions resolved = WithTrackWidth(*this, track_width_m > 0.0 ? track_width_m : 1.0);
  std::string inner;
  if (!resolved.tracks.IsValid(&inner)) return Invalid(why, "tracks: " + inner);
  if (!resolved.decision.IsValid(&inner)) return Invalid(why, "decision: " + inner);
  if (!fail_safe.IsValid(&inner)) return Invalid(why, "fail_safe: " + inner);
  return true;
}

ArbiterLoadResult Arbiter::Load(const ArbiterFiles& files, const ArbiterOptions& options) {
  ArbiterLoadResult result;
  result.database = Status::Failure("not loaded");
  std::string why;
  if (!options.IsValid(&why)) {
    result.status = Status::Failure("options: " + why);
    return result;
  }
  const OperationModesResult modes = LoadOperationModes(files.modes_file);
  if (!modes.status.ok) {
    result.status = Status::Failure("modes_file: " + modes.status.reason);
    return result;
  }
  AccelDatabaseLoadOptions load;
  load.allow_other_vehicle = files.allow_other_vehicle;
  const VehicleParamsResult vehicle = LoadVehicleParams(files.vehicle_file);
  if (!vehicle.status.ok) {
    result.status = Status::Failure("vehicle_file: " + vehicle.status.reason);
    return result;
  }
  try {
    result.vehicle = vehicle.params;
    load.expected_vehicle_sha256 = CanonicalYamlSha256(YAML::LoadFile(files.vehicle_file));
    VehicleModel check(result.vehicle);  // the model's own checks, before anything else is built
  } catch (const std::exception& error) {
    result.status = Status::Failure(std::string("vehicle_file: ") + error.what());
    return result;
  }
  result.modes = modes.modes;
  result.status = Status::Ok();
  const double vehicle_track_m = VehicleTrackWidthM(result.vehicle);
  if (options.track_width_m > 0.0 && std::abs(options.track_width_m - vehicle_track_m) > kTrackWidthToleranceM) {
    result.warnings.push_back("track width " + DescribeValue(options.track_width_m) + " m overrides the vehicle's " +
                              DescribeValue(vehicle_track_m) + " m (its pivots), which its database was built with");
  }
  AccelDatabaseLoadResult database = LoadAccelDatabase(files.database_file, load);
  result.database = database.status;
  if (!database.status.ok) return result;
  try {
    result.arbiter = std::make_unique<Arbiter>(result.vehicle, std::move(database.database), modes.modes, options);
  } catch (const std::exception& error) {
    result.status = Status::Failure(error.what());
    return result;
  }
  for (const OperationMode& mode : result.modes) {
    std::string note;
    result.arbiter->decider().UnknownTerrainSpeedMps(mode, &note);
    if (!note.empty()) result.warnings.push_back(note);
  }
  return result;
}

Arbiter::Arbiter(const VehicleParams& vehicle, AccelDatabase database, std::vector<OperationMode> modes,
                 const ArbiterOptions& options)
    : options_(WithTrackWidth(options, options.track_width_m > 0.0 ? options.track_width_m : VehicleTrackWidthM(vehicle))),
      database_(std::move(database)) {
  RequireValid(options, "Arbiter options");
  model_ = std::make_unique<VehicleModel>(vehicle);
  simulator_ = std::make_unique<Simulator>(*model_, SimulatorOptions{});
  decider_ = std::make_unique<SpeedDecider>(*simulator_, database_, std::move(modes), options_.decision);
  // The preview begins under the vehicle: a bump the front wheels have crossed still limits the speed
  // until the rear wheels have. It holds a feature whole (its detectors see it, a feature's cause range
  // around it) while a rear tyre, a wheel diameter long over the ground, may touch it.
  const PassabilityLimits& reach = decider_->passability();
  options_.tracks.behind_vehicle_m = std::max(
      0.0, reach.rear_axle_behind_m + 2.0 * reach.wheel_radius_m + options_.decision.stretches.feature_half_length_m);
}

TrackCorridorResult Arbiter::Corridor(const std::vector<Eigen::Vector2d>& path_xy_m, const Eigen::Vector2d& vehicle_xy_m) const {
  return TrackCorridorBounds(path_xy_m, options_.tracks, &vehicle_xy_m);
}

ArbiterDecision Arbiter::Decide(const HeightGrid& grid, const std::vector<Eigen::Vector2d>& path_xy_m,
                                const Eigen::Vector2d& vehicle_xy_m, DecisionWorkspace* workspace, double ride_scale) const {
  ArbiterDecision decision;
  decision.tracks = ExtractTrackProfiles(grid, path_xy_m, options_.tracks, &vehicle_xy_m);
  if (!decision.tracks.status.ok) {
    decision.status = Status::Failure("tracks: " + decision.tracks.status.reason);
    return decision;
  }
  decision.decisions = decider_->Decide(decision.tracks.profiles, workspace, ride_scale);
  decision.decisions.road.hole_filled_samples = decision.tracks.hole_filled_samples;
  decision.status = Status::Ok();
  return decision;
}

SpeedDecisions Arbiter::DecideProfiles(const TrackProfiles& preview, DecisionWorkspace* workspace) const {
  return decider_->Decide(preview, workspace);
}

}  // namespace tsa
