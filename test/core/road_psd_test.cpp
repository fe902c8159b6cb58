#include "terrain_speed_arbiter/core/roughness/road_psd.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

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

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// An independent route to a random road: ISO 8608 (Annex) harmonic superposition, fixed amplitudes
// sqrt(2 G(n_i) dn) and uniform random phases, summed directly in the spatial domain (no FFT, no
// Gaussian amplitudes, phases from std::mt19937_64 through a different transform than the generator's).
TrackProfiles HarmonicRoad(double (*shape)(double), double level_m3, double length_m, double ds_m,
                           std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  const double dn = 0.005;  // [cycle/m]
  const std::size_t samples = static_cast<std::size_t>(std::llround(length_m / ds_m)) + 1;
  TrackProfiles p = Flat(samples, ds_m);
  for (int track = 0; track < 2; ++track) {
    std::vector<double>& z = track == 0 ? p.z_left_m : p.z_right_m;
    for (double n = 0.01; n < 0.5 / ds_m; n += dn) {
      const double amplitude = std::sqrt(2.0 * level_m3 * shape(n) * dn);
      const double phase = 2.0 * kPi * (static_cast<double>(engine() >> 11) / 9007199254740992.0);
      const double dphi = 2.0 * kPi * n * ds_m;
      for (std::size_t i = 0; i < samples; ++i) z[i] += amplitude * std::cos(dphi * static_cast<double>(i) + phase);
    }
  }
  return p;
}

double PaperShapeFn(double n) { return PaperPsdShape(n); }
double IsoShapeFn(double n) { return Iso8608PsdShape(n); }

TEST(RoughnessClasses, PaperTableBoundsAndAverages) {
  const double lower[] = {2, 8, 32, 128, 512, 2048, 8192, 32768};
  const double average[] = {4, 16, 64, 256, 1024, 4096, 16384, 65536};
  const char letters[] = "ABCDEFGH";
  for (int i = 0; i < 8; ++i) {
    const RoughnessClassRange range = PaperClass(letters[i]);
    EXPECT_EQ(range.road_class, letters[i]);
    EXPECT_DOUBLE_EQ(range.lower_micro_m3, lower[i]);
    EXPECT_DOUBLE_EQ(range.upper_micro_m3, 4.0 * lower[i]);
    EXPECT_DOUBLE_EQ(range.average_micro_m3, average[i]);
  }
  EXPECT_THROW(PaperClass('I'), std::invalid_argument);
  EXPECT_THROW(PaperClass('a'), std::invalid_argument);
}

TEST(RoughnessClasses, ClassifiesAtTheBoundaries) {
  EXPECT_EQ(ClassifyPaperS0(0.0).road_class, 'A');
  EXPECT_EQ(ClassifyPaperS0(0.0).sub_level, 1);
  EXPECT_EQ(ClassifyPaperS0(7.999).road_class, 'A');
  EXPECT_EQ(ClassifyPaperS0(7.999).sub_level, 6);
  EXPECT_EQ(ClassifyPaperS0(8.0).road_class, 'B');
  EXPECT_EQ(ClassifyPaperS0(8.0).sub_level, 1);
  EXPECT_EQ(ClassifyPaperS0(2048.0).road_class, 'F');
  EXPECT_EQ(ClassifyPaperS0(2048.0).sub_level, 1);
  EXPECT_EQ(ClassifyPaperS0(4096.0).sub_level, 4);  // the class average is the boundary of levels 3 and 4
  EXPECT_EQ(ClassifyPaperS0(5096.0).road_class, 'F');
  EXPECT_EQ(ClassifyPaperS0(8191.0).sub_level, 6);
  EXPECT_EQ(ClassifyPaperS0(32768.0).road_class, 'H');
  EXPECT_EQ(ClassifyPaperS0(1e9).road_class, 'H');
  EXPECT_EQ(ClassifyPaperS0(1e9).sub_level, 6);
  EXPECT_THROW(ClassifyPaperS0(-1.0), std::invalid_argument);
  EXPECT_THROW(ClassifyPaperS0(kNaN), std::invalid_argument);

  EXPECT_EQ(ClassifyIso8608(31.9), 'A');
  EXPECT_EQ(ClassifyIso8608(32.0), 'B');
  EXPECT_EQ(ClassifyIso8608(8192.0), 'F');
  EXPECT_EQ(ClassifyIso8608(131072.0), 'H');
  EXPECT_DOUBLE_EQ(Iso8608Class('E').lower_micro_m3, 2048.0);
  EXPECT_DOUBLE_EQ(Iso8608Class('E').upper_micro_m3, 8192.0);
}

