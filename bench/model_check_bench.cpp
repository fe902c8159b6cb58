// The model check's cost in the node: the IMU message that closes a 10 m driven stretch runs its
// prediction (the simulator over the stretch and its 5 m run-in at the speed driven). Class D road, 5 m/s,
// a 100 Hz IMU; only the closing call is timed.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "terrain_speed_arbiter/core/decision/driven_ride_check.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa {
namespace {

// The preview a decision would hand over: the road from 2 m behind to 30 m ahead of x.
TrackProfiles Preview(const TrackProfiles& road, double x) {
  TrackProfiles preview;
  preview.ds_m = road.ds_m;
  const std::size_t first = static_cast<std::size_t>((x - 2.0 - road.s_start_m) / road.ds_m);
  const std::size_t count = static_cast<std::size_t>(32.0 / road.ds_m);
  preview.s_start_m = road.s_m(first);
  preview.z_left_m.assign(road.z_left_m.begin() + first, road.z_left_m.begin() + first + count);
  preview.z_right_m.assign(road.z_right_m.begin() + first, road.z_right_m.begin() + first + count);
  return preview;
}

void BM_ModelCheckStretchClose(benchmark::State& state) {
  const VehicleParams params = LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params;
  const VehicleModel model(params);
  const Simulator simulator(model, SimulatorOptions{});
  RoadGeneratorOptions road_options;
  road_options.length_m = 2000.0;
  road_options.ds_m = 0.05;
  const TrackProfiles road = GenerateRandomRoad(RoadPsdModel::Paper(1024.0), road_options, 5);
  auto check = std::make_unique<DrivenRideCheck>(simulator, 2.5);
  const double speed_mps = 5.0, dt_s = 0.01;
  long k = 0;
  double x = 10.0;
  check->AddPose(0.0, Eigen::Vector2d(x, 0.0));
  check->AddPreview(Preview(road, x), x, 0.0);
  long closed = 0;
  for (auto _ : state) {
    // Drive (untimed) up to the message that closes the stretch under way, then time that one.
    state.PauseTiming();
    for (;;) {
      ++k;
      x += speed_mps * dt_s;
      if (x > road_options.length_m - 50.0) {
        state.SkipWithError("the road ran out");
        return;
      }
      check->AddPose(k * dt_s, Eigen::Vector2d(x, 0.0));
      if (k % 10 == 0) check->AddPreview(Preview(road, x), x, k * dt_s);
      if (check->odometer_m() < (closed + 1) * 10.0) {
        check->AddRide(k * dt_s, 1.0);
        continue;
      }
      break;
    }
    state.ResumeTiming();
    const std::vector<DrivenStretch> stretches = check->AddRide(k * dt_s, 1.0);
    closed += static_cast<long>(stretches.size());
    benchmark::DoNotOptimize(stretches);
  }
  state.counters["checked"] = static_cast<double>(check->estimator().estimate().accepted);
}
BENCHMARK(BM_ModelCheckStretchClose)->Unit(benchmark::kMillisecond)->Iterations(100);

}  // namespace
}  // namespace tsa

BENCHMARK_MAIN();
