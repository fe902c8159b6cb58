#include "terrain_speed_arbiter/core/decision/stretch_simulation.h"

#include <algorithm>
#include <cmath>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {

bool StretchOptions::IsValid(std::string* why) const {
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!non_negative(min_run_in_m)) return Invalid(why, "min_run_in_m must be finite and >= 0");
  if (!non_negative(run_in_s)) return Invalid(why, "run_in_s must be finite and >= 0");
  if (!non_negative(min_settle_m)) return Invalid(why, "min_settle_m must be finite and >= 0");
  if (!non_negative(settle_s)) return Invalid(why, "settle_s must be finite and >= 0");
  if (!positive(feature_half_length_m)) return Invalid(why, "feature_half_length_m must be finite and > 0");
  if (!non_negative(merge_gap_m)) return Invalid(why, "merge_gap_m must be finite and >= 0");
  if (!positive(quantum_m)) return Invalid(why, "quantum_m must be finite and > 0");
  if (!positive(tile_length_m)) return Invalid(why, "tile_length_m must be finite and > 0");
  if (!positive(feature_min_speed_mps)) return Invalid(why, "feature_min_speed_mps must be finite and > 0");
  if (!positive(below_database_tile_length_m)) return Invalid(why, "below_database_tile_length_m must be finite and > 0");
  if (!positive(flat_run_in_m)) return Invalid(why, "flat_run_in_m must be finite and > 0");
  if (!non_negative(hold_height_tolerance_m)) return Invalid(why, "hold_height_tolerance_m must be finite and >= 0");
  return true;
}

std::vector<Stretch> FeatureStretches(const TrackProfiles& preview, const RoadFeatures& features, double height_m,
                                      const StretchOptions& o) {
  std::vector<Stretch> stretches;
  if (preview.size() < 2) return stretches;
  const double s_last = preview.s_m(preview.size() - 1);
  for (const RoadFeature& feature : features.features) {  // by increasing s
    if (feature.height_m < height_m || feature.s_m > s_last) continue;
    Stretch stretch;
    stretch.kind = StretchKind::kFeature;
    stretch.begin_m = std::max(std::floor((feature.s_m - o.feature_half_length_m) / o.quantum_m) * o.quantum_m, preview.s_start_m);
    stretch.end_m = std::min(std::ceil((feature.s_m + o.feature_half_length_m) / o.quantum_m) * o.quantum_m, s_last);
    stretch.height_m = feature.height_m;
    if (!stretches.empty() && stretch.begin_m - stretches.back().end_m <= o.merge_gap_m) {
      stretches.back().end_m = std::max(stretches.back().end_m, stretch.end_m);
      stretches.back().height_m = std::max(stretches.back().height_m, stretch.height_m);
    } else {
      stretches.push_back(stretch);
    }
  }
  return stretches;
}

StretchRun PlanStretchRun(const TrackProfiles& preview, const Stretch& stretch, double speed_mps,
                          const StretchOptions& options) {
  StretchRun run;
  const std::size_t n = preview.size();
  if (n < 2) return run;
  const double q = options.quantum_m;
  const double s_first = preview.s_m(0), s_last = preview.s_m(n - 1);
  const double run_in_m = std::max(options.min_run_in_m, options.run_in_s * speed_mps);
  const double settle_m = std::max(options.min_settle_m, options.settle_s * speed_mps);
  double begin_s = std::floor((stretch.begin_m - run_in_m) / q) * q;
  // The run goes on until the rear wheels have left the simulated profile, so `settle_m` after the stretch's
  // end is the road the rear wheels drive after leaving it (the front wheels meet flat ground past the
  // profile for the last wheelbase). The stretch itself must lie within the preview.
  double end_s = std::ceil((stretch.end_m + settle_m) / q) * q;
  const double needed_end_s = stretch.end_m;
  // The settling cut by the preview's end, on the last quantum within it (within rounding: a preview ending on
  // the quantum as 0.7 + 460 x 0.03 = 14.499999999999998 keeps its last quantum).
  if (end_s > s_last) end_s = std::min(std::floor(s_last / q + 1e-9) * q, s_last);
  if (end_s < needed_end_s) return run;
  if (begin_s < s_first) {
    begin_s = s_first;
    run.clipped_start = true;
  }
  const double ds = preview.ds_m;
  const auto index_at_or_after = [&](double s) {
    return static_cast<std::size_t>(std::clamp(std::ceil((s - s_first) / ds - 1e-6), 0.0, static_cast<double>(n - 1)));
  };
  const auto index_at_or_before = [&](double s) {
    return static_cast<std::size_t>(std::clamp(std::floor((s - s_first) / ds + 1e-6), 0.0, static_cast<double>(n - 1)));
  };
  run.first = index_at_or_after(begin_s);
  run.last = index_at_or_before(end_s);
  if (run.last <= run.first + 1) return run;
  run.measure_from_s_m = std::max(stretch.begin_m, s_first);
  run.possible = true;
  return run;
}