TEST(RoughnessClasses, SubLevelsAreLogSpacedAndClassifyBack) {
  const auto f = PaperSubLevelValues('F');
  const double expected[] = {2299, 2896, 3649, 4598, 5793, 7298};
  for (int i = 0; i < kSubLevelsPerClass; ++i) EXPECT_NEAR(f[i], expected[i], 0.5);
  const auto bounds = PaperSubLevelBounds('F');
  EXPECT_DOUBLE_EQ(bounds.front(), 2048.0);
  EXPECT_DOUBLE_EQ(bounds.back(), 8192.0);
  for (int i = 1; i <= kSubLevelsPerClass; ++i) {
    EXPECT_NEAR(bounds[i] / bounds[i - 1], std::pow(4.0, 1.0 / 6.0), 1e-12);
  }
  for (const char c : std::string("ABCDEFGH")) {
    for (int level = 1; level <= kSubLevelsPerClass; ++level) {
      const RoughnessLevel back = ClassifyPaperS0(PaperSubLevelS0(c, level));
      EXPECT_EQ(back.road_class, c);
      EXPECT_EQ(back.sub_level, level);
    }
  }
  EXPECT_THROW(PaperSubLevelS0('F', 0), std::invalid_argument);
  EXPECT_THROW(PaperSubLevelS0('F', 7), std::invalid_argument);
}

TEST(ChiSquareQuantile, MatchesTables) {
  EXPECT_NEAR(ChiSquareQuantile(0.975, 10), 20.4832, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 10), 3.24697, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 1), 3.84146, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.5, 2), 2.0 * std::log(2.0), 1e-9);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 100), 129.561, 1e-2);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 100), 74.2219, 1e-2);
  EXPECT_LT(ChiSquareQuantile(0.025, 10.5), ChiSquareQuantile(0.025, 11.0));
  EXPECT_THROW(ChiSquareQuantile(1.0, 10), std::invalid_argument);
  EXPECT_THROW(ChiSquareQuantile(0.5, 0.0), std::invalid_argument);
}

TEST(PsdShapes, AreOneAtTheirReferenceAndHaveTheirSlopes) {
  EXPECT_DOUBLE_EQ(PaperPsdShape(kPaperOmega0_cpm), 1.0);
  EXPECT_NEAR(PaperPsdShape(kPaperOmega0_cpm / 2.0), 4.0, 1e-12);
  EXPECT_NEAR(PaperPsdShape(kPaperOmega0_cpm * 4.0), 1.0 / 8.0, 1e-12);
  EXPECT_DOUBLE_EQ(Iso8608PsdShape(0.1), 1.0);
  EXPECT_NEAR(Iso8608PsdShape(0.2), 0.25, 1e-12);
  EXPECT_THROW(PaperPsdShape(0.0), std::invalid_argument);
}

// Accuracy over seeds on 200 m profiles at ds = 0.05 m, levels across A-H: the figures of doc/roughness.md.
TEST(RoadPsdEstimator, AccurateOverSeedsAcrossClasses) {
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  RoadGeneratorOptions options;
  options.length_m = 200.0;
  RoadPsdEstimate estimate;
  std::vector<double> all_errors;
  int right_class = 0;
  int total = 0;
  for (const char c : std::string("ABCDEFGH")) {
    const double s0 = PaperClass(c).average_micro_m3;
    RoadGenerator generator(RoadPsdModel::Paper(s0), options);
    std::vector<double> errors;
    double worst = 0.0;
    for (int seed = 0; seed < 20; ++seed) {
      estimator.Estimate(generator.Generate(1000u * static_cast<unsigned>(c) + seed), &estimate);
      ASSERT_TRUE(estimate.status.ok) << estimate.status.reason;
      const double error = std::fabs(estimate.s0_micro_m3 / s0 - 1.0);
      errors.push_back(error);
      all_errors.push_back(error);
      worst = std::max(worst, error);
      right_class += estimate.level.road_class == c ? 1 : 0;
      ++total;
    }
    std::cout << "class " << c << " S(Omega0) " << s0 << ": median |error| " << 100.0 * Median(errors)
              << " %, worst " << 100.0 * worst << " %\n";
    EXPECT_LE(Median(errors), 0.10) << "class " << c;
    EXPECT_LE(worst, 0.25) << "class " << c;
  }
  std::cout << "all levels: median |error| " << 100.0 * Median(all_errors) << " %, worst "
            << 100.0 * *std::max_element(all_errors.begin(), all_errors.end()) << " %, class right " << right_class
            << " / " << total << "\n";
  EXPECT_GE(right_class, 0.95 * total);
}

