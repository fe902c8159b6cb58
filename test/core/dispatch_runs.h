// The runs that cpu_dispatch_test compares between the dispatching core (the copy of the hot dynamics
// functions the loader picked) and cores with one copy each (dynamics_probe): rough and smooth roads, slow
// and fast, each summarized to every bit of its results.
#pragma once

#include <cstdio>
#include <string>

#include "harmonic_road.h"
#include "terrain_speed_arbiter/core/dynamics/simulator.h"

namespace tsa {
namespace dispatch_runs {

/// One line per run: its status and results, with 17 significant digits (every bit of a double).
inline std::string Summaries(const std::string& vehicle_yaml) {
  const VehicleModel model(LoadVehicleParams(vehicle_yaml).params);
  const Simulator simulator(model, SimulatorOptions{});
  SimulationWorkspace workspace;
  const struct {
    double s0_1e6_m3, length_m, speed_mps;
    int seed;
  } runs[] = {{4096.0, 30.0, 5.0, 1}, {1024.0, 30.0, 9.0, 2}, {16384.0, 20.0, 2.0, 3}, {64.0, 30.0, 9.0, 4}};
  std::string out;
  for (const auto& run : runs) {
    const TrackProfiles road = testing_roads::HarmonicRoad(run.s0_1e6_m3, run.length_m, 0.05, run.seed);
    const SimulationResult r = simulator.Run(road, run.speed_mps, &workspace);
    char line[512];
    const std::string status = r.status.ok ? "ok" : "failed: " + r.status.reason;
    std::snprintf(line, sizeof(line),
                  "%s a_max %.17g a_rms %.17g speed %.17g pitch %.17g roll %.17g loss %.17g steps %ld iterations %ld "
                  "updates %ld\n",
                  status.c_str(), r.a_max_mps2, r.a_rms_mps2, r.mean_speed_mps, r.max_pitch_rad, r.max_roll_rad,
                  r.contact_loss_fraction, r.steps, r.newton_iterations, r.newton_matrix_updates);
    out += line;
  }
  return out;
}

}  // namespace dispatch_runs
}  // namespace tsa
