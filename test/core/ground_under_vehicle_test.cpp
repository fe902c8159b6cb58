// The ground under the vehicle: a bump the front wheels have crossed is still ahead of the middle and rear
// wheels. The preview begins behind the vehicle's reference point, as far as its rear wheels reach and the
// map knows the ground there, and the speed decided holds the bump's answer until the rear wheels are over.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/arbiter.h"
#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

namespace tsa {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// z = 0.1 x on 0.1 m cells over x in [x_min, 40], y in [-5, 5]; cells with x in [unknown_from, unknown_to) unknown.
HeightGrid SlopeGrid(double x_min_m, double unknown_from_m = kNaN, double unknown_to_m = kNaN) {
  const double resolution_m = 0.1;
  const int nx = static_cast<int>(std::lround((40.0 - x_min_m) / resolution_m));
  HeightGrid grid("map", x_min_m, -5.0, resolution_m, nx, 100);
  for (int iy = 0; iy < grid.size_y(); ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const double x = grid.CellCenterX(ix);
      const bool unknown = x >= unknown_from_m && x < unknown_to_m;
      grid.set_height(ix, iy, unknown ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(0.1 * x));
    }
  }
  return grid;
}

// A planner's path: it begins at the vehicle (x = 0) and runs along +x.
std::vector<Eigen::Vector2d> PathFromTheVehicle() {
  std::vector<Eigen::Vector2d> path;
  for (double x = 0.0; x <= 35.0 + 1e-9; x += 0.5) path.emplace_back(x, 0.0);
  return path;
}

TrackExtractionOptions Options(double behind_m) {
  TrackExtractionOptions options;
  options.ds_m = 0.05;
  options.behind_vehicle_m = behind_m;
  return options;
}

TEST(GroundUnderTheVehicle, TheProfileBeginsBehindTheVehicleOnThePathContinuedBack) {
  const HeightGrid grid = SlopeGrid(-5.0);
  const Eigen::Vector2d vehicle(0.0, 0.0);
  const TrackExtractionResult ahead = ExtractTrackProfiles(grid, PathFromTheVehicle(), Options(0.0), &vehicle);
  const TrackExtractionResult both = ExtractTrackProfiles(grid, PathFromTheVehicle(), Options(1.47), &vehicle);
  ASSERT_TRUE(ahead.status.ok && both.status.ok) << ahead.status.reason << both.status.reason;
  EXPECT_EQ(ahead.profiles.behind_vehicle_m, 0.0);
  // 29 samples of 0.05 m behind (1.45 m, the lattice within 1.47 m), then the preview ahead unchanged.
  EXPECT_NEAR(both.profiles.behind_vehicle_m, 1.45, 1e-9);
  EXPECT_NEAR(both.profiles.s_start_m, -1.45, 1e-9);
  ASSERT_EQ(both.profiles.size(), ahead.profiles.size() + 29);
  for (std::size_t i = 0; i < ahead.profiles.size(); ++i) {
    EXPECT_EQ(both.profiles.z_left_m[i + 29], ahead.profiles.z_left_m[i]);
    EXPECT_EQ(both.profiles.z_right_m[i + 29], ahead.profiles.z_right_m[i]);
  }
  // Behind the path's start the tracks lie on its first segment continued straight back.
  for (std::size_t i = 0; i < 29; ++i) {
    const double s = both.profiles.s_m(i);
    EXPECT_NEAR(both.left_xy_m[i].x(), s, 1e-9);
    EXPECT_NEAR(both.left_xy_m[i].y(), 0.8, 1e-9);
    EXPECT_NEAR(both.right_xy_m[i].y(), -0.8, 1e-9);
    EXPECT_NEAR(both.profiles.z_left_m[i], 0.1 * s, 1e-6);
  }
  EXPECT_EQ(both.profiles.Inconsistency(), "");
  // The corridor a map producer converts holds them.
  const TrackCorridorResult corridor = TrackCorridorBounds(PathFromTheVehicle(), Options(1.47), &vehicle);
  ASSERT_TRUE(corridor.status.ok);
  EXPECT_LE(corridor.bounds.min_x_m, both.left_xy_m.front().x());
}

TEST(GroundUnderTheVehicle, AMapThatDoesNotKnowTheGroundThereGivesThePreviewFromTheVehicle) {
  const Eigen::Vector2d vehicle(0.0, 0.0);
  // The map begins at the vehicle: nothing behind it.
  const TrackExtractionResult from_vehicle = ExtractTrackProfiles(SlopeGrid(-0.02), PathFromTheVehicle(), Options(1.5), &vehicle);
  ASSERT_TRUE(from_vehicle.status.ok) << from_vehicle.status.reason;
  EXPECT_EQ(from_vehicle.profiles.behind_vehicle_m, 0.0);
  EXPECT_NEAR(from_vehicle.profiles.s_start_m, 0.0, 1e-9);
  EXPECT_EQ(from_vehicle.valid_fraction, 1.0);
  // Unknown cells 1 m behind: the profile begins after them, known throughout.
  const TrackExtractionResult cut = ExtractTrackProfiles(SlopeGrid(-5.0, -1.1, -0.9), PathFromTheVehicle(), Options(1.5), &vehicle);
  ASSERT_TRUE(cut.status.ok) << cut.status.reason;
  EXPECT_GT(cut.profiles.behind_vehicle_m, 0.5);
  EXPECT_LT(cut.profiles.behind_vehicle_m, 0.9);
  EXPECT_EQ(cut.valid_fraction, 1.0);
}

