// Simulating the vehicle over stretches of the preview rather than the whole of it (doc/method.md,
// "Simulated stretches"). A discrete feature (a bump, step or pothole) or, with verification on, a tile of
// the preview is a *stretch*: its cause range [begin, end] is the road that matters. It is simulated from a
// run-in over the real road before it (the vehicle then meets the stretch in the state that road gives it)
// to the settling after the rear wheels have left it, and a_max is measured from when the front wheels
// reach its begin. Its simulations are reused from tick to tick while the profile they ran on is
// unchanged (RunCache), and a decision's simulations run in parallel (SimulationPool).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "terrain_speed_arbiter/core/decision/speed_search.h"
#include "terrain_speed_arbiter/core/dynamics/simulator.h"
#include "terrain_speed_arbiter/core/roughness/features.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {

/// Geometry of a stretch's simulation.
struct StretchOptions {
  /// Real road simulated before the stretch: max(min_run_in_m, run_in_s * speed) [m], >= 0 and [s], >= 0.
  double min_run_in_m = 1.0;
  double run_in_s = 0.5;
  /// Road the rear wheels drive after leaving the stretch: max(min_settle_m, settle_s * speed).
  double min_settle_m = 1.0;
  double settle_s = 0.5;
  /// A feature's cause range: its detector position +- this [m], > 0 (the detectors' window is a wheel
  /// diameter, so a bump's flanks lie within half of one).
  double feature_half_length_m = 0.6;
  /// Features whose cause ranges lie closer than this are one stretch [m], >= 0 (the vehicle meets
  /// them together).
  double merge_gap_m = 1.0;
  /// Ends of cause ranges and clipped simulations lie on multiples of this along the path [m], > 0, so that
  /// a feature detected a few centimetres apart from tick to tick gives the same simulation.
  double quantum_m = 0.5;
  /// With verification: the preview is covered by tiles of this length on multiples of it [m], > 0.
  double tile_length_m = 10.0;
  /// A discrete feature above the limit at the search's minimum speed is simulated once more at this
  /// lower speed [m/s], in (0, SpeedSearchOptions::min_speed_mps]: a short stretch, so the run fits a
  /// decision's budget, and a high obstacle may still be crept over.
  double feature_min_speed_mps = 0.25;
  /// Without verification, the windows below the database's lowest speed are covered by tiles of this
  /// length on multiples of it [m], > 0: short enough that one run at the search's minimum speed fits a
  /// decision's budget.
  double below_database_tile_length_m = 5.0;
  /// Flat ground before the simulated profile (the vehicle starts on it in static equilibrium) [m],
  /// > the wheel radius.
  double flat_run_in_m = 1.0;
  /// When a decision's time budget leaves a stretch's runs out, its last complete answer stands while the
  /// heights under it (its cause range and min_run_in_m on either side) differ from those the answer was
  /// simulated on by at most this [m], >= 0 (a map refreshed by new scans of the same ground).
  double hold_height_tolerance_m = 0.005;

  bool IsValid(std::string* why) const;
};

/// What a stretch is.
enum class StretchKind { kFeature, kTile };

/// A stretch of the preview to simulate.
struct Stretch {
  StretchKind kind = StretchKind::kFeature;
  double begin_m = 0.0;   ///< cause range [m] (path arc length, as TrackProfiles::s_m)
  double end_m = 0.0;
  double height_m = 0.0;  ///< the largest feature in it (0 for a tile) [m]
  /// Simulated at no higher speed [m/s]: finite for a tile that only answers below the database's lowest
  /// speed (see SpeedDecider), where the database holds no answer.
  double max_speed_mps = std::numeric_limits<double>::infinity();
};

/// The features of `features` at least `height_m` high on `preview` as stretches, by increasing s: each its
/// detector position +- feature_half_length_m, outward on the quantum and within the preview, merged where
/// less than merge_gap_m apart.
std::vector<Stretch> FeatureStretches(const TrackProfiles& preview, const RoadFeatures& features, double height_m,
                                      const StretchOptions& options);

