#include "terrain_speed_arbiter/core/roughness/features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TrackProfiles Flat(std::size_t n, double ds) {
  TrackProfiles p;
  p.ds_m = ds;
  p.z_left_m.assign(n, 0.0);
  p.z_right_m.assign(n, 0.0);
  return p;
}

BumpRoadOptions Bump(BumpShape shape, double height, double length) {
  BumpRoadOptions options;
  options.shape = shape;
  options.height_m = height;
  options.length_m = length;
  options.run_in_m = 10.0;
  options.run_out_m = 10.0;
  return options;
}

TEST(RoadFeatures, CosineBumpReadsItsHeightAtItsPlace) {
  const RoadFeatures f = ExtractRoadFeatures(GenerateBumpRoad(Bump(BumpShape::kCosine, 0.2, 0.5)));
  ASSERT_TRUE(f.status.ok) << f.status.reason;
  EXPECT_NEAR(f.max_bump_m, 0.2, 1e-9);
  EXPECT_NEAR(f.max_step_m, 0.2, 1e-9);
  EXPECT_NEAR(f.max_step_s_m, 10.25, 0.051);
  EXPECT_EQ(f.max_pothole_m, 0.0);
  ASSERT_EQ(f.features.size(), 2u);  // one bump per track, its flanks are not steps
  for (const RoadFeature& feature : f.features) {
    EXPECT_EQ(feature.kind, RoadFeatureKind::kBump);
    EXPECT_NEAR(feature.s_m, 10.25, 0.051);
    EXPECT_NEAR(feature.height_m, 0.2, 1e-9);
  }
  EXPECT_EQ(f.features[0].track + f.features[1].track, 1);
  EXPECT_EQ(f.max_cross_slope_rad, 0.0);
}

TEST(RoadFeatures, HalfRoundBumpOnOneTrack) {
  BumpRoadOptions options = Bump(BumpShape::kHalfRound, 0.25, 0.5);
  options.tracks = BumpTracks::kRight;
  const RoadFeatures f = ExtractRoadFeatures(GenerateBumpRoad(options));
  ASSERT_TRUE(f.status.ok);
  EXPECT_NEAR(f.max_bump_m, 0.25, 1e-9);
  ASSERT_EQ(f.features.size(), 1u);
  EXPECT_EQ(f.features[0].track, 1);
  EXPECT_GT(f.max_cross_slope_rad, 0.0);
}

TEST(RoadFeatures, StepReadsItsHeightAndDirection) {
  const RoadFeatures up = ExtractRoadFeatures(GenerateBumpRoad(Bump(BumpShape::kStep, 0.15, 1.0)));
  ASSERT_TRUE(up.status.ok);
  EXPECT_NEAR(up.max_level_step_m, 0.15, 1e-9);
  EXPECT_NEAR(up.max_step_m, 0.15, 1e-9);
  EXPECT_NEAR(up.max_step_s_m, 10.0, 0.1 + 0.051);
  EXPECT_EQ(up.max_bump_m, 0.0);  // a monotone profile has no bump
  ASSERT_EQ(up.features.size(), 2u);
  EXPECT_EQ(up.features[0].kind, RoadFeatureKind::kStepUp);

  TrackProfiles down = GenerateBumpRoad(Bump(BumpShape::kStep, 0.15, 1.0));
  for (auto* z : {&down.z_left_m, &down.z_right_m}) {
    for (double& v : *z) v = 0.15 - v;
  }
  const RoadFeatures d = ExtractRoadFeatures(down);
  ASSERT_EQ(d.features.size(), 2u);
  EXPECT_EQ(d.features[0].kind, RoadFeatureKind::kStepDown);
  EXPECT_NEAR(d.features[0].height_m, 0.15, 1e-9);
}

TEST(RoadFeatures, PotholeReadsItsDepth) {
  TrackProfiles p = GenerateBumpRoad(Bump(BumpShape::kCosine, 0.12, 0.6));
  for (double& v : p.z_left_m) v = -v;
  for (double& v : p.z_right_m) v = 0.0;
  const RoadFeatures f = ExtractRoadFeatures(p);
  ASSERT_TRUE(f.status.ok);
  EXPECT_NEAR(f.max_pothole_m, 0.12, 1e-9);
  EXPECT_EQ(f.max_bump_m, 0.0);
  ASSERT_EQ(f.features.size(), 1u);
  EXPECT_EQ(f.features[0].kind, RoadFeatureKind::kPothole);
  EXPECT_EQ(f.features[0].track, 0);
}

