// The model check on driven ground: a vehicle (the 18-DOF simulator, the "truth") drives a random road at a
// varying speed while the check gets its positions, the previews ahead of it and a ride that is the truth's
// acceleration times a known scale, with noise and a bias. The check's estimate must find the scale.
#include "terrain_speed_arbiter/core/decision/driven_ride_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>
#include <string>

#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa {
namespace {

const std::string kVehicle = std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml";
constexpr double kFrontReachM = 2.5;  // generous: the reference vehicle's front axle and a wheel radius are under it

class DrivenRideCheckTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    params_ = new VehicleParams(LoadVehicleParams(kVehicle).params);
    model_ = new VehicleModel(*params_);
    simulator_ = new Simulator(*model_, SimulatorOptions{});
  }
  static void TearDownTestSuite() {
    delete simulator_;
    delete model_;
    delete params_;
  }

  struct Drive {
    double scale = 1.0;           // the vehicle's accelerations over the model's
    double noise_mps2 = 0.05;     // the IMU's white noise (standard deviation)
    double bias_mps2 = 0.0;       // and its bias
    double length_m = 200.0;
    double s0_micro_m3 = 256.0;
    double unknown_from_m = -1.0, unknown_to_m = -1.0;  // the previews do not know this ground
    double ride_gap_from_s = -1.0, ride_gap_to_s = -1.0;  // no ride samples then
    int preview_delay_steps = 0;  // a preview is handed over this many 1 ms steps after the pose it was made at
  };

  // Drives the road (speed 4 +- 1 m/s over 40 m) and returns every stretch the check closed.
  static std::vector<DrivenStretch> DriveRoad(const Drive& drive, DrivenRideCheck* check) {
    RoadGeneratorOptions road_options;
    road_options.length_m = drive.length_m;
    road_options.ds_m = 0.05;
    const TrackProfiles road = GenerateRandomRoad(RoadPsdModel::Paper(drive.s0_micro_m3), road_options, 42);
    SimulationWorkspace ws;
    SimulationSession truth(*simulator_, road, 4.0, &ws);
    EXPECT_TRUE(truth.running());
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, drive.noise_mps2);
    std::vector<DrivenStretch> stretches;
    struct Preview {
      TrackProfiles profiles;
      double vehicle_s_m, stamp_s;
    };
    std::deque<std::pair<long, Preview>> late;  // handed over at step .first
    const double dt = simulator_->options().newmark.time_step_s;
    long step = 0;
    double target = 4.0;
    while (truth.Step(target)) {
      ++step;
      const double t = step * dt;
      const double x = truth.state().q[0];
      target = 4.0 + std::sin(2.0 * 3.14159265358979 * x / 40.0);
      if (step % 10 != 0) continue;  // a 100 Hz IMU and pose
      check->AddPose(t, Eigen::Vector2d(x, 0.3));
      while (!late.empty() && late.front().first <= step) {  // previews whose decision has just finished
        check->AddPreview(late.front().second.profiles, late.front().second.vehicle_s_m, late.front().second.stamp_s);
        late.pop_front();
      }
      if (step % 100 == 0) {  // a 10 Hz preview, 30 m ahead of the vehicle
        TrackProfiles preview;
        preview.ds_m = road.ds_m;
        preview.s_start_m = std::max(road.s_start_m, std::floor((x - 2.0) / road.ds_m) * road.ds_m);
        for (double s = preview.s_start_m; s < x + 30.0 && s <= road.s_m(road.size() - 1); s += road.ds_m) {
          const std::size_t i = static_cast<std::size_t>(std::lround((s - road.s_start_m) / road.ds_m));
          const bool unknown = s >= drive.unknown_from_m && s < drive.unknown_to_m;
          preview.z_left_m.push_back(unknown ? std::nan("") : road.z_left_m[i]);
          preview.z_right_m.push_back(unknown ? std::nan("") : road.z_right_m[i]);
        }
        late.push_back({step + drive.preview_delay_steps, Preview{preview, x, t}});
      }
      if (t >= drive.ride_gap_from_s && t < drive.ride_gap_to_s) continue;
      const double ride = drive.scale * truth.vertical_accel_mps2() + drive.bias_mps2 + noise(rng);
      for (DrivenStretch& s : check->AddRide(t, ride)) stretches.push_back(std::move(s));
    }
    EXPECT_TRUE(truth.Result().status.ok);
    return stretches;
  }

  static VehicleParams* params_;
  static VehicleModel* model_;
  static Simulator* simulator_;
};
VehicleParams* DrivenRideCheckTest::params_ = nullptr;
VehicleModel* DrivenRideCheckTest::model_ = nullptr;
Simulator* DrivenRideCheckTest::simulator_ = nullptr;