TEST(RoadPsdEstimator, UnbiasedInTheMeanOverManySeeds) {
  // The mean over seeds is the test of bias (a mean of log periodogram values would read low:
  // exp(E[ln(chi2(2)/2)]) = 0.56 for single periodogram values).
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  RoadGeneratorOptions options;
  options.length_m = 30.0;
  RoadGenerator generator(RoadPsdModel::Paper(4096.0), options);
  RoadPsdEstimate estimate;
  double sum = 0.0;
  const int seeds = 400;
  for (int seed = 0; seed < seeds; ++seed) {
    estimator.Estimate(generator.Generate(77000 + seed), &estimate);
    ASSERT_TRUE(estimate.status.ok);
    sum += estimate.s0_micro_m3 / 4096.0;
  }
  // Standard error of the mean is about 0.105 / sqrt(400) = 0.5 %.
  EXPECT_NEAR(sum / seeds, 1.0, 0.02);
}

// On 30 m previews the 95 % interval covers the true value in about 95 % of seeds.
void ExpectCoverage(CoherenceModel coherence, bool single_track, double* mean_k_out) {
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  RoadGeneratorOptions options;
  options.length_m = 30.0;
  options.coherence = coherence;
  const double s0 = 4096.0;
  RoadGenerator generator(RoadPsdModel::Paper(s0), options);
  RoadPsdEstimate estimate;
  TrackProfiles road;
  int covered = 0;
  double mean_k = 0.0;
  const int seeds = 500;
  for (int seed = 0; seed < seeds; ++seed) {
    generator.Generate(5000 + seed, &road);
    road.single_track = single_track;
    if (single_track) road.z_right_m = road.z_left_m;
    estimator.Estimate(road, &estimate);
    ASSERT_TRUE(estimate.status.ok);
    covered += (estimate.s0_ci95_low_micro_m3 <= s0 && s0 <= estimate.s0_ci95_high_micro_m3) ? 1 : 0;
    mean_k += estimate.independent_averages / seeds;
    ASSERT_LT(estimate.s0_ci95_low_micro_m3, estimate.s0_micro_m3);
    ASSERT_GT(estimate.s0_ci95_high_micro_m3, estimate.s0_micro_m3);
  }
  const double coverage = static_cast<double>(covered) / seeds;
  std::cout << "30 m previews, coherence model " << static_cast<int>(coherence) << (single_track ? " single track" : "")
            << ": 95 % CI coverage " << 100.0 * coverage << " % over " << seeds << " seeds, mean K_eff " << mean_k
            << "\n";
  // Binomial standard error at 95 % over 500 seeds is about 1 %.
  EXPECT_GE(coverage, 0.92);
  EXPECT_LE(coverage, 0.985);
  *mean_k_out = mean_k;
}

TEST(RoadPsdEstimator, ConfidenceIntervalCoversAbout95PercentOn30mPreviews) {
  double k_ammon = 0.0, k_identical = 0.0, k_single = 0.0;
  ExpectCoverage(CoherenceModel::kAmmon, false, &k_ammon);
  ExpectCoverage(CoherenceModel::kIdentical, false, &k_identical);
  ExpectCoverage(CoherenceModel::kAmmon, true, &k_single);
  // Identical tracks carry the information of one: the effective averages halve.
  EXPECT_NEAR(k_identical / k_ammon, 0.5, 0.08);
  EXPECT_NEAR(k_single, k_identical, 0.1 * k_single);
}

TEST(RoadPsdEstimator, IndependentHarmonicRouteAgrees) {
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  RoadPsdEstimate estimate;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    estimator.Estimate(HarmonicRoad(&PaperShapeFn, 1024e-6, 200.0, 0.05, seed), &estimate);
    ASSERT_TRUE(estimate.status.ok);
    EXPECT_NEAR(estimate.s0_micro_m3 / 1024.0, 1.0, 0.10) << "seed " << seed;
    EXPECT_EQ(estimate.level.road_class, 'E');
    estimator.Estimate(HarmonicRoad(&IsoShapeFn, 4096e-6, 200.0, 0.05, seed), &estimate);
    ASSERT_TRUE(estimate.status.ok);
    EXPECT_NEAR(estimate.iso8608_gd_n0_micro_m3 / 4096.0, 1.0, 0.10) << "seed " << seed;
    EXPECT_EQ(estimate.iso8608_class, 'E');
  }
}

