// The project's database recipe: random road pairs of the paper's two-slope PSD from the road
// generator, started level, driven by the vehicle simulator. `tsa build-db` uses it, and the settings
// are written into the file's provenance so any cell can be rebuilt alone from the file itself.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "terrain_speed_arbiter/core/database/database_builder.h"
#include "terrain_speed_arbiter/core/dynamics/simulator.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa {

/// Generator and simulator settings of a build.
struct StandardBuildSettings {
  RoadGeneratorOptions road;          ///< length 100 m after the simulator's run-in, ds 0.05 m, Ammon coherence
  double fade_in_m = 5.0;             ///< both tracks start level, faded in over this length [m], >= 0
  SimulatorOptions simulator;         ///< dt 1 ms, Newmark beta 1/4, gamma 1/2

  bool IsValid(std::string* why) const;
  /// The provenance's `generator` and `simulator` maps.
  YAML::Node GeneratorYaml() const;
  YAML::Node SimulatorYaml() const;
  /// Settings read back from a database's provenance; throws std::invalid_argument when a field is
  /// missing or malformed.
  static StandardBuildSettings FromProvenance(const AccelDatabaseProvenance& provenance);
};

/// The road of a level for a seed: GenerateRandomRoad(Paper(s0)), then FadeInFromLevel.
RoadForSeed StandardRoadForSeed(const StandardBuildSettings& settings);

/// One simulator workspace per worker thread; a_max of Simulator::Run. `simulator` must outlive it.
RoadRunnerFactory SimulatorRunnerFactory(const Simulator& simulator);

}  // namespace tsa