// As modelled, every checked stretch reads within a few per cent of its prediction and the estimate stays
// at 1; 30 % rougher, the estimate reaches 1.3 +- 0.1 within 15 stretches (150 m) and the scale follows.
TEST_F(DrivenRideCheckTest, TheEstimateFindsTheVehiclesScale) {
  for (const double scale : {1.0, 1.3}) {
    DrivenRideCheck check(*simulator_, kFrontReachM);
    Drive drive;
    drive.scale = scale;
    drive.bias_mps2 = 0.05;
    drive.preview_delay_steps = 150;  // each decision takes 0.15 s: its preview lands where the vehicle was
    const std::vector<DrivenStretch> stretches = DriveRoad(drive, &check);
    int checked = 0, first_within = -1;
    for (const DrivenStretch& s : stretches) {
      if (!s.status.ok) continue;
      ++checked;
      EXPECT_NEAR(s.sample.measured / s.sample.predicted, scale, 0.12 * scale)
          << "stretch " << s.sample.s_start_m << " .. " << s.sample.s_end_m << " at " << s.sample.speed_mps << " m/s";
      EXPECT_GT(s.sample.speed_mps, 2.9);
      EXPECT_LT(s.sample.speed_mps, 5.1);
      if (first_within < 0 && std::abs(s.estimate.ratio - scale) <= 0.1) first_within = checked;
      if (scale == 1.0) EXPECT_NEAR(s.estimate.ratio, 1.0, 0.05);
    }
    // 200 m of road: the first stretch starts where the vehicle does; the last may lack its run-out.
    EXPECT_GE(checked, 17) << "scale " << scale;
    ASSERT_GT(first_within, 0) << "scale " << scale;
    EXPECT_LE(first_within, 15) << "scale " << scale;
    const ModelCheckEstimate& end = check.estimator().estimate();
    EXPECT_NEAR(end.ratio, scale, scale == 1.0 ? 0.05 : 0.1);
    EXPECT_LE(end.lower, scale + 0.02);
    EXPECT_GE(end.upper, scale - 0.02);
    if (scale == 1.3) {
      EXPECT_GT(end.scale, 1.2);
    } else {
      EXPECT_LT(end.scale, 1.05);
      EXPECT_FALSE(end.warn);
    }
  }
}

// The other ride criteria, compared the same way: a vehicle whose accelerations are 1.3 x the model's reads
// 1.3 x its RMS, Wk-weighted RMS and VDV and 1.69 x its absorbed power; its crest factor is the model's.
TEST_F(DrivenRideCheckTest, EveryCriterionGrowsAsTheRideDoes) {
  DrivenRideOptions options;
  options.criteria = {RideCriterion::kRms, RideCriterion::kWkRms, RideCriterion::kVdv, RideCriterion::kAbsorbedPower,
                      RideCriterion::kCrestFactor};
  DrivenRideCheck check(*simulator_, kFrontReachM, options);
  ASSERT_EQ(check.criteria().size(), 6u);
  Drive drive;
  drive.scale = 1.3;
  const std::vector<DrivenStretch> stretches = DriveRoad(drive, &check);
  const double expected[] = {1.3, 1.3, 1.3, 1.3, 1.69, 1.0};
  const double per_stretch[] = {0.15, 0.15, 0.15, 0.15, 0.15, 0.25};  // a ratio of two: the crest factor spreads more
  int checked = 0;
  for (const DrivenStretch& s : stretches) {
    if (!s.status.ok) continue;
    ++checked;
    ASSERT_EQ(s.criteria.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_EQ(s.criteria[i].criterion, check.criteria()[i]);
      EXPECT_GT(s.criteria[i].predicted, 0.0) << CriterionKey(s.criteria[i].criterion);
      EXPECT_NEAR(s.criteria[i].measured / s.criteria[i].predicted, expected[i], per_stretch[i] * expected[i])
          << CriterionKey(s.criteria[i].criterion) << " on stretch " << s.sample.s_start_m;
    }
    EXPECT_EQ(s.criteria[0].measured, s.sample.measured);
  }
  EXPECT_GE(checked, 17);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(check.estimate(i).ratio, expected[i], 0.06 * expected[i]) << CriterionKey(check.criteria()[i]);
  }
  DrivenRideOptions twice;
  twice.criteria = {RideCriterion::kRms, RideCriterion::kRms};
  EXPECT_THROW(DrivenRideCheck(*simulator_, kFrontReachM, twice), std::invalid_argument);
}

