#include "terrain_speed_arbiter/core/roughness/road_generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "terrain_speed_arbiter/core/roughness/road_psd.h"

namespace tsa {
namespace {

TEST(RandomTransforms, EngineSequenceIsTheStandardOne) {
  // The C++ standard fixes this value ([rand.predef]): every conforming library agrees.
  std::mt19937_64 engine;
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ull);
}

TEST(RandomTransforms, GoldenValuesForSeed42) {
  // Regression guard for "deterministic on every machine": the transforms are this project's own.
  std::mt19937_64 engine(42);
  EXPECT_DOUBLE_EQ(UniformOpen01(engine), 0.75515553295453897);
  NormalSampler normal(42);
  EXPECT_NEAR(normal.Next(), 1.2938204232729367, 1e-15);
  EXPECT_NEAR(normal.Next(), 0.70498826642085988, 1e-15);
  EXPECT_NEAR(normal.Next(), 0.39797739618378886, 1e-15);
}

TEST(RandomTransforms, NormalSamplerHasUnitMomentsAndTails) {
  NormalSampler normal(2024);
  const int draws = 200000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  int inside = 0;
  for (int i = 0; i < draws; ++i) {
    const double x = normal.Next();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    inside += std::fabs(x) < 1.959964 ? 1 : 0;
  }
  EXPECT_NEAR(sum / draws, 0.0, 0.01);
  EXPECT_NEAR(sum2 / draws, 1.0, 0.01);
  EXPECT_NEAR(sum4 / draws, 3.0, 0.05);
  EXPECT_NEAR(static_cast<double>(inside) / draws, 0.95, 0.003);
}

TEST(RoadGenerator, SameSeedSameRoadDifferentSeedDifferentRoad) {
  RoadGeneratorOptions options;
  options.length_m = 10.0;
  options.ds_m = 0.1;
  const TrackProfiles a = GenerateRandomRoad(RoadPsdModel::Paper(4096.0), options, 7);
  const TrackProfiles b = GenerateRandomRoad(RoadPsdModel::Paper(4096.0), options, 7);
  const TrackProfiles c = GenerateRandomRoad(RoadPsdModel::Paper(4096.0), options, 8);
  ASSERT_EQ(a.size(), 101u);
  EXPECT_EQ(a.z_left_m, b.z_left_m);
  EXPECT_EQ(a.z_right_m, b.z_right_m);
  EXPECT_NE(a.z_left_m, c.z_left_m);
  EXPECT_FALSE(a.single_track);
  EXPECT_DOUBLE_EQ(a.ds_m, 0.1);
  // Golden heights (a change here changes every database built from generated roads).
  EXPECT_NEAR(a.z_left_m[0], 0.0011115783015954381, 1e-12);
  EXPECT_NEAR(a.z_right_m[0], -0.034850811238309271, 1e-12);
  EXPECT_NEAR(a.z_left_m[50], -0.076872123561757488, 1e-12);
  EXPECT_NEAR(a.z_right_m[100], -0.15395275843770789, 1e-12);
}

TEST(RoadGenerator, VarianceMatchesTheIntegralOfThePsd) {
  // ISO single slope: integral of Gd (n/n0)^-2 over [n_min, n_max] = Gd n0^2 (1/n_min - 1/n_max).
  RoadGeneratorOptions options;
  options.length_m = 409.55;  // the whole synthesis period (8192 samples), so the sample variance is unbiased
  options.ds_m = 0.05;
  options.min_frequency_cpm = 0.05;
  options.max_frequency_cpm = 2.0;
  const double gd_m3 = 1024e-6;
  RoadGenerator generator(RoadPsdModel::Iso8608(1024.0), options);
  ASSERT_EQ(generator.fft_size(), 8192u);
  ASSERT_EQ(generator.samples(), 8192u);
  const double expected = gd_m3 * 0.01 * (1.0 / 0.05 - 1.0 / 2.0);
  double mean_variance = 0.0;
  const int seeds = 40;
  TrackProfiles road;
  for (int seed = 0; seed < seeds; ++seed) {
    generator.Generate(seed, &road);
    for (const auto* z : {&road.z_left_m, &road.z_right_m}) {
      double sum = 0.0, sum2 = 0.0;
      for (const double v : *z) {
        sum += v;
        sum2 += v * v;
      }
      const double n = static_cast<double>(z->size());
      mean_variance += (sum2 / n - (sum / n) * (sum / n)) / (2.0 * seeds);
    }
  }
  // The band holds ~160 frequencies, the variance mostly in the lowest: 80 tracks give a few %.
  EXPECT_NEAR(mean_variance / expected, 1.0, 0.06);
}

TEST(RoadGenerator, CoherencyOfTheFourierCoefficientsIsTheModels) {
  // Over the whole synthesis period the DFT of a track returns the generated coefficients, so the
  // cross product summed over seeds and neighbouring bins estimates rho directly (weighted by the
  // bins' power, as the model expectation below).
  RoadGeneratorOptions options;
  options.length_m = 204.75;  // 4096 samples = one period
  const RoadPsdModel model = RoadPsdModel::Paper(4096.0);
  RoadGenerator generator(model, options);
  ASSERT_EQ(generator.samples(), generator.fft_size());
  const std::size_t n = generator.samples();
  const double period_m = static_cast<double>(n) * options.ds_m;
  TrackProfiles road;
  for (const double f : {0.05, 0.3, 1.0}) {
    const std::size_t centre = static_cast<std::size_t>(std::llround(f * period_m));
    double cross = 0.0, left = 0.0, right = 0.0;
    for (int seed = 0; seed < 80; ++seed) {
      generator.Generate(4000 + seed, &road);
      for (std::size_t k = centre - 5; k <= centre + 5; ++k) {
        double lr = 0.0, li = 0.0, rr = 0.0, ri = 0.0;
        for (std::size_t j = 0; j < n; ++j) {
          const double angle = -2.0 * kPi * static_cast<double>((k * j) % n) / static_cast<double>(n);
          lr += road.z_left_m[j] * std::cos(angle);
          li += road.z_left_m[j] * std::sin(angle);
          rr += road.z_right_m[j] * std::cos(angle);
          ri += road.z_right_m[j] * std::sin(angle);
        }
        cross += lr * rr + li * ri;
        left += lr * lr + li * li;
        right += rr * rr + ri * ri;
      }
    }
    double weighted_rho = 0.0, weight = 0.0;
    for (std::size_t k = centre - 5; k <= centre + 5; ++k) {
      const double fk = static_cast<double>(k) / period_m;
      weighted_rho += model.Evaluate(fk) * TrackCoherency(CoherenceModel::kAmmon, fk, 1.6, 0.8, 0.5, 1.0, 2.0);
      weight += model.Evaluate(fk);
    }
    EXPECT_NEAR(cross / std::sqrt(left * right), weighted_rho / weight, 0.06) << f << " cycle/m";
  }
}

// The Welch coherence of 6.4 m segments (128 samples): the figures below are those segments' bins.
RoadPsdOptions ShortSegments() {
  RoadPsdOptions options;
  options.max_segment_length_m = options.segment_length_m;
  return options;
}

TEST(RoadGenerator, WelchCoherenceFallsWithFrequency) {
  RoadPsdEstimator estimator(ShortSegments(), 0.05);
  RoadGeneratorOptions options;
  options.length_m = 400.0;
  RoadGenerator generator(RoadPsdModel::Paper(4096.0), options);
  RoadPsdEstimate estimate;
  std::vector<double> mean_coherence(65, 0.0);
  const int seeds = 20;
  for (int seed = 0; seed < seeds; ++seed) {
    estimator.Estimate(generator.Generate(600 + seed), &estimate);
    ASSERT_TRUE(estimate.status.ok);
    for (std::size_t k = 0; k < mean_coherence.size(); ++k) mean_coherence[k] += estimate.coherence[k] / seeds;
  }
  // Away from the lowest bins (where window leakage brings in the coherent long waves) the Welch
  // coherence reads the model's rho^2, plus about 1/124 (124 segments per road).
  for (const std::size_t k : {4u, 8u, 16u}) {
    const double f = estimate.frequency_cpm[k];
    const double rho = TrackCoherency(CoherenceModel::kAmmon, f, 1.6, 0.8, 0.5, 1.0, 2.0);
    EXPECT_NEAR(mean_coherence[k], rho * rho, 0.03) << "bin " << k << " at " << f << " cycle/m";
  }
  EXPECT_GT(mean_coherence[1], mean_coherence[4] + 0.1);
  EXPECT_GT(estimate.coherence_low, estimate.coherence_high);
}

TEST(RoadGenerator, IdenticalAndIndependentCoherence) {
  RoadGeneratorOptions options;
  options.length_m = 50.0;
  options.coherence = CoherenceModel::kIdentical;
  const TrackProfiles same = GenerateRandomRoad(RoadPsdModel::Paper(1024.0), options, 3);
  for (std::size_t i = 0; i < same.size(); ++i) ASSERT_NEAR(same.z_left_m[i], same.z_right_m[i], 1e-12);
  options.length_m = 200.0;
  options.coherence = CoherenceModel::kIndependent;
  const RoadPsdEstimate estimate =
      EstimateRoadPsd(GenerateRandomRoad(RoadPsdModel::Paper(1024.0), options, 3), ShortSegments());
  ASSERT_TRUE(estimate.status.ok);
  EXPECT_LT(estimate.coherence_low, 0.08);
}

TEST(RoadGenerator, CoherencyModels) {
  // Ammon at omega = omega_p / b: [1 + 1]^-p.
  const double n = 0.8 / 1.6 / (2.0 * kPi);
  EXPECT_NEAR(TrackCoherency(CoherenceModel::kAmmon, n, 1.6, 0.8, 0.5, 1.0, 2.0), std::pow(2.0, -0.5), 1e-12);
  // Isotropic w = 2: x K1(x); K1(1) = 0.6019072302.
  EXPECT_NEAR(TrackCoherency(CoherenceModel::kIsotropic, 1.0 / (2.0 * kPi * 1.6), 1.6, 0, 0, 0, 0), 0.6019072302,
              1e-9);
  EXPECT_NEAR(TrackCoherency(CoherenceModel::kIsotropic, 1e-6, 1.6, 0, 0, 0, 0), 1.0, 1e-4);
  double previous = 1.0;
  for (double f = 0.01; f < 5.0; f *= 1.5) {
    const double rho = TrackCoherency(CoherenceModel::kIsotropic, f, 1.6, 0, 0, 0, 0);
    EXPECT_LE(rho, previous);
    previous = rho;
  }
}

TEST(RoadGenerator, TabulatedPaperPsdGivesThePaperRoad) {
  // Log-log interpolation is exact for a power law: a table of the paper's PSD through its knee
  // reproduces the paper model's road for the same seed.
  std::vector<double> n, g;
  for (double f = 0.005; f < 14.0; f *= 1.3) {  // past Nyquist, 10 cycle/m
    if (f < kPaperOmega0_cpm && f * 1.3 > kPaperOmega0_cpm) {
      n.push_back(f);
      g.push_back(4096e-6 * PaperPsdShape(f));
      f = kPaperOmega0_cpm / 1.3;
      continue;
    }
    n.push_back(f);
    g.push_back(4096e-6 * PaperPsdShape(f));
  }
  RoadGeneratorOptions options;
  options.length_m = 20.0;
  const TrackProfiles table = GenerateRandomRoad(RoadPsdModel::Tabulated(n, g), options, 11);
  const TrackProfiles paper = GenerateRandomRoad(RoadPsdModel::Paper(4096.0), options, 11);
  for (std::size_t i = 0; i < paper.size(); ++i) {
    ASSERT_NEAR(table.z_left_m[i], paper.z_left_m[i], 1e-9);
    ASSERT_NEAR(table.z_right_m[i], paper.z_right_m[i], 1e-9);
  }
  EXPECT_EQ(RoadPsdModel::Tabulated(n, g).Evaluate(30.0), 0.0);
}

TEST(RoadGenerator, RejectsInvalidModelsAndOptions) {
  RoadGeneratorOptions options;
  EXPECT_THROW(RoadGenerator(RoadPsdModel::Paper(-1.0), options), std::invalid_argument);
  EXPECT_THROW(RoadGenerator(RoadPsdModel::Tabulated({1.0}, {1.0}), options), std::invalid_argument);
  EXPECT_THROW(RoadGenerator(RoadPsdModel::Tabulated({1.0, 0.5}, {1.0, 1.0}), options), std::invalid_argument);
  EXPECT_THROW(RoadPsdModel::PaperClassAverage('Z'), std::invalid_argument);
  options.ds_m = 0.0;
  EXPECT_THROW(RoadGenerator(RoadPsdModel::Paper(1.0), options), std::invalid_argument);
  options = RoadGeneratorOptions{};
  options.length_m = -3.0;
  EXPECT_THROW(RoadGenerator(RoadPsdModel::Paper(1.0), options), std::invalid_argument);
  options = RoadGeneratorOptions{};
  options.max_frequency_cpm = 0.005;
  EXPECT_THROW(RoadGenerator(RoadPsdModel::Paper(1.0), options), std::invalid_argument);
}

TEST(BumpRoad, ShapesHaveTheirHeightsAndPlaces) {
  BumpRoadOptions options;
  options.height_m = 0.2;
  options.length_m = 0.4;
  options.run_in_m = 2.0;
  options.run_out_m = 3.0;
  options.ds_m = 0.05;
  auto at = [](const TrackProfiles& p, double s) { return p.z_left_m[static_cast<std::size_t>(std::llround(s / p.ds_m))]; };

  TrackProfiles cosine = GenerateBumpRoad(options);
  EXPECT_EQ(cosine.size(), 109u);
  EXPECT_NEAR(cosine.length_m(), 5.4, 1e-12);
  EXPECT_NEAR(at(cosine, 2.2), 0.2, 1e-12);
  EXPECT_NEAR(at(cosine, 2.1), 0.1, 1e-12);
  EXPECT_EQ(at(cosine, 1.95), 0.0);
  EXPECT_EQ(at(cosine, 2.6), 0.0);
  EXPECT_EQ(cosine.z_left_m, cosine.z_right_m);

  options.shape = BumpShape::kHalfRound;
  TrackProfiles half = GenerateBumpRoad(options);
  EXPECT_NEAR(at(half, 2.2), 0.2, 1e-12);
  EXPECT_NEAR(at(half, 2.1), 0.2 * std::sqrt(0.75), 1e-12);
  EXPECT_EQ(at(half, 2.6), 0.0);

  options.shape = BumpShape::kStep;
  TrackProfiles step = GenerateBumpRoad(options);
  EXPECT_EQ(at(step, 1.95), 0.0);
  EXPECT_EQ(at(step, 2.0), 0.2);
  EXPECT_EQ(at(step, 5.4), 0.2);

  options.shape = BumpShape::kRamp;
  TrackProfiles ramp = GenerateBumpRoad(options);
  EXPECT_NEAR(at(ramp, 2.2), 0.1, 1e-12);
  EXPECT_NEAR(at(ramp, 3.0), 0.2, 1e-12);

  options.shape = BumpShape::kCosine;
  options.tracks = BumpTracks::kLeft;
  TrackProfiles left = GenerateBumpRoad(options);
  EXPECT_NEAR(at(left, 2.2), 0.2, 1e-12);
  for (const double z : left.z_right_m) EXPECT_EQ(z, 0.0);

  EXPECT_EQ(ParseBumpShape("halfround"), BumpShape::kHalfRound);
  EXPECT_THROW(ParseBumpShape("square"), std::invalid_argument);
  EXPECT_EQ(ParseBumpTracks("right"), BumpTracks::kRight);
  EXPECT_THROW(ParseBumpTracks("middle"), std::invalid_argument);
  options.height_m = 0.0;
  EXPECT_THROW(GenerateBumpRoad(options), std::invalid_argument);
  options = BumpRoadOptions{};
  options.length_m = std::nan("");
  EXPECT_THROW(GenerateBumpRoad(options), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