TEST(RoadPsdEstimator, NumpyFixturesAgree) {
  struct Case {
    const char* file;
    bool paper;
    double value;
    char road_class;
  };
  const Case cases[] = {{"numpy_paper_s0_256.csv", true, 256.0, 'D'},
                        {"numpy_paper_s0_4096.csv", true, 4096.0, 'F'},
                        {"numpy_iso_gd_1024.csv", false, 1024.0, 'D'}};
  for (const Case& c : cases) {
    const ProfileReadResult read = ReadProfileCsv(std::string(TSA_SOURCE_DIR) + "/test/data/roughness/" + c.file);
    ASSERT_TRUE(read.status.ok) << c.file << ": " << read.status.reason;
    const RoadPsdEstimate estimate = EstimateRoadPsd(read.profiles);
    ASSERT_TRUE(estimate.status.ok) << estimate.status.reason;
    const double value = c.paper ? estimate.s0_micro_m3 : estimate.iso8608_gd_n0_micro_m3;
    const double low = c.paper ? estimate.s0_ci95_low_micro_m3 : estimate.iso8608_gd_n0_ci95_low_micro_m3;
    const double high = c.paper ? estimate.s0_ci95_high_micro_m3 : estimate.iso8608_gd_n0_ci95_high_micro_m3;
    EXPECT_NEAR(value / c.value, 1.0, 0.15) << c.file;
    EXPECT_LE(low, c.value) << c.file;
    EXPECT_GE(high, c.value) << c.file;
    EXPECT_EQ(c.paper ? estimate.level.road_class : estimate.iso8608_class, c.road_class) << c.file;
    // The fixture's tracks are independent: the coherence reads only the 1/K bias of K segments.
    EXPECT_LT(estimate.coherence_high, 1.5 / estimate.segments) << c.file;
  }
}

TEST(RoadPsdEstimator, ConstantAndLinearProfilesAreClassANearZero) {
  TrackProfiles p = Flat(601, 0.05);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.z_left_m[i] = 3.0;
    p.z_right_m[i] = 120.0 + 0.1 * p.s_m(i);  // 10 % grade, far from the origin in z
  }
  const RoadPsdEstimate estimate = EstimateRoadPsd(p);
  ASSERT_TRUE(estimate.status.ok) << estimate.status.reason;
  EXPECT_LT(estimate.s0_micro_m3, 1e-6);
  EXPECT_EQ(estimate.level.road_class, 'A');
  EXPECT_EQ(estimate.level.sub_level, 1);
  EXPECT_EQ(estimate.iso8608_class, 'A');
  EXPECT_NEAR(estimate.mean_grade_rad, std::atan(0.05), 1e-9);  // centre line rises 0.05 per metre
}

TEST(RoadPsdEstimator, SinusoidGivesItsKnownPeakAndParseval) {
  // Amplitude a on bin 8 of a 128-sample segment: a Hann-windowed periodogram peaks at
  // (a^2 / 2) / (1.5 df) (1.5 bins is the Hann window's equivalent noise bandwidth).
  const double ds = 0.05;
  const double a = 0.03;
  const double df = 1.0 / (128 * ds);
  const double f = 8.0 * df;
  TrackProfiles p = Flat(1201, ds);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.z_left_m[i] = a * std::sin(2.0 * kPi * f * p.s_m(i) + 0.3);
    p.z_right_m[i] = p.z_left_m[i];
  }
  RoadPsdOptions options;
  options.max_segment_length_m = options.segment_length_m;  // the 128-sample segment of the figures above
  const RoadPsdEstimate estimate = EstimateRoadPsd(p, options);
  ASSERT_TRUE(estimate.status.ok);
  const auto peak = std::max_element(estimate.psd_m3.begin(), estimate.psd_m3.end()) - estimate.psd_m3.begin();
  EXPECT_EQ(peak, 8);
  EXPECT_NEAR(estimate.frequency_cpm[8], f, 1e-12);
  EXPECT_NEAR(estimate.psd_m3[8], 0.5 * a * a / (1.5 * df), 0.01 * 0.5 * a * a / (1.5 * df));
  double variance = 0.0;
  for (const double v : estimate.psd_m3) variance += v * df;
  EXPECT_NEAR(variance, 0.5 * a * a, 0.02 * 0.5 * a * a);
  EXPECT_NEAR(estimate.coherence[8], 1.0, 1e-9);
}

TEST(RoadPsdEstimator, UnknownStretchesUseTheKnownPieces) {
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  RoadGeneratorOptions options;
  options.length_m = 60.0;
  RoadGenerator generator(RoadPsdModel::Paper(1024.0), options);
  RoadPsdEstimate estimate;
  double sum = 0.0;
  const int seeds = 100;
  for (int seed = 0; seed < seeds; ++seed) {
    TrackProfiles road = generator.Generate(300 + seed);
    for (std::size_t i = 500; i < 560; ++i) road.z_left_m[i] = kNaN;   // 3 m unknown on the left
    for (std::size_t i = 800; i < 805; ++i) road.z_right_m[i] = kNaN;  // a short hole on the right
    estimator.Estimate(road, &estimate);
    ASSERT_TRUE(estimate.status.ok) << estimate.status.reason;
    EXPECT_LT(estimate.used_length_m, 60.0 - 3.0);
    EXPECT_NEAR(estimate.valid_fraction, 1.0 - 65.0 / 1201.0, 1e-12);
    sum += estimate.s0_micro_m3 / 1024.0;
  }
  EXPECT_NEAR(sum / seeds, 1.0, 0.03);
}

