// The arbiter's whole pipeline, free of ROS: a height grid, the planned path and the vehicle's position
// in, every mode's decision out (track extraction -> road assessment -> per-mode speed with its braking
// envelope). The node, the bag replay test, the pipeline benchmark and `tsa decide` all decide through
// it; the node only converts messages and schedules.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/database/accel_database.h"
#include "terrain_speed_arbiter/core/decision/fail_safe_supervisor.h"
#include "terrain_speed_arbiter/core/decision/operation_modes.h"
#include "terrain_speed_arbiter/core/decision/speed_decision.h"
#include "terrain_speed_arbiter/core/dynamics/simulator.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"
#include "terrain_speed_arbiter/core/terrain/height_grid.h"
#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

namespace tsa {

/// Everything the arbiter is configured with, each part with its own defaults and IsValid.
struct ArbiterOptions {
  /// Distance between the left and right wheel tracks [m]: 0 takes the vehicle's (its left and right
  /// arm pivots, as the database builder does); a value > 0 overrides it (Arbiter::Load warns when it
  /// differs from the vehicle's by more than 1 mm). It sets tracks.track_width_m and
  /// decision.features.track_width_m, whose own values are not used.
  double track_width_m = 0.0;
  /// Preview length, sample spacing, gap filling; behind_vehicle_m is set by the Arbiter to the reach of
  /// the vehicle's rear wheels: its rear axle behind the reference point, a wheel diameter and a
  /// feature's half length (decision.stretches.feature_half_length_m).
  TrackExtractionOptions tracks;
  SpeedDecisionOptions decision;   ///< verification, time budget, unknown-terrain speed, braking
  FailSafeOptions fail_safe;       ///< input timeouts, fallback speed, hold and rise of the limit

  bool IsValid(std::string* why) const;
};

/// The files an arbiter is loaded from.
struct ArbiterFiles {
  std::string vehicle_file;   ///< vehicle YAML
  std::string database_file;  ///< acceleration database YAML, built for this vehicle
  std::string modes_file;     ///< operation modes YAML
  bool allow_other_vehicle = false;  ///< accept a database built for another vehicle (with a note)
};

class Arbiter;

/// Result of Arbiter::Load.
struct ArbiterLoadResult {
  /// Failure (naming the file or option) on invalid options, an unreadable or invalid vehicle or modes
  /// file: nothing can be decided or published per mode.
  Status status;
  /// The database's own outcome; a failed one leaves `arbiter` empty while `status` may be ok (the node
  /// then runs at its fallback speed, saying why).
  Status database;
  std::unique_ptr<Arbiter> arbiter;   ///< set when both are ok
  VehicleParams vehicle;              ///< when status.ok
  std::vector<OperationMode> modes;   ///< when status.ok
  std::vector<std::string> warnings;  ///< for the log: an overridden track width, lowered unknown-terrain speeds
};

/// One decision on a map.
struct ArbiterDecision {
  /// Failure when the tracks could not be extracted ("tracks: ..."): `decisions` is then empty.
  Status status;
  TrackExtractionResult tracks;  ///< the left and right profiles and where they lie
  SpeedDecisions decisions;      ///< the road and every mode, in the order of modes()
};

/// The loaded vehicle, database and modes with the options; immutable, so one may serve several threads,
/// each with its own DecisionWorkspace.
class Arbiter {
 public:
  /// Loads the files and checks the options. Never throws.
  static ArbiterLoadResult Load(const ArbiterFiles& files, const ArbiterOptions& options);

  /// From loaded parts. Throws std::invalid_argument on invalid options or modes, or an empty database.
  Arbiter(const VehicleParams& vehicle, AccelDatabase database, std::vector<OperationMode> modes,
          const ArbiterOptions& options);
  Arbiter(const Arbiter&) = delete;
  Arbiter& operator=(const Arbiter&) = delete;

  /// The tracks along `path_xy_m` (grid frame) ahead of the vehicle at `vehicle_xy_m`, their road and
  /// every mode (with the model check's `ride_scale`: SpeedDecider::Decide).
  ArbiterDecision Decide(const HeightGrid& grid, const std::vector<Eigen::Vector2d>& path_xy_m,
                         const Eigen::Vector2d& vehicle_xy_m, DecisionWorkspace* workspace, double ride_scale = 1.0) const;
  /// Every mode on profiles already extracted.
  SpeedDecisions DecideProfiles(const TrackProfiles& preview, DecisionWorkspace* workspace) const;

  /// The box of the grid Decide reads for this path and vehicle: a large map is converted over it only.
  TrackCorridorResult Corridor(const std::vector<Eigen::Vector2d>& path_xy_m, const Eigen::Vector2d& vehicle_xy_m) const;

  const ArbiterOptions& options() const { return options_; }
  double track_width_m() const { return options_.tracks.track_width_m; }
  const std::vector<OperationMode>& modes() const { return decider_->modes(); }
  const VehicleParams& vehicle() const { return model_->params(); }
  const AccelDatabase& database() const { return database_; }
  const SpeedDecider& decider() const { return *decider_; }

 private:
  ArbiterOptions options_;
  std::unique_ptr<VehicleModel> model_;
  std::unique_ptr<Simulator> simulator_;
  AccelDatabase database_;
  std::unique_ptr<SpeedDecider> decider_;
};

}  // namespace tsa