// Ground the previews never knew, and a stretch without ride samples, are not checked: they say why and
// leave the estimate as it stood.
TEST_F(DrivenRideCheckTest, UnknownGroundOrAGapInTheRideLeavesTheStretchUnchecked) {
  DrivenRideCheck check(*simulator_, kFrontReachM);
  Drive drive;
  drive.length_m = 120.0;
  drive.unknown_from_m = 40.0;
  drive.unknown_to_m = 41.0;
  drive.ride_gap_from_s = 20.0;  // about 80 m
  drive.ride_gap_to_s = 20.5;
  const std::vector<DrivenStretch> stretches = DriveRoad(drive, &check);
  bool saw_ground = false, saw_gap = false;
  double ratio_before = 1.0;
  for (const DrivenStretch& s : stretches) {
    if (s.status.ok) {
      ratio_before = s.estimate.ratio;
      continue;
    }
    EXPECT_EQ(s.estimate.ratio, ratio_before);
    if (s.status.reason.find("ground not previewed") != std::string::npos) saw_ground = true;
    if (s.status.reason.find("ride samples missing") != std::string::npos) saw_gap = true;
  }
  EXPECT_TRUE(saw_ground);
  EXPECT_TRUE(saw_gap);
  EXPECT_GE(check.unchecked_stretches(), 3);  // the hole is under the run-in of one stretch and in another
}

// A vehicle that stops, a pose that jumps, and non-finite input: no stretch is checked across them.
TEST_F(DrivenRideCheckTest, AStopOrAJumpIsNotCheckedAndBadInputIsIgnored) {
  DrivenRideCheck check(*simulator_, kFrontReachM);
  TrackProfiles flat;
  flat.ds_m = 0.05;
  flat.z_left_m.assign(2000, 0.0);
  flat.z_right_m.assign(2000, 0.0);
  std::vector<DrivenStretch> stretches;
  double x = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const double t = 0.01 * i;
    const bool stopped = t >= 5.0 && t < 8.0;
    if (!stopped) x += 0.04;  // 4 m/s
    check.AddPose(t, Eigen::Vector2d(x, 0.0));
    if (i % 10 == 0) check.AddPreview(flat, x, t);
    for (DrivenStretch& s : check.AddRide(t, 0.0)) stretches.push_back(std::move(s));
    check.AddRide(t + 0.001, std::nan(""));
  }
  ASSERT_FALSE(stretches.empty());
  bool saw_stop = false;
  for (const DrivenStretch& s : stretches) {
    if (!s.status.ok && s.status.reason.find("below min_speed_mps") != std::string::npos) saw_stop = true;
  }
  EXPECT_TRUE(saw_stop);
  // On flat ground the prediction is ~0: too smooth to compare, never a ratio of noise.
  for (const DrivenStretch& s : stretches) {
    EXPECT_FALSE(s.status.ok);
    EXPECT_EQ(s.estimate.stretches, 0);
  }

  const double odometer = check.odometer_m();
  check.AddPose(31.0, Eigen::Vector2d(x + 50.0, 0.0));  // a jump: the odometer does not take it
  EXPECT_EQ(check.odometer_m(), odometer);
  check.AddPose(31.01, Eigen::Vector2d(std::nan(""), 0.0));
  EXPECT_EQ(check.odometer_m(), odometer);

  DrivenRideOptions bad;
  bad.stretch_length_m = 0.0;
  EXPECT_THROW(DrivenRideCheck(*simulator_, kFrontReachM, bad), std::invalid_argument);
  EXPECT_THROW(DrivenRideCheck(*simulator_, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
