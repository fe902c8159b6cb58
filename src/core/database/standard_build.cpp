#include "terrain_speed_arbiter/core/database/standard_build.h"

#include <cmath>
#include <memory>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/yaml_fields.h"

namespace tsa {
namespace {

const char* CoherenceName(CoherenceModel model) {
  switch (model) {
    case CoherenceModel::kAmmon: return "ammon";
    case CoherenceModel::kIsotropic: return "isotropic";
    case CoherenceModel::kIndependent: return "independent";
    case CoherenceModel::kIdentical: return "identical";
  }
  return "unknown";
}

CoherenceModel ParseCoherence(const std::string& name) {
  for (const CoherenceModel model : {CoherenceModel::kAmmon, CoherenceModel::kIsotropic, CoherenceModel::kIndependent,
                                     CoherenceModel::kIdentical}) {
    if (name == CoherenceName(model)) return model;
  }
  throw std::invalid_argument("generator.coherence: expected ammon, isotropic, independent or identical, got '" + name + "'");
}

double Number(const YAML::Node& map, const std::string& key, const std::string& where) {
  return YamlNumber(YamlField(map, key, where), YamlPath(where, key), NonFinite::kAllow);
}

}  // namespace

bool StandardBuildSettings::IsValid(std::string* why) const {
  std::string inner;
  if (!road.IsValid(&inner)) return Invalid(why, "road: " + inner);
  if (!(std::isfinite(fade_in_m) && fade_in_m >= 0.0)) return Invalid(why, "fade_in_m must be finite and >= 0");
  if (!simulator.IsValid(&inner)) return Invalid(why, "simulator: " + inner);
  return true;
}

YAML::Node StandardBuildSettings::GeneratorYaml() const {
  YAML::Node node;
  node["model"] = "paper two-slope PSD (N1 = 2, N2 = 1.5), spectral synthesis";
  node["coherence"] = CoherenceName(road.coherence);
  node["length_m"] = road.length_m;
  node["ds_m"] = road.ds_m;
  node["min_frequency_cpm"] = road.min_frequency_cpm;
  node["max_frequency_cpm"] = road.max_frequency_cpm;
  node["track_width_m"] = road.track_width_m;
  node["ammon_omega_p_radpm"] = road.ammon_omega_p_radpm;
  node["ammon_p"] = road.ammon_p;
  node["ammon_a"] = road.ammon_a;
  node["ammon_w"] = road.ammon_w;
  node["fade_in_m"] = fade_in_m;
  return node;
}

YAML::Node StandardBuildSettings::SimulatorYaml() const {
  YAML::Node node;
  node["dt_s"] = simulator.newmark.time_step_s;
  node["newmark_beta"] = simulator.newmark.beta;
  node["newmark_gamma"] = simulator.newmark.gamma;
  node["newton_tolerance"] = simulator.newmark.tolerance;
  node["newton_max_iterations"] = simulator.newmark.max_iterations;
  node["run_in_m"] = simulator.run_in_length_m;
  node["max_tilt_rad"] = simulator.max_tilt_rad;
  node["speed_control_kp"] = simulator.speed_control.kp;
  node["speed_control_ki_per_s"] = simulator.speed_control.ki_per_s;
  node["speed_control_max_correction_fraction"] = simulator.speed_control.max_correction_fraction;
  return node;
}

StandardBuildSettings StandardBuildSettings::FromProvenance(const AccelDatabaseProvenance& provenance) {
  StandardBuildSettings settings;
  const YAML::Node& g = provenance.generator;
  const YAML::Node& s = provenance.simulator;
  if (!g || !g.IsMap()) throw std::invalid_argument("generator: expected a map");
  if (!s || !s.IsMap()) throw std::invalid_argument("simulator: expected a map");
  if (!g["coherence"] || !g["coherence"].IsScalar()) throw std::invalid_argument("generator.coherence: missing");
  settings.road.coherence = ParseCoherence(g["coherence"].Scalar());
  settings.road.length_m = Number(g, "length_m", "generator");
  settings.road.ds_m = Number(g, "ds_m", "generator");
  settings.road.min_frequency_cpm = Number(g, "min_frequency_cpm", "generator");
  settings.road.max_frequency_cpm = Number(g, "max_frequency_cpm", "generator");
  settings.road.track_width_m = Number(g, "track_width_m", "generator");
  settings.road.ammon_omega_p_radpm = Number(g, "ammon_omega_p_radpm", "generator");
  settings.road.ammon_p = Number(g, "ammon_p", "generator");
  settings.road.ammon_a = Number(g, "ammon_a", "generator");
  settings.road.ammon_w = Number(g, "ammon_w", "generator");
  settings.fade_in_m = Number(g, "fade_in_m", "generator");
  settings.simulator.newmark.time_step_s = Number(s, "dt_s", "simulator");
  settings.simulator.newmark.beta = Number(s, "newmark_beta", "simulator");
  settings.simulator.newmark.gamma = Number(s, "newmark_gamma", "simulator");
  settings.simulator.newmark.tolerance = Number(s, "newton_tolerance", "simulator");
  settings.simulator.newmark.max_iterations = static_cast<int>(Number(s, "newton_max_iterations", "simulator"));
  settings.simulator.run_in_length_m = Number(s, "run_in_m", "simulator");
  settings.simulator.max_tilt_rad = Number(s, "max_tilt_rad", "simulator");
  settings.simulator.speed_control.kp = Number(s, "speed_control_kp", "simulator");
  settings.simulator.speed_control.ki_per_s = Number(s, "speed_control_ki_per_s", "simulator");
  settings.simulator.speed_control.max_correction_fraction =
      Number(s, "speed_control_max_correction_fraction", "simulator");
  RequireValid(settings, "database provenance settings");
  return settings;
}

RoadForSeed StandardRoadForSeed(const StandardBuildSettings& settings) {
  RequireValid(settings, "StandardRoadForSeed settings");
  return [settings](double s0, std::uint64_t seed) {
    TrackProfiles road = GenerateRandomRoad(RoadPsdModel::Paper(s0), settings.road, seed);
    FadeInFromLevel(settings.fade_in_m, &road);
    return road;
  };
}

RoadRunnerFactory SimulatorRunnerFactory(const Simulator& simulator) {
  return [&simulator]() {
    auto workspace = std::make_shared<SimulationWorkspace>();
    return RoadRunner([&simulator, workspace](const TrackProfiles& road, double speed_mps) {
      const SimulationResult run = simulator.Run(road, speed_mps, workspace.get());
      return RoadRun{run.status, run.a_max_mps2, run.criteria, run.sim_time_s};
    });
  };
}

}  // namespace tsa