namespace {
long LatticeIndex(double s_m, double ds_m) { return std::lround(s_m / ds_m); }

bool SameHeights(const std::vector<double>& cached, std::size_t offset, const std::vector<double>& z, std::size_t first,
                 std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    const double a = cached[offset + i], b = z[first + i];
    if (!(std::abs(a - b) <= RunCache::kHeightToleranceM)) return false;
  }
  return true;
}
}  // namespace

const CachedRun* RunCache::Find(const TrackProfiles& preview, const StretchRun& run, double speed_mps) {
  const double ds = preview.ds_m;
  const long first_k = LatticeIndex(preview.s_m(run.first), ds);
  const long last_k = LatticeIndex(preview.s_m(run.last), ds);
  const long measure_k = LatticeIndex(run.measure_from_s_m, ds);
  const std::size_t count = run.last - run.first + 1;
  for (CachedRun& cached : runs_) {
    if (cached.speed_mps != speed_mps || cached.ds_m != ds || cached.last_k != last_k) continue;
    // The same measurement start, or (the preview has moved on over the run-in and the stretch's start)
    // a request measured from its own first sample inside what the cached run measured.
    const bool same_start = cached.measure_k == measure_k;
    const bool moved_on = run.clipped_start && measure_k == first_k && cached.measure_k <= measure_k;
    if (!(same_start || moved_on) || cached.first_k > first_k) continue;
    const std::size_t offset = static_cast<std::size_t>(first_k - cached.first_k);
    if (offset + count != cached.z_left_m.size()) continue;
    if (!SameHeights(cached.z_left_m, offset, preview.z_left_m, run.first, count) ||
        !SameHeights(cached.z_right_m, offset, preview.z_right_m, run.first, count)) {
      continue;
    }
    cached.last_used = ++clock_;
    return &cached;
  }
  return nullptr;
}

void RunCache::Insert(const TrackProfiles& preview, const StretchRun& run, double speed_mps, const AccelSample& sample,
                      double sim_time_s, const RideCriteriaValues& criteria) {
  if (!sample.status.ok || !std::isfinite(sample.a_max_mps2) || capacity_ == 0) return;
  CachedRun entry;
  entry.speed_mps = speed_mps;
  entry.ds_m = preview.ds_m;
  entry.first_k = LatticeIndex(preview.s_m(run.first), preview.ds_m);
  entry.last_k = LatticeIndex(preview.s_m(run.last), preview.ds_m);
  entry.measure_k = LatticeIndex(run.measure_from_s_m, preview.ds_m);
  entry.z_left_m.assign(preview.z_left_m.begin() + run.first, preview.z_left_m.begin() + run.last + 1);
  entry.z_right_m.assign(preview.z_right_m.begin() + run.first, preview.z_right_m.begin() + run.last + 1);
  entry.sample = sample;
  entry.criteria = criteria;
  if (std::isnan(entry.criteria.Get(RideCriterion::kPeak))) entry.criteria.Set(RideCriterion::kPeak, sample.a_max_mps2);
  entry.sim_time_s = sim_time_s;
  entry.last_used = ++clock_;
  if (runs_.size() < capacity_) {
    runs_.push_back(std::move(entry));
    return;
  }
  auto oldest = std::min_element(runs_.begin(), runs_.end(),
                                 [](const CachedRun& a, const CachedRun& b) { return a.last_used < b.last_used; });
  *oldest = std::move(entry);
}

int DefaultSimulationThreads() {
  const unsigned hardware = std::thread::hardware_concurrency();
  return std::max(1, static_cast<int>(hardware) - 1);
}

SimulationPool::SimulationPool(int threads) : workspaces_(static_cast<std::size_t>(std::max(threads, 0))) {
  for (std::size_t i = 0; i < workspaces_.size(); ++i) threads_.emplace_back([this, i] { Work(i); });
}

SimulationPool::~SimulationPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

void SimulationPool::Drain(SimulationWorkspace* workspace) {
  std::unique_lock<std::mutex> lock(mutex_);
  while (job_ != nullptr && next_ < count_) {
    const std::size_t i = next_++;
    const auto* job = job_;
    lock.unlock();
    (*job)(i, workspace);
    lock.lock();
    if (++finished_ == count_) done_.notify_all();
  }
}

void SimulationPool::Work(std::size_t index) {
  std::uint64_t seen = 0;
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    Drain(&workspaces_[index]);
  }
}

void SimulationPool::RunAll(std::size_t count, const std::function<void(std::size_t, SimulationWorkspace*)>& job,
                            SimulationWorkspace* caller_workspace) {
  if (count == 0) return;
  std::unique_lock<std::mutex> batch(batch_mutex_, std::try_to_lock);
  if (!batch.owns_lock() || threads_.empty() || count == 1) {
    for (std::size_t i = 0; i < count; ++i) job(i, caller_workspace);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &job;
    count_ = count;
    next_ = 0;
    finished_ = 0;
    ++generation_;
  }
  wake_.notify_all();
  Drain(caller_workspace);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return finished_ == count_; });
  job_ = nullptr;
}

}  // namespace tsa