/// The samples a stretch's simulation at one speed runs on.
struct StretchRun {
  bool possible = false;      ///< false when the stretch does not lie within the preview
  std::size_t first = 0;      ///< first sample of the simulated profile
  std::size_t last = 0;       ///< last sample (inclusive)
  double measure_from_s_m = 0.0;  ///< a_max counted from when the front wheels reach this [m]
  bool clipped_start = false;     ///< the run-in is cut by the preview start
};

/// Which samples to simulate for `stretch` at `speed_mps` on `preview`: from the run-in before it to the
/// settling after it, both cut by the preview's ends (the settling on the quantum).
StretchRun PlanStretchRun(const TrackProfiles& preview, const Stretch& stretch, double speed_mps,
                          const StretchOptions& options);

/// One simulated run kept for reuse.
struct CachedRun {
  double speed_mps = 0.0;
  double ds_m = 0.0;
  long first_k = 0, last_k = 0, measure_k = 0;  ///< lattice indices round(s / ds) of the run's samples
  std::vector<double> z_left_m, z_right_m;      ///< the heights it ran on
  AccelSample sample;
  RideCriteriaValues criteria;  ///< every ride criterion of the run
  double sim_time_s = 0.0;
  std::uint64_t last_used = 0;
};

/// Simulated runs keyed by what was simulated: the heights (both tracks, within height_tolerance_m), their
/// spacing and place along the path, the speed and the measurement start. A run serves a later request
/// whose samples are a suffix of its own (the preview has moved on over its run-in) ending at the same
/// place with the same measurement start. The vehicle and database are those of the decider the
/// workspace holding it belongs to. Only successful runs are kept.
class RunCache {
 public:
  static constexpr double kHeightToleranceM = 1e-6;  ///< heights closer than this are the same [m]
  explicit RunCache(std::size_t capacity = 512) : capacity_(capacity) {}

  /// The run for samples [first, last] of `preview` at `speed_mps` measured from `measure_from_s_m`, or null.
  const CachedRun* Find(const TrackProfiles& preview, const StretchRun& run, double speed_mps);
  /// Keeps a successful run (evicting the least recently used when full), with its ride criteria (where
  /// not given, the peak alone: the sample's a_max).
  void Insert(const TrackProfiles& preview, const StretchRun& run, double speed_mps, const AccelSample& sample,
              double sim_time_s, const RideCriteriaValues& criteria = {});
  void Clear() { runs_.clear(); }
  std::size_t size() const { return runs_.size(); }

 private:
  std::size_t capacity_;
  std::uint64_t clock_ = 0;
  std::vector<CachedRun> runs_;
};

/// A small pool of threads for the simulations of a decision; the calling thread works too. Thread-safe:
/// a call made while another thread's batch runs is done on the calling thread alone.
class SimulationPool {
 public:
  /// `threads` extra threads (>= 0), each with its own SimulationWorkspace.
  explicit SimulationPool(int threads);
  ~SimulationPool();
  SimulationPool(const SimulationPool&) = delete;
  SimulationPool& operator=(const SimulationPool&) = delete;

  /// Runs job(i, workspace) for every i in [0, count), returns when all are done. `caller_workspace` is
  /// the calling thread's.
  void RunAll(std::size_t count, const std::function<void(std::size_t, SimulationWorkspace*)>& job,
              SimulationWorkspace* caller_workspace);
  /// Threads that work on a batch, the caller included.
  int workers() const { return static_cast<int>(threads_.size()) + 1; }

 private:
  void Work(std::size_t index);
  void Drain(SimulationWorkspace* workspace);

  std::vector<std::thread> threads_;
  std::vector<SimulationWorkspace> workspaces_;
  std::mutex batch_mutex_;  // one batch at a time
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t, SimulationWorkspace*)>* job_ = nullptr;
  std::size_t count_ = 0, next_ = 0, finished_ = 0;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
};

/// Default size of a decider's pool: the hardware concurrency minus one, at least one.
int DefaultSimulationThreads();

}  // namespace tsa
