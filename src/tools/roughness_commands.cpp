// `tsa roughness`, `tsa generate-road`, `tsa generate-bump`: the roughness stage from the command line.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/roughness/features.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"
#include "terrain_speed_arbiter/core/roughness/road_psd.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {
namespace cli {
namespace {

std::string Letter(char c) { return c == '\0' ? std::string() : std::string(1, c); }

char ParseClassLetter(const std::string& text, const std::string& option) {
  if (text.size() != 1 || text[0] < 'A' || text[0] > 'H') {
    throw std::invalid_argument("--" + option + ": expected a class letter A..H, got '" + text + "'");
  }
  return text[0];
}

CoherenceModel ParseCoherence(const std::string& name) {
  if (name == "ammon") return CoherenceModel::kAmmon;
  if (name == "isotropic") return CoherenceModel::kIsotropic;
  if (name == "independent") return CoherenceModel::kIndependent;
  if (name == "identical") return CoherenceModel::kIdentical;
  throw std::invalid_argument("--coherence: expected ammon, isotropic, independent or identical, got '" + name + "'");
}

void PrintJson(const RoadPsdEstimate& psd, const RoadFeatures& features) {
  JsonWriter json(std::cout);
  json.BeginObject();
  json.Field("ok", true);
  json.Field("s0", psd.s0_micro_m3);
  json.Field("class", Letter(psd.level.road_class));
  json.Field("sub_level", psd.level.sub_level);
  json.Key("ci95").BeginArray().Value(psd.s0_ci95_low_micro_m3).Value(psd.s0_ci95_high_micro_m3).EndArray();
  json.Field("iso8608_gd_n0", psd.iso8608_gd_n0_micro_m3);
  json.Field("iso8608_class", Letter(psd.iso8608_class));
  json.Key("iso8608_ci95")
      .BeginArray()
      .Value(psd.iso8608_gd_n0_ci95_low_micro_m3)
      .Value(psd.iso8608_gd_n0_ci95_high_micro_m3)
      .EndArray();
  json.Field("length_m", psd.length_m);
  json.Field("used_length_m", psd.used_length_m);
  json.Field("ds_m", psd.ds_m);
  json.Field("valid_fraction", psd.valid_fraction);
  json.Field("independent_averages", psd.independent_averages);
  json.Field("segments", psd.segments);
  json.Field("segment_samples", psd.segment_samples);
  json.Key("fit_band_cpm").BeginArray().Value(psd.fit_min_cpm).Value(psd.fit_max_cpm).EndArray();
  json.Key("noise_band_cpm").BeginArray().Value(psd.fit_max_cpm).Value(psd.noise_band_max_cpm).EndArray();
  json.Field("noise_sigma_m", psd.noise_sigma_m);
  json.Field("noise_source", NoiseSourceName(psd.noise_source));
  json.Field("stated_noise_sigma_m", psd.stated_noise_sigma_m);
  json.Field("profile_noise_sigma_m", psd.profile_noise_sigma_m);
  json.Field("noise_limited", psd.noise_limited);
  json.Field("feature_noise_margin_m", features.noise_margin_m);
  json.Field("coherence_low", psd.coherence_low);
  json.Field("coherence_high", psd.coherence_high);
  json.Field("mean_grade_rad", psd.mean_grade_rad);
  json.Field("max_step_m", features.max_step_m);
  json.Field("max_step_s_m", features.max_step_s_m);
  json.Field("max_level_step_m", features.max_level_step_m);
  json.Field("max_bump_m", features.max_bump_m);
  json.Field("max_pothole_m", features.max_pothole_m);
  json.Field("max_grade_rad", features.max_grade_rad);
  json.Field("max_grade_s_m", features.max_grade_s_m);
  json.Field("max_cross_slope_rad", features.max_cross_slope_rad);
  json.Key("features").BeginArray();
  for (const RoadFeature& feature : features.features) {
    json.BeginObject();
    json.Field("kind", RoadFeatureKindName(feature.kind));
    json.Field("track", feature.track == 0 ? "left" : "right");
    json.Field("s_m", feature.s_m);
    json.Field("height_m", feature.height_m);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
}

void PrintText(const RoadPsdEstimate& psd, const RoadFeatures& features) {
  std::cout << "profile: " << psd.length_m << " m at ds " << psd.ds_m << " m, " << psd.valid_fraction * 100.0
            << "% known, " << psd.segments << " segments of " << psd.segment_samples << " samples, band "
            << psd.fit_min_cpm << ".." << psd.fit_max_cpm << " cycle/m\n";
  std::cout << "paper S(Omega0): " << (psd.noise_limited ? "<= " : "") << psd.s0_micro_m3 << " e-6 m^3 (95% CI "
            << psd.s0_ci95_low_micro_m3 << " .. " << psd.s0_ci95_high_micro_m3 << "), class "
            << Letter(psd.level.road_class) << " sub-level " << psd.level.sub_level << "\n";
  std::cout << "measurement noise removed: " << 1000.0 * psd.noise_sigma_m << " mm per sample ("
            << NoiseSourceName(psd.noise_source) << "; profile's own estimate " << 1000.0 * psd.profile_noise_sigma_m
            << " mm, stated " << 1000.0 * psd.stated_noise_sigma_m << " mm)"
            << (psd.noise_limited ? ", noise-limited: the noise swamps the road, S(Omega0) is an upper bound" : "")
            << "\n";
  std::cout << "ISO 8608:2016 Gd(n0 = 0.1 cycle/m, w = 2): " << psd.iso8608_gd_n0_micro_m3 << " e-6 m^3, class "
            << Letter(psd.iso8608_class) << "\n";
  std::cout << "left/right coherence: low " << psd.coherence_low << ", high " << psd.coherence_high << "\n";
  std::cout << "max step/bump " << features.max_step_m << " m at s " << features.max_step_s_m << " m, max grade "
            << features.max_grade_rad << " rad, max cross slope " << features.max_cross_slope_rad << " rad, "
            << features.features.size() << " features >= min height\n";
}

}  // namespace

int RunRoughness(const CommandLine& args) {
  args.RejectUnknown({"profile", "json", "segment-length", "max-segment-length", "max-frequency", "wheel-diameter",
                      "track-width", "noise-sigma"});
  const ProfileReadResult read = ReadProfileCsv(args.String("profile"));
  if (!read.status.ok) {
    std::cerr << "tsa roughness: " << read.status.reason << "\n";
    return 1;
  }
  RoadPsdOptions psd_options;
  psd_options.segment_length_m = args.Number("segment-length", psd_options.segment_length_m);
  psd_options.max_segment_length_m =
      args.Number("max-segment-length", std::max(psd_options.max_segment_length_m, psd_options.segment_length_m));
  psd_options.max_frequency_cpm = args.Number("max-frequency", psd_options.max_frequency_cpm);
  TrackProfiles profiles = read.profiles;
  if (args.Has("noise-sigma")) {
    // A noise level the user states for the whole profile (files carry no variances).
    const double sigma_m = args.Number("noise-sigma", 0.0);
    if (!(std::isfinite(sigma_m) && sigma_m >= 0.0)) {
      std::cerr << "tsa roughness: --noise-sigma: expected a finite value >= 0 [m], got " << args.String("noise-sigma")
                << "\n";
      return 1;
    }
    profiles.noise_var_left_m2.assign(profiles.size(), sigma_m * sigma_m);
    profiles.noise_var_right_m2.assign(profiles.size(), sigma_m * sigma_m);
  }
  RoadFeatureOptions feature_options;
  feature_options.wheel_diameter_m = args.Number("wheel-diameter", feature_options.wheel_diameter_m);
  feature_options.track_width_m = args.Number("track-width", feature_options.track_width_m);
  RequireValid(feature_options, "feature options");
  const RoadPsdEstimate psd = EstimateRoadPsd(profiles, psd_options);
  RoadFeatures features;
  if (psd.status.ok) features = ExtractRoadFeatures(profiles, feature_options, psd.noise_sigma_m);
  const Status& failed = !psd.status.ok ? psd.status : features.status;
  if (!failed.ok) {
    if (args.Has("json")) {
      JsonWriter json(std::cout);
      json.BeginObject().Field("ok", false).Field("reason", failed.reason).EndObject();
    }
    std::cerr << "tsa roughness: " << failed.reason << "\n";
    return 1;
  }
  if (args.Has("json")) {
    PrintJson(psd, features);
  } else {
    PrintText(psd, features);
  }
  return 0;
}

int RunGenerateRoad(const CommandLine& args) {
  args.RejectUnknown({"s0", "class", "sub-level", "iso8608-gd", "length", "ds", "seed", "out", "coherence",
                      "track-width", "min-frequency", "max-frequency", "noise", "noise-seed"});
  const int given = (args.Has("s0") ? 1 : 0) + (args.Has("class") ? 1 : 0) + (args.Has("iso8608-gd") ? 1 : 0);
  if (given != 1) {
    throw std::invalid_argument("expected exactly one of --s0, --class, --iso8608-gd, got " + std::to_string(given));
  }
  if (args.Has("sub-level") && !args.Has("class")) throw std::invalid_argument("--sub-level needs --class");
  RoadPsdModel model;
  if (args.Has("s0")) {
    model = RoadPsdModel::Paper(args.Number("s0"));
  } else if (args.Has("class")) {
    const char letter = ParseClassLetter(args.String("class"), "class");
    model = args.Has("sub-level")
                ? RoadPsdModel::Paper(PaperSubLevelS0(letter, static_cast<int>(args.Integer("sub-level", 0))))
                : RoadPsdModel::PaperClassAverage(letter);
  } else {
    model = RoadPsdModel::Iso8608(args.Number("iso8608-gd"));
  }
  RoadGeneratorOptions options;
  options.length_m = args.Number("length");
  options.ds_m = args.Number("ds");
  options.coherence = ParseCoherence(args.String("coherence", "ammon"));
  options.track_width_m = args.Number("track-width", options.track_width_m);
  options.min_frequency_cpm = args.Number("min-frequency", options.min_frequency_cpm);
  options.max_frequency_cpm = args.Number("max-frequency", options.max_frequency_cpm);
  const long long seed = args.Integer("seed", -1);
  if (seed < 0) throw std::invalid_argument("--seed is required");
  const std::string out = args.String("out");
  TrackProfiles road = GenerateRandomRoad(model, options, static_cast<std::uint64_t>(seed));
  // Measurement noise as a sensor adds it: independent Gaussian errors on every sample of each track.
  const double noise_m = args.Number("noise", 0.0);
  if (!(std::isfinite(noise_m) && noise_m >= 0.0)) {
    throw std::invalid_argument("--noise: expected a finite standard deviation >= 0 [m], got " + args.String("noise"));
  }
  if (noise_m > 0.0) {
    const long long noise_seed = args.Integer("noise-seed", seed + 1);
    if (noise_seed < 0) throw std::invalid_argument("--noise-seed: expected an integer >= 0");
    NormalSampler normal(static_cast<std::uint64_t>(noise_seed));
    for (double& z : road.z_left_m) z += noise_m * normal.Next();
    for (double& z : road.z_right_m) z += noise_m * normal.Next();
  }
  WriteProfileCsv(out, road);
  std::cout << "wrote " << road.size() << " samples (" << road.length_m() << " m, ds " << road.ds_m << " m) to " << out
            << "\n";
  return 0;
}

int RunGenerateBump(const CommandLine& args) {
  args.RejectUnknown({"shape", "height", "length", "tracks", "out", "ds", "run-in", "run-out"});
  BumpRoadOptions options;
  options.shape = ParseBumpShape(args.String("shape"));
  options.height_m = args.Number("height");
  options.length_m = args.Number("length");
  options.tracks = ParseBumpTracks(args.String("tracks", "both"));
  options.ds_m = args.Number("ds", options.ds_m);
  options.run_in_m = args.Number("run-in", options.run_in_m);
  options.run_out_m = args.Number("run-out", options.run_out_m);
  const std::string out = args.String("out");
  const TrackProfiles road = GenerateBumpRoad(options);
  WriteProfileCsv(out, road);
  std::cout << "wrote " << road.size() << " samples (" << road.length_m() << " m) to " << out << "\n";
  return 0;
}

}  // namespace cli
}  // namespace tsa
