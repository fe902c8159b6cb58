#include "terrain_speed_arbiter/core/roughness/features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <iostream>
#include <limits>
#include <string>

#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"
#include "terrain_speed_arbiter/core/roughness/road_psd.h"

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

// --- Measurement noise ---------------------------------------------------------------------------

void AddNoise(TrackProfiles* p, double sigma_m, std::uint64_t seed) {
  NormalSampler normal(seed);
  for (double& z : p->z_left_m) z += sigma_m * normal.Next();
  for (double& z : p->z_right_m) z += sigma_m * normal.Next();
}


// The pipeline's order: the roughness estimate gives the noise level, the detectors allow for it.
RoadFeatures NoisyFeatures(const TrackProfiles& noisy, RoadPsdEstimator* estimator, double* sigma_out) {
  RoadPsdEstimate psd;
  estimator->Estimate(noisy, &psd);
  EXPECT_TRUE(psd.status.ok) << psd.status.reason;
  *sigma_out = psd.noise_sigma_m;
  return ExtractRoadFeatures(noisy, RoadFeatureOptions{}, psd.noise_sigma_m);
}

TEST(RoadFeaturesNoise, NoFeatureThatIsNotInTheNoiseFreeRoad) {
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  RoadGeneratorOptions options;
  options.length_m = 200.0;
  for (const char c : std::string("ABCDEF")) {
    RoadGenerator generator(RoadPsdModel::Paper(PaperClass(c).average_micro_m3), options);
    for (const double sigma_m : {0.005, 0.010, 0.020}) {
      int clean_count = 0, noisy_count = 0, unmatched = 0;
      for (int seed = 0; seed < 5; ++seed) {
        const TrackProfiles road = generator.Generate(52000u + 10u * static_cast<unsigned>(c) + seed);
        const RoadFeatures clean = ExtractRoadFeatures(road);
        TrackProfiles noisy = road;
        AddNoise(&noisy, sigma_m, 53000u + seed);
        double sigma_used = 0.0;
        const RoadFeatures found = NoisyFeatures(noisy, &estimator, &sigma_used);
        ASSERT_TRUE(found.status.ok);
        clean_count += static_cast<int>(clean.features.size());
        noisy_count += static_cast<int>(found.features.size());
        for (const RoadFeature& f : found.features) {
          bool matched = false;
          for (const RoadFeature& g : clean.features) {
            // The same obstacle: on the same track within one wheel diameter. Its kind may differ (a
            // short bump next to a level change reads as a bump without noise and as a step when the
            // smoothing lowers the bump).
            matched = matched || (g.track == f.track && std::fabs(g.s_m - f.s_m) <= RoadFeatureOptions{}.wheel_diameter_m);
          }
          if (!matched) {
            ++unmatched;
            ADD_FAILURE() << "class " << c << ", noise " << sigma_m << " m, seed " << seed << ": "
                          << RoadFeatureKindName(f.kind) << " of " << f.height_m << " m at s " << f.s_m
                          << " on track " << f.track << " is not in the noise-free road (noise used "
                          << sigma_used << " m)";
          }
        }
      }
      std::cout << "class " << c << ", noise " << 1000.0 * sigma_m << " mm: " << clean_count
                << " features without noise, " << noisy_count << " with, " << unmatched << " not in the road\n";
    }
  }
}

TEST(RoadFeaturesNoise, RealObstaclesStandOutOfTheNoise) {
  // A 0.15 m step under 10 mm of noise and a 0.2 m cosine bump under 20 mm are still found, at their
  // height (under 20 mm a level change counts as a step from about 17 cm: features.h).
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  BumpRoadOptions step = Bump(BumpShape::kStep, 0.15, 1.0);
  step.run_in_m = step.run_out_m = 15.0;
  BumpRoadOptions bump = Bump(BumpShape::kCosine, 0.2, 0.5);
  bump.run_in_m = bump.run_out_m = 15.0;
  for (const auto& [options, kind, height, sigma_m] : {std::make_tuple(step, RoadFeatureKind::kStepUp, 0.15, 0.010),
                                                     std::make_tuple(bump, RoadFeatureKind::kBump, 0.2, 0.020)}) {
    TrackProfiles road = GenerateBumpRoad(options);
    AddNoise(&road, sigma_m, 54000);
    double sigma_used = 0.0;
    const RoadFeatures found = NoisyFeatures(road, &estimator, &sigma_used);
    ASSERT_TRUE(found.status.ok);
    EXPECT_NEAR(sigma_used, sigma_m, 0.25 * sigma_m);
    int hits = 0;
    for (const RoadFeature& f : found.features) {
      if (f.kind == kind && std::fabs(f.s_m - 15.0) <= 1.0) {
        ++hits;
        EXPECT_NEAR(f.height_m, height, 0.04);
      }
    }
    EXPECT_EQ(hits, 2) << RoadFeatureKindName(kind);  // one per track
    EXPECT_NEAR(found.max_step_m, height, 0.04);
  }
  EXPECT_THROW(ExtractRoadFeatures(Flat(100, 0.05), RoadFeatureOptions{}, -0.01), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