// A profile whose known stretches are each shorter than two 6.4 m segments (a lidar's shadows every
// 5 m): estimated with 3.2 m segments, the truth within its interval, less sure than the whole profile.
TEST(RoadPsdEstimator, AGappyProfileIsEstimatedWithShorterSegments) {
  RoadGeneratorOptions generator;
  generator.length_m = 30.0;
  generator.ds_m = 0.05;
  int covered = 0;
  const int seeds = 200;
  for (int seed = 1; seed <= seeds; ++seed) {
    const TrackProfiles whole = GenerateRandomRoad(RoadPsdModel::Paper(256.0), generator, seed);
    TrackProfiles gappy = whole;
    for (std::size_t i = 100; i + 12 < gappy.size(); i += 100) {
      for (std::size_t k = i; k < i + 12; ++k) gappy.z_left_m[k] = kNaN;  // 0.6 m gaps every 5 m
    }
    const RoadPsdEstimate full = EstimateRoadPsd(whole);
    const RoadPsdEstimate estimate = EstimateRoadPsd(gappy);
    ASSERT_TRUE(estimate.status.ok) << estimate.status.reason;
    EXPECT_EQ(full.segment_samples, 128);
    EXPECT_EQ(estimate.segment_samples, 64);
    EXPECT_LT(estimate.degrees_of_freedom, full.degrees_of_freedom);
    covered += estimate.s0_ci95_low_micro_m3 <= 256.0 && 256.0 <= estimate.s0_ci95_high_micro_m3 ? 1 : 0;
  }
  EXPECT_GE(covered, 182) << covered << " of " << seeds;  // 95 % less 2.5 binomial standard deviations
  RoadPsdOptions none;
  none.gappy_segment_length_m = 0.0;
  TrackProfiles gappy = GenerateRandomRoad(RoadPsdModel::Paper(256.0), generator, 1);
  for (std::size_t i = 100; i + 12 < gappy.size(); i += 100) {
    for (std::size_t k = i; k < i + 12; ++k) gappy.z_left_m[k] = kNaN;
  }
  EXPECT_FALSE(EstimateRoadPsd(gappy, none).status.ok);
}

TEST(RoadPsdEstimator, InsufficientOrBadInputIsReportedNotGuessed) {
  // All unknown.
  TrackProfiles unknown = Flat(601, 0.05);
  std::fill(unknown.z_left_m.begin(), unknown.z_left_m.end(), kNaN);
  RoadPsdEstimate estimate = EstimateRoadPsd(unknown);
  EXPECT_FALSE(estimate.status.ok);
  EXPECT_NE(estimate.status.reason.find("insufficient data"), std::string::npos);
  EXPECT_EQ(estimate.level.road_class, '\0');
  EXPECT_EQ(estimate.s0_micro_m3, 0.0);

  // Fewer samples than two gappy segments (64 each at 0.05 m).
  estimate = EstimateRoadPsd(Flat(120, 0.05));
  EXPECT_FALSE(estimate.status.ok);
  EXPECT_NE(estimate.status.reason.find("insufficient data"), std::string::npos);
  EXPECT_NE(estimate.status.reason.find("two of 64"), std::string::npos) << estimate.status.reason;

  // Known stretches each shorter than a gappy segment.
  TrackProfiles holes = Flat(601, 0.05);
  for (std::size_t i = 60; i < holes.size(); i += 60) holes.z_right_m[i] = kNaN;
  estimate = EstimateRoadPsd(holes);
  EXPECT_FALSE(estimate.status.ok);

  // Empty and single-sample profiles.
  EXPECT_FALSE(EstimateRoadPsd(TrackProfiles{}).status.ok);

  // Mismatched tracks: misuse, thrown.
  TrackProfiles mismatched = Flat(601, 0.05);
  mismatched.z_right_m.pop_back();
  EXPECT_THROW(EstimateRoadPsd(mismatched), std::invalid_argument);

  // ds other than the estimator's.
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  EXPECT_THROW(estimator.Estimate(Flat(601, 0.1), &estimate), std::invalid_argument);

  // Invalid options and a band that holds no bin.
  RoadPsdOptions bad;
  bad.overlap_fraction = 0.9;
  EXPECT_THROW(RoadPsdEstimator(bad, 0.05), std::invalid_argument);
  bad = RoadPsdOptions{};
  bad.max_frequency_cpm = 0.2;
  EXPECT_THROW(RoadPsdEstimator(bad, 0.05), std::invalid_argument);
  EXPECT_THROW(RoadPsdEstimator(RoadPsdOptions{}, 0.0), std::invalid_argument);
}