TEST(GroundUnderTheVehicle, ANegativeReachIsRefused) {
  std::string why;
  EXPECT_FALSE(Options(-0.1).IsValid(&why));
  EXPECT_NE(why.find("behind_vehicle_m"), std::string::npos) << why;
  EXPECT_FALSE(Options(std::numeric_limits<double>::infinity()).IsValid(&why));
  TrackProfiles profiles;
  profiles.ds_m = 0.1;
  profiles.z_left_m = profiles.z_right_m = {0.0, 0.0, 0.0};
  profiles.behind_vehicle_m = 0.5;  // beyond its 0.2 m of samples
  EXPECT_NE(profiles.Inconsistency().find("behind_vehicle_m"), std::string::npos);
}

std::unique_ptr<Arbiter> ReferenceArbiter() {
  const std::string config = std::string(TSA_SOURCE_DIR) + "/config/";
  ArbiterFiles files;
  files.vehicle_file = config + "vehicle_666.yaml";
  files.database_file = config + "accel_db_vehicle_666.yaml";
  files.modes_file = config + "modes.yaml";
  ArbiterLoadResult loaded = Arbiter::Load(files, ArbiterOptions{});
  EXPECT_TRUE(loaded.arbiter) << loaded.status.reason << loaded.database.reason;
  return std::move(loaded.arbiter);
}

// Flat ground on 0.05 m cells over x in [-10, 50] with a 0.12 m cosine bump 0.6 m long across the road at bump_x_m.
HeightGrid BumpGrid(double bump_x_m) {
  HeightGrid grid("map", -10.0, -3.0, 0.05, 1200, 120);
  for (int iy = 0; iy < grid.size_y(); ++iy) {
    for (int ix = 0; ix < grid.size_x(); ++ix) {
      const double u = (grid.CellCenterX(ix) - bump_x_m) / 0.6;
      const double z = u >= 0.0 && u <= 1.0 ? 0.06 * (1.0 - std::cos(2.0 * 3.14159265358979323846 * u)) : 0.0;
      grid.set_height(ix, iy, static_cast<float>(z));
    }
  }
  return grid;
}

TEST(GroundUnderTheVehicle, TheArbiterHoldsABumpsSpeedUntilTheRearWheelsHaveCrossedIt) {
  const std::unique_ptr<Arbiter> arbiter = ReferenceArbiter();
  ASSERT_NE(arbiter, nullptr);
  // The reach: the rear axle behind the reference point (the chassis centre of mass), a wheel diameter and
  // a feature's half length.
  const PassabilityLimits& vehicle = arbiter->decider().passability();
  EXPECT_GT(vehicle.rear_axle_behind_m, 0.9);
  EXPECT_DOUBLE_EQ(arbiter->options().tracks.behind_vehicle_m,
                   vehicle.rear_axle_behind_m + 2.0 * vehicle.wheel_radius_m + arbiter->options().decision.stretches.feature_half_length_m);
  const auto patrol_speed = [&](const HeightGrid& grid, double vehicle_x_m) {
    DecisionWorkspace workspace(DecisionClock::Modelled());
    const ArbiterDecision decided = arbiter->Decide(grid, PathFromTheVehicle(), Eigen::Vector2d(vehicle_x_m, 0.0), &workspace);
    EXPECT_TRUE(decided.status.ok) << decided.status.reason;
    EXPECT_NEAR(decided.decisions.road.behind_vehicle_m, arbiter->options().tracks.behind_vehicle_m, 0.05);
    for (const ModeDecision& mode : decided.decisions.modes) {
      if (mode.mode == "patrol") return mode.max_speed_mps;
    }
    ADD_FAILURE() << "no patrol mode";
    return kNaN;
  };
  const double flat_mps = patrol_speed(BumpGrid(100.0), 5.0);
  const double approaching_mps = patrol_speed(BumpGrid(7.0), 5.0);  // 2 m ahead of the reference point
  EXPECT_LT(approaching_mps, flat_mps - 0.5);
  // The bump between the middle and the rear wheels (its crest 0.4 m behind the reference point, the rear
  // axle about 1.06 m behind it): the front wheels have crossed it, the rear ones have not.
  EXPECT_LE(patrol_speed(BumpGrid(4.3), 5.0), approaching_mps + 0.1);
  // Under the rear wheels (their axles 1.06 m behind the reference point, on the crest).
  EXPECT_LE(patrol_speed(BumpGrid(3.64), 5.0), approaching_mps + 0.1);
  // Once the rear wheels have left it, the road's speed again.
  EXPECT_NEAR(patrol_speed(BumpGrid(1.5), 5.0), flat_mps, 1e-9);
}

}  // namespace
}  // namespace tsa