TEST(RoadFeatures, UniformGradeIsNeitherStepNorBump) {
  TrackProfiles p = Flat(601, 0.05);
  for (std::size_t i = 0; i < p.size(); ++i) p.z_left_m[i] = p.z_right_m[i] = 250.0 + 0.1 * p.s_m(i);
  const RoadFeatures f = ExtractRoadFeatures(p);
  ASSERT_TRUE(f.status.ok);
  EXPECT_NEAR(f.max_grade_rad, std::atan(0.1), 1e-9);
  EXPECT_LT(f.max_step_m, 1e-9);
  EXPECT_TRUE(f.features.empty());
}

TEST(RoadFeatures, CrossSlopeFromTheTrackDifference) {
  TrackProfiles p = Flat(401, 0.05);
  for (std::size_t i = 0; i < p.size(); ++i) p.z_left_m[i] = 0.16;
  RoadFeatureOptions options;
  options.track_width_m = 1.6;
  const RoadFeatures f = ExtractRoadFeatures(p, options);
  ASSERT_TRUE(f.status.ok);
  EXPECT_NEAR(f.max_cross_slope_rad, std::atan(0.1), 1e-12);
  EXPECT_NEAR(f.max_grade_rad, 0.0, 1e-12);
}

TEST(RoadFeatures, RampGradeIsBoundedByItsSlope) {
  const RoadFeatures f = ExtractRoadFeatures(GenerateBumpRoad(Bump(BumpShape::kRamp, 0.2, 2.0)));
  ASSERT_TRUE(f.status.ok);
  // The 2.2 m window spans the 2 m ramp and a little flat on each side.
  EXPECT_LE(f.max_grade_rad, std::atan(0.1) + 1e-12);
  EXPECT_GE(f.max_grade_rad, 0.8 * std::atan(0.1));
}

TEST(RoadFeatures, SmoothRoadHasNoFeatures) {
  RoadGeneratorOptions options;
  options.length_m = 30.0;
  const RoadFeatures f = ExtractRoadFeatures(GenerateRandomRoad(RoadPsdModel::Paper(4.0), options, 5));
  ASSERT_TRUE(f.status.ok);
  EXPECT_TRUE(f.features.empty());
  EXPECT_LT(f.max_step_m, 0.05);
}

TEST(RoadFeatures, UnknownStretchesAreSkippedAndPositionsKept) {
  TrackProfiles p = GenerateBumpRoad(Bump(BumpShape::kCosine, 0.2, 0.5));
  for (std::size_t i = 50; i < 120; ++i) p.z_right_m[i] = kNaN;
  p.s_start_m = 100.0;
  const RoadFeatures f = ExtractRoadFeatures(p);
  ASSERT_TRUE(f.status.ok);
  EXPECT_NEAR(f.max_step_s_m, 110.25, 0.051);
  EXPECT_NEAR(f.max_bump_m, 0.2, 1e-9);
}

TEST(RoadFeatures, BadInput) {
  TrackProfiles unknown = Flat(100, 0.05);
  for (double& v : unknown.z_left_m) v = kNaN;
  RoadFeatures f = ExtractRoadFeatures(unknown);
  EXPECT_FALSE(f.status.ok);
  EXPECT_NE(f.status.reason.find("insufficient data"), std::string::npos);
  EXPECT_EQ(f.max_step_m, 0.0);

  f = ExtractRoadFeatures(Flat(20, 0.05));  // shorter than two wheel diameters
  EXPECT_FALSE(f.status.ok);
  EXPECT_FALSE(ExtractRoadFeatures(TrackProfiles{}).status.ok);

  TrackProfiles mismatched = Flat(100, 0.05);
  mismatched.z_left_m.push_back(0.0);
  EXPECT_THROW(ExtractRoadFeatures(mismatched), std::invalid_argument);

  RoadFeatureOptions bad;
  bad.wheel_diameter_m = 0.0;
  EXPECT_THROW(RoadFeatureExtractor{bad}, std::invalid_argument);
  bad = RoadFeatureOptions{};
  bad.step_gap_m = -1.0;
  EXPECT_THROW(RoadFeatureExtractor{bad}, std::invalid_argument);
  EXPECT_STREQ(RoadFeatureKindName(RoadFeatureKind::kStepDown), "step_down");
}

}  // namespace
}  // namespace tsa