TEST(RoadPsdEstimator, NonUniformOrDecreasingFilesAreRejectedByTheReader) {
  EXPECT_FALSE(ParseProfileCsv("s,z\n0,0\n0.05,0\n0.2,0\n").status.ok);
  EXPECT_FALSE(ParseProfileCsv("s,z\n0.1,0\n0.05,0\n0,0\n").status.ok);
}

TEST(RoadPsdEstimator, SingleTrackHasNoCoherence) {
  RoadGeneratorOptions options;
  options.length_m = 50.0;
  TrackProfiles road = GenerateRandomRoad(RoadPsdModel::Paper(256.0), options, 4);
  road.z_right_m = road.z_left_m;
  road.single_track = true;
  const RoadPsdEstimate estimate = EstimateRoadPsd(road);
  ASSERT_TRUE(estimate.status.ok);
  EXPECT_FALSE(estimate.two_tracks);
  EXPECT_TRUE(std::isnan(estimate.coherence_low));
  EXPECT_TRUE(std::isnan(estimate.coherence[3]));
}

TEST(RoadPsdEstimator, CoarseMapSpacingStillEstimates) {
  // A 0.2 m elevation map: 32-sample segments, band up to half the Nyquist frequency (1.25 cycle/m).
  RoadGeneratorOptions options;
  options.length_m = 200.0;
  options.ds_m = 0.2;
  RoadGenerator generator(RoadPsdModel::Paper(4096.0), options);
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.2);
  EXPECT_EQ(estimator.segment_samples(), 32);
  RoadPsdEstimate estimate;
  std::vector<double> errors;
  for (int seed = 0; seed < 20; ++seed) {
    estimator.Estimate(generator.Generate(900 + seed), &estimate);
    ASSERT_TRUE(estimate.status.ok);
    EXPECT_LE(estimate.fit_max_cpm, 1.25);
    errors.push_back(std::fabs(estimate.s0_micro_m3 / 4096.0 - 1.0));
  }
  EXPECT_LE(Median(errors), 0.10);
}

// --- Measurement noise ---------------------------------------------------------------------------

// Independent Gaussian height noise of sigma_m on every sample of each track (the project's normal
// sampler, so the figures are the same on every machine).
void AddNoise(TrackProfiles* p, double sigma_m, std::uint64_t seed) {
  if (sigma_m <= 0.0) return;
  NormalSampler normal(seed);
  for (double& z : p->z_left_m) z += sigma_m * normal.Next();
  for (double& z : p->z_right_m) z += sigma_m * normal.Next();
}

int ClassIndexOf(char c) { return static_cast<int>(std::string("ABCDEFGH").find(c)); }

struct NoiseCaseFigures {
  double median_error = 0.0;
  double worst_error = 0.0;
  int right_class = 0;
  int limited = 0;
  int worst_class_excess = 0;  // most classes the answer lies above the truth
  int covered = 0;             // cases whose 95 % interval holds the truth
  int total = 0;
};

// 200 m profiles at 0.05 m: roads from the project's generator (20 seeds) and from the harmonic
// route written above (4 seeds), each with the noise added on both tracks.
NoiseCaseFigures RunNoiseCase(char road_class, double sigma_m, RoadPsdEstimator* estimator) {
  const double s0 = PaperClass(road_class).average_micro_m3;
  RoadGeneratorOptions options;
  options.length_m = 200.0;
  RoadGenerator generator(RoadPsdModel::Paper(s0), options);
  RoadPsdEstimate estimate;
  std::vector<double> errors;
  NoiseCaseFigures figures;
  const auto take = [&](TrackProfiles road, std::uint64_t noise_seed) {
    AddNoise(&road, sigma_m, noise_seed);
    estimator->Estimate(road, &estimate);
    ASSERT_TRUE(estimate.status.ok) << estimate.status.reason;
    const double error = std::fabs(estimate.s0_micro_m3 / s0 - 1.0);
    errors.push_back(error);
    figures.worst_error = std::max(figures.worst_error, error);
    figures.right_class += estimate.level.road_class == road_class ? 1 : 0;
    figures.limited += estimate.noise_limited ? 1 : 0;
    figures.covered += (estimate.s0_ci95_low_micro_m3 <= s0 && s0 <= estimate.s0_ci95_high_micro_m3) ? 1 : 0;
    figures.worst_class_excess =
        std::max(figures.worst_class_excess, ClassIndexOf(estimate.level.road_class) - ClassIndexOf(road_class));
    // The noise level is resolved where it is not small against the road's own short waves.
    const bool smooth = road_class <= 'C';
    if (sigma_m == 0.0) EXPECT_LT(estimate.noise_sigma_m, smooth ? 0.001 : 0.005) << road_class;
    if (sigma_m > 0.0 && smooth) EXPECT_NEAR(estimate.noise_sigma_m / sigma_m, 1.0, 0.1) << road_class << " " << sigma_m;
    EXPECT_EQ(estimate.noise_source, NoiseSource::kProfile);
    ++figures.total;
  };
  for (int seed = 0; seed < 20; ++seed) {
    take(generator.Generate(40000u + 100u * static_cast<unsigned>(road_class) + seed), 7000u + seed);
  }
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    take(HarmonicRoad(&PaperShapeFn, s0 * 1e-6, 200.0, 0.05, 300 + seed), 9000u + seed);
  }
  figures.median_error = Median(errors);
  return figures;
}

TEST(RoadPsdNoise, TheRoadsRoughnessNotTheSensors) {
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  for (const double sigma_m : {0.0, 0.005, 0.010, 0.020}) {
    for (const char c : std::string("ABCDEF")) {
      const NoiseCaseFigures f = RunNoiseCase(c, sigma_m, &estimator);
      std::cout << "noise " << 1000.0 * sigma_m << " mm, class " << c << ": median |error| "
                << 100.0 * f.median_error << " %, worst " << 100.0 * f.worst_error << " %, class right "
                << f.right_class << " / " << f.total << ", 95 % interval covers " << f.covered << ", noise-limited "
                << f.limited << ", worst class excess " << f.worst_class_excess << "\n";
      const bool swamped = sigma_m > 0.015 && (c == 'A' || c == 'B');
      // Class A under 5 and 10 mm: 200 m hold too little information for the 15 % / 40 % figures. The
      // Cramer-Rao bound of S(Omega0) under the model for these Welch averages (doc/roughness.md,
      // Measurement noise) is a relative standard deviation of 0.15 at 5 mm and 0.26 at 10 mm, so the
      // spread is asserted against the bound (median |N(0, sd)| = 0.6745 sd; the median of 24 cases
      // scatters by about 20 %, hence the factor 1.4) and the answer against its own interval.
      const bool at_information_bound = !swamped && c == 'A' && sigma_m > 0.0;
      if (at_information_bound) {
        const double bound = sigma_m < 0.0075 ? 0.15 : 0.26;
        EXPECT_LE(f.median_error, 1.4 * 0.6745 * bound) << c << " " << sigma_m;
        EXPECT_LE(f.worst_error, 3.5 * bound) << c << " " << sigma_m;
        EXPECT_GE(f.covered, 0.9 * f.total) << c << " " << sigma_m;
        EXPECT_GE(f.right_class, 0.9 * f.total) << c << " " << sigma_m;
      } else if (!swamped) {
        EXPECT_LE(f.median_error, 0.15) << c << " " << sigma_m;
        EXPECT_LE(f.worst_error, 0.40) << c << " " << sigma_m;
        EXPECT_GE(f.right_class, 0.9 * f.total) << c << " " << sigma_m;
      } else {
        // Where the noise swamps the road the answer is an upper bound or an estimate, never more
        // than one class above the truth.
        EXPECT_LE(f.worst_class_excess, 1) << c << " " << sigma_m;
      }
    }
  }
}

TEST(RoadPsdNoise, IntervalCoversTheTruthOn30mPreviewsAt10mm) {
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  RoadGeneratorOptions options;
  options.length_m = 30.0;
  RoadPsdEstimate estimate;
  TrackProfiles road;
  for (const char c : std::string("BCDEF")) {
    const double s0 = PaperClass(c).average_micro_m3;
    RoadGenerator generator(RoadPsdModel::Paper(s0), options);
    int covered = 0;
    int limited = 0;
    const int seeds = 200;
    for (int seed = 0; seed < seeds; ++seed) {
      generator.Generate(61000u + seed, &road);
      AddNoise(&road, 0.010, 62000u + seed);
      estimator.Estimate(road, &estimate);
      ASSERT_TRUE(estimate.status.ok);
      covered += (estimate.s0_ci95_low_micro_m3 <= s0 && s0 <= estimate.s0_ci95_high_micro_m3) ? 1 : 0;
      limited += estimate.noise_limited ? 1 : 0;
    }
    std::cout << "30 m previews, 10 mm noise, class " << c << ": 95 % CI covers the truth in " << covered << " / "
              << seeds << ", noise-limited " << limited << "\n";
    EXPECT_GE(covered, 0.90 * seeds) << c;
  }
}

TEST(RoadPsdNoise, StatedNoiseIsUsedAndCombinedWithTheProfiles) {
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  RoadGeneratorOptions options;
  options.length_m = 200.0;
  RoadGenerator generator(RoadPsdModel::Paper(64.0), options);
  RoadPsdEstimate estimate;
  for (const double stated_sigma_m : {0.010, 0.020, 0.005}) {
    std::vector<double> errors;
    for (int seed = 0; seed < 10; ++seed) {
      TrackProfiles road = generator.Generate(63000u + seed);
      AddNoise(&road, 0.010, 64000u + seed);
      road.noise_var_left_m2.assign(road.size(), stated_sigma_m * stated_sigma_m);
      road.noise_var_right_m2.assign(road.size(), stated_sigma_m * stated_sigma_m);
      estimator.Estimate(road, &estimate);
      ASSERT_TRUE(estimate.status.ok);
      EXPECT_EQ(estimate.noise_source, NoiseSource::kStated);
      EXPECT_NEAR(estimate.stated_noise_sigma_m, stated_sigma_m, 1e-12);
      // 200 m hold enough of the noise band to outweigh a wrong statement.
      EXPECT_NEAR(estimate.noise_sigma_m, 0.010, 0.0015) << "stated " << stated_sigma_m;
      errors.push_back(std::fabs(estimate.s0_micro_m3 / 64.0 - 1.0));
    }
    EXPECT_LE(Median(errors), 0.15) << "stated " << stated_sigma_m;
  }
  // Unknown (NaN) stated variances on most samples: the statement is not used.
  TrackProfiles road = generator.Generate(63100u);
  road.noise_var_left_m2.assign(road.size(), kNaN);
  road.noise_var_right_m2.assign(road.size(), kNaN);
  estimator.Estimate(road, &estimate);
  EXPECT_EQ(estimate.noise_source, NoiseSource::kProfile);
  // Inconsistent noise vectors are refused.
  road.noise_var_right_m2.pop_back();
  EXPECT_THROW(estimator.Estimate(road, &estimate), std::invalid_argument);
}

// A map's profile: heights known at cell centres 0.1 m apart, each with its own error, linearly
// interpolated to samples every 0.05 m at an offset of a quarter cell.
TrackProfiles MapProfile(const TrackProfiles& cells, double cell_m, double cell_sigma_m, std::uint64_t seed) {
  TrackProfiles noisy = cells;
  AddNoise(&noisy, cell_sigma_m, seed);
  TrackProfiles p;
  p.ds_m = 0.5 * cell_m;
  p.map_cell_m = cell_m;
  const std::size_t n = 2 * (cells.size() - 2);
  p.z_left_m.resize(n);
  p.z_right_m.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = 0.25 + 0.5 * static_cast<double>(i);  // position in cells
    const std::size_t c = static_cast<std::size_t>(u);
    const double w = u - static_cast<double>(c);
    p.z_left_m[i] = (1.0 - w) * noisy.z_left_m[c] + w * noisy.z_left_m[c + 1];
    p.z_right_m[i] = (1.0 - w) * noisy.z_right_m[c] + w * noisy.z_right_m[c + 1];
  }
  return p;
}

TEST(RoadPsdNoise, MapInterpolationAndCellNoiseAreModelled) {
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  RoadGeneratorOptions options;
  options.length_m = 200.0;
  options.ds_m = 0.1;
  RoadPsdEstimate estimate;
  for (const char c : std::string("CDE")) {
    const double s0 = PaperClass(c).average_micro_m3;
    RoadGenerator generator(RoadPsdModel::Paper(s0), options);
    for (const double cell_sigma_m : {0.0, 0.010}) {
      std::vector<double> errors;
      int right = 0;
      for (int seed = 0; seed < 10; ++seed) {
        estimator.Estimate(MapProfile(generator.Generate(65000u + seed), 0.1, cell_sigma_m, 66000u + seed), &estimate);
        ASSERT_TRUE(estimate.status.ok);
        errors.push_back(std::fabs(estimate.s0_micro_m3 / s0 - 1.0));
        right += estimate.level.road_class == c ? 1 : 0;
      }
      std::cout << "map at 0.1 m, cell noise " << 1000.0 * cell_sigma_m << " mm, class " << c << ": median |error| "
                << 100.0 * Median(errors) << " %, class right " << right << " / 10\n";
      // 10 seeds of 200 m through a map's interpolation: within 20 % in the median.
      EXPECT_LE(Median(errors), 0.20) << c << " " << cell_sigma_m;
      EXPECT_GE(right, 9) << c << " " << cell_sigma_m;
    }
  }
}

}  // namespace
}  // namespace tsa
