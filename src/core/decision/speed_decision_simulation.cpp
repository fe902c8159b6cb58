// SpeedDecider: simulation of the stretches of a preview, shared by every mode. Each stretch is simulated
// on a grid of speeds (the check speeds of the search, every mode's cap, and where a mode needs them the
// search's minimum speed, then for a feature its own lower one), then each mode's speed is refined
// between its highest safe and lowest unsafe grid speed by secant steps, the refinements of every mode
// and stretch in one batch per round. Every batch runs on
// the decider's pool within the time budget: the runs that fit the budget on the estimated cost are
// planned onto the pool's lanes, nearest stretch and lowest speed first. Runs are reused from the
// workspace's cache when the profile they ran on is unchanged.
#include <algorithm>
#include <cmath>
#include <map>

#include "speed_decision_internal.h"
#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {

using decision_internal::SteadyNowS;

namespace {

struct Point {
  double speed_mps = 0.0;
  RideCriteriaValues criteria;  // +inf for a run that failed
  std::string failure;          // its reason
};

RideCriteriaValues Failed() {
  RideCriteriaValues values;
  values.value.fill(std::numeric_limits<double>::infinity());
  return values;
}

struct Task {
  std::size_t stretch = 0;
  const TrackProfiles* profile = nullptr;  // the preview it runs on
  double speed_mps = 0.0;
  StretchRun run;
  double predicted_s = 0.0;  // on the workspace's clock
  int lane = 0;
  bool ran = false;
  SimulationResult result;
  double wall_s = 0.0;
};

}  // namespace

SpeedDecider::Simulations SpeedDecider::Simulate(const std::vector<ModeSetting>& settings, const TrackProfiles& preview,
                                                 const std::vector<Stretch>& stretches, const TrackProfiles* bridged,
                                                 DecisionWorkspace* ws) const {
  Simulations out;
  out.stretches = stretches;
  out.answers.assign(stretches.size(), std::vector<StretchAnswer>(settings.size()));
  out.counts.stretches = static_cast<int>(stretches.size());
  if (stretches.empty() || settings.empty()) return out;
  Calibrate(ws);

  const SpeedSearchOptions& search = options_.search;
  const double v_min = search.min_speed_mps;
  const double step = search.check_step_mps > 0.0 ? search.check_step_mps : 1.0;
  double max_cap = 0.0;
  for (const ModeSetting& s : settings) max_cap = std::max(max_cap, s.cap_mps);
  std::vector<double> grid;
  for (int k = 1; k * step <= max_cap * (1.0 + 1e-12); ++k) {
    if (k * step >= v_min) grid.push_back(k * step);
  }
  for (const ModeSetting& s : settings) {
    if (s.cap_mps >= v_min) grid.push_back(s.cap_mps);
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());

  std::vector<std::map<double, Point>> curves(stretches.size());
  std::vector<std::map<double, bool>> impossible(stretches.size());  // speeds the preview cannot hold
  const DecisionClock& clock = ws->clock;
  const double budget_end_s = clock.NowS() + options_.decision_budget_s;
  const int lanes = pool_->workers();
  TrackProfiles caller_profile;
  bool deadline_hit = false;

  // One batch: (stretch, speed) pairs in priority order.
  // `chained`: a stretch's speeds are wanted in order, each useful only with those before it.
  const auto run_batch = [&](const std::vector<std::pair<std::size_t, double>>& wanted, bool chained) {
    std::vector<Task> tasks;
    for (const auto& [k, speed] : wanted) {
      if (curves[k].count(speed) != 0 || impossible[k].count(speed) != 0) continue;
      Task task;
      task.stretch = k;
      task.speed_mps = speed;
      // A tile below the database answers for the road around the discrete features, as the database would.
      task.profile = bridged != nullptr && std::isfinite(stretches[k].max_speed_mps) ? bridged : &preview;
      const TrackProfiles& source = *task.profile;
      task.run = PlanStretchRun(source, stretches[k], speed, options_.stretches);
      if (!task.run.possible) {
        impossible[k][speed] = true;
        continue;
      }
      if (const CachedRun* cached = ws->runs.Find(source, task.run, speed)) {
        curves[k][speed] = Point{speed, cached->criteria, {}};
        ++out.counts.reused;
        continue;
      }
      const double length_m = source.s_m(task.run.last) - source.s_m(task.run.first);
      const double simulated_s = (options_.stretches.flat_run_in_m + length_m + wheelbase_m_) / speed;
      task.predicted_s = simulated_s * ws->simulation_cost_s_per_s;
      tasks.push_back(std::move(task));
    }
    // Plan onto the lanes: no run starts that the estimate says would end past the budget.
    std::vector<double> lane_end(static_cast<std::size_t>(lanes), clock.NowS());
    std::vector<Task> planned;
    std::vector<bool> blocked(stretches.size(), false);
    int left_out = 0;
    for (Task& task : tasks) {
      const auto lane = std::min_element(lane_end.begin(), lane_end.end());
      if (blocked[task.stretch] || *lane + task.predicted_s > budget_end_s) {
        ++left_out;
        ++out.counts.skipped;
        deadline_hit = true;
        blocked[task.stretch] = chained;
        continue;
      }
      *lane += task.predicted_s;
      task.lane = static_cast<int>(lane - lane_end.begin());
      planned.push_back(std::move(task));
    }
    const auto job = [&](std::size_t i, SimulationWorkspace* sim_ws) {
      Task& task = planned[i];
      // On the running node's clock a run that would now end past the budget is left out too.
      if (!clock.modelled() && clock.NowS() + task.predicted_s > budget_end_s) return;
      thread_local TrackProfiles profile;
      TrackProfiles& on = sim_ws == &ws->simulation ? caller_profile : profile;
      CopySamples(*task.profile, task.run.first, task.run.last, &on);
      const double start_s = SteadyNowS();
      try {
        task.result = stretch_simulator_->Run(on, task.speed_mps, sim_ws, task.run.measure_from_s_m);
      } catch (const std::exception& error) {  // never across the pool's threads
        task.result = SimulationResult{};
        task.result.status = Status::Failure(std::string("simulation threw: ") + error.what());
      }
      task.wall_s = SteadyNowS() - start_s;
      task.ran = true;
    };
    pool_->RunAll(planned.size(), job, &ws->simulation);
    std::vector<double> lane_sim_s(static_cast<std::size_t>(lanes), 0.0);
    double wall_s = 0.0, sim_s = 0.0;
    for (Task& task : planned) {
      if (!task.ran) {
        ++out.counts.skipped;
        deadline_hit = true;
        continue;
      }
      ++out.counts.runs;
      out.counts.simulated_s += task.result.sim_time_s;
      lane_sim_s[static_cast<std::size_t>(task.lane)] += task.result.sim_time_s;
      wall_s += task.wall_s;
      sim_s += task.result.sim_time_s;
      Point point{task.speed_mps, Failed(), {}};
      if (task.result.status.ok && std::isfinite(task.result.a_max_mps2)) {
        point.criteria = task.result.criteria;
        ws->runs.Insert(*task.profile, task.run, task.speed_mps, AccelSample{Status::Ok(), task.result.a_max_mps2}, task.result.sim_time_s,
                        point.criteria);
      } else {
        point.failure = task.result.status.ok ? std::string("a_max not a number") : task.result.status.reason;
      }
      curves[task.stretch][task.speed_mps] = point;
    }
    if (clock.modelled()) {
      // The batch took as long as its busiest lane.
      ws->clock.Simulated(*std::max_element(lane_sim_s.begin(), lane_sim_s.end()));
    }
    if (sim_s > 0.0) {
      // Rough roads cost more Newton iterations: follow a slower cost at once, a faster one gradually.
      const double measured = clock.modelled() ? ws->clock.modelled_cost_s_per_s() : wall_s / sim_s;
      ws->simulation_cost_s_per_s = std::max(measured, 0.8 * ws->simulation_cost_s_per_s + 0.2 * measured);
    } else if (left_out > 0) {
      // Blocked by the estimate: let it fall towards the calibrated cost, so that a run is tried again and
      // measures the machine as it is now (a slow one raises the estimate again at once).
      ws->simulation_cost_s_per_s = std::max(ws->simulation_cost_floor_s_per_s, 0.8 * ws->simulation_cost_s_per_s);
    }
  };

  // Where mode m stands on stretch k: the highest safe speed with every grid speed below it simulated,
  // and the lowest unsafe speed above it (NaN when none).
  struct Standing {
    double safe_v = std::numeric_limits<double>::quiet_NaN(), safe_a = safe_v;  // speed and its ride index
    double unsafe_v = safe_v, unsafe_a = safe_v;
    RideCriteriaValues safe_criteria;
    std::string failure;
    bool complete = true;     // every grid speed up to the answer (or the cap) was simulated
    bool impossible = false;  // a grid speed the preview cannot hold
    double needs_mps = std::numeric_limits<double>::quiet_NaN();  // the lower speed to simulate next, if any
  };
  // The lowest speed a stretch is simulated at: the search's minimum, a feature's own below it.
  const auto lowest_on = [&](std::size_t k) {
    return stretches[k].kind == StretchKind::kFeature ? options_.stretches.feature_min_speed_mps : v_min;
  };
  // A mode's cap on a stretch: its own, or the stretch's ceiling where lower.
  const auto cap_on = [&](std::size_t k, const ModeSetting& s) { return std::min(s.cap_mps, stretches[k].max_speed_mps); };
  // The limit a mode keeps on a stretch: its own, with a margin on a tile below the database.
  const auto limit_on = [&](std::size_t k, const ModeSetting& s) {
    return std::isfinite(stretches[k].max_speed_mps) ? s.reference_limit * (1.0 - options_.below_database_margin) : s.reference_limit;
  };
  const auto stand = [&](std::size_t k, const ModeSetting& s) {
    Standing st;
    const std::map<double, Point>& curve = curves[k];
    const double cap_mps = cap_on(k, s);
    std::vector<double> speeds;  // grid speeds within the cap and every point, ascending
    for (double g : grid) {
      if (g <= cap_mps) speeds.push_back(g);
    }
    for (const auto& entry : curve) {
      if (entry.first <= cap_mps) speeds.push_back(entry.first);
    }
    std::sort(speeds.begin(), speeds.end());
    speeds.erase(std::unique(speeds.begin(), speeds.end()), speeds.end());
    for (double v : speeds) {
      const auto found = curve.find(v);
      if (found == curve.end()) {
        st.complete = false;
        st.impossible = impossible[k].count(v) != 0;
        break;
      }
      const double index = s.Index(found->second.criteria);
      if (!(index <= limit_on(k, s))) {
        st.unsafe_v = v;
        st.unsafe_a = index;
        st.failure = found->second.failure;
        break;
      }
      st.safe_v = v;
      st.safe_a = index;
      st.safe_criteria = found->second.criteria;
    }
    // Above the limit at every speed simulated: next the search's minimum, then a feature's own lower one.
    if (std::isnan(st.safe_v) && !std::isnan(st.unsafe_v)) {
      for (const double lower : {v_min, lowest_on(k)}) {
        if (st.unsafe_v > lower && curve.count(lower) == 0) {
          st.needs_mps = lower;
          break;
        }
      }
    }
    return st;
  };

  // A group of stretches: its grid (nearest first, each from its lowest speed), the lowest speed where a
  // mode is above its limit at every grid speed, then the refinement between each mode's highest safe and
  // lowest unsafe speed.
  const double snap = 0.5 * search.speed_resolution_mps;
  const auto decide_group = [&](const std::vector<std::size_t>& group) {
    std::vector<std::pair<std::size_t, double>> wanted;
    for (std::size_t k : group) {
      const double ceiling_mps = stretches[k].max_speed_mps;
      for (double g : grid) {
        if (g < ceiling_mps) wanted.emplace_back(k, g);
      }
      if (ceiling_mps >= v_min && std::isfinite(ceiling_mps)) wanted.emplace_back(k, ceiling_mps);
    }
    run_batch(wanted, true);
    for (int step_down = 0; step_down < 2; ++step_down) {  // the search's minimum, then a feature's own
      wanted.clear();
      for (std::size_t k : group) {
        for (const ModeSetting& s : settings) {
          const double lower = stand(k, s).needs_mps;
          if (!std::isnan(lower) && std::find(wanted.begin(), wanted.end(), std::make_pair(k, lower)) == wanted.end()) {
            wanted.emplace_back(k, lower);
          }
        }
      }
      if (wanted.empty()) break;
      run_batch(wanted, false);
    }
    for (int round = 0; round < options_.refine_rounds; ++round) {
      wanted.clear();
      for (std::size_t k : group) {
        for (const ModeSetting& s : settings) {
          const Standing st = stand(k, s);
          if (std::isnan(st.safe_v) || std::isnan(st.unsafe_v)) continue;
          if (st.unsafe_v - st.safe_v < search.speed_resolution_mps) continue;
          if (st.safe_a >= limit_on(k, s) - search.tolerance_mps2) continue;
          const double low = st.safe_v, high = st.unsafe_v;
          double next = 0.5 * (low + high);
          if (std::isfinite(st.unsafe_a) && st.unsafe_a > st.safe_a) {
            next = low + (limit_on(k, s) - st.safe_a) * (high - low) / (st.unsafe_a - st.safe_a);
          }
          // Strictly inside the bracket, on the snap lattice so that modes asking alike share the run.
          next = std::clamp(next, low + 0.1 * (high - low), high - 0.1 * (high - low));
          next = std::round(next / snap) * snap;
          if (next <= low || next >= high) continue;
          if (std::find(wanted.begin(), wanted.end(), std::make_pair(k, next)) == wanted.end()) wanted.emplace_back(k, next);
        }
      }
      if (wanted.empty()) break;
      run_batch(wanted, false);
    }
  };
  // The features first: they are decided by simulation alone; then the tiles of the verification.
  for (StretchKind kind : {StretchKind::kFeature, StretchKind::kTile}) {
    std::vector<std::size_t> group;
    for (std::size_t k = 0; k < stretches.size(); ++k) {
      if (stretches[k].kind == kind) group.push_back(k);
    }
    if (!group.empty()) decide_group(group);
  }

  // Every mode's answer on every stretch.
  for (std::size_t k = 0; k < stretches.size(); ++k) {
    for (std::size_t m = 0; m < settings.size(); ++m) {
      const ModeSetting& s = settings[m];
      const Standing st = stand(k, s);
      StretchAnswer& answer = out.answers[k][m];
      SpeedSearchResult& result = answer.search;
      result.a_lim_mps2 = limit_on(k, s);
      const double cap_mps = cap_on(k, s);
      for (const auto& entry : curves[k]) {
        if (entry.first > cap_mps) continue;
        result.speeds_mps.push_back(entry.first);
        result.accels_mps2.push_back(s.Index(entry.second.criteria));
      }
      result.evaluations = static_cast<int>(result.speeds_mps.size());
      if (!result.speeds_mps.empty()) {
        result.v1_mps = result.speeds_mps[0];
        result.a1_mps2 = result.accels_mps2[0];
      }
      if (result.speeds_mps.size() > 1) {
        result.v2_mps = result.speeds_mps[1];
        result.a2_mps2 = result.accels_mps2[1];
      }
      result.deadline_hit = answer.deadline_hit = deadline_hit && !st.complete;
      answer.possible = !st.impossible;
      const bool cannot = std::isnan(st.safe_v) && st.unsafe_v == lowest_on(k) && st.failure.empty();
      if (cannot) {
        answer.answered = true;
        result.status = Status::Ok("limit exceeded at the lowest speed: cannot traverse");
        result.v_det_mps = 0.0;
        result.checked_below = result.converged = true;
        continue;
      }
      if (std::isnan(st.safe_v)) {
        answer.answered = false;
        answer.failed = !st.failure.empty();
        answer.reason = !st.failure.empty() ? "simulation failed at " + DescribeValue(st.unsafe_v) + " m/s: " + st.failure
                        : st.impossible     ? "the preview ends before the stretch can be simulated"
                        : answer.deadline_hit ? "time budget spent before any speed within the limit was simulated"
                                              : "no speed within the limit was simulated";
        result.status = Status::Failure(answer.reason);
        continue;
      }
      answer.answered = true;
      result.v_det_mps = st.safe_v;
      result.a_max_mps2 = st.safe_a;
      answer.at_answer = st.safe_criteria;
      result.checked_below = st.complete || !std::isnan(st.unsafe_v);
      result.converged = result.checked_below &&
                         (std::isnan(st.unsafe_v) || st.unsafe_v - st.safe_v < search.speed_resolution_mps ||
                          st.safe_a >= limit_on(k, s) - search.tolerance_mps2 || st.safe_v == cap_mps);
      result.status = Status::Ok(result.checked_below ? "" : "stands on the speeds simulated below one left out");
      if (!result.checked_below) answer.reason = st.impossible ? "the preview ends before a higher speed can be simulated"
                                                               : "the time budget left a higher speed unsimulated";
    }
  }
  Hold(settings, preview, &out, ws);
  return out;
}

// Where this decision's budget left a stretch's answer out or incomplete, the stretch's last complete
// answer for the same limit stands while the heights under it are within hold_height_tolerance_m of
// those it was simulated on; the workspace then keeps the complete answers of this preview's stretches.
// A simulation that failed is never replaced by a held answer.
void SpeedDecider::Hold(const std::vector<ModeSetting>& settings, const TrackProfiles& preview, Simulations* sims,
                        DecisionWorkspace* ws) const {
  const StretchOptions& o = options_.stretches;
  const double ds = preview.ds_m;
  const std::size_t n = preview.size();
  std::vector<HeldAnswer> kept;
  for (std::size_t k = 0; k < sims->stretches.size(); ++k) {
    const Stretch& stretch = sims->stretches[k];
    // The heights under the stretch: its cause range and min_run_in_m on either side, within the preview.
    const double from_s = std::max(stretch.begin_m - o.min_run_in_m, preview.s_start_m);
    const double to_s = std::min(stretch.end_m + o.min_run_in_m, preview.s_m(n - 1));
    const auto first = static_cast<std::size_t>(std::clamp(std::ceil((from_s - preview.s_start_m) / ds - 1e-6), 0.0, double(n - 1)));
    const auto last = static_cast<std::size_t>(std::clamp(std::floor((to_s - preview.s_start_m) / ds + 1e-6), 0.0, double(n - 1)));
    const long first_k = std::lround(preview.s_m(first) / ds);
    // A held answer of this stretch and limit whose heights cover these and lie within the tolerance.
    const auto matching = [&](const HeldAnswer& held, const ModeSetting& s) {
      if (held.kind != stretch.kind || held.begin_m != stretch.begin_m || held.end_m != stretch.end_m || held.ds_m != ds ||
          held.limits != s.limits || held.cap_mps != std::min(s.cap_mps, stretch.max_speed_mps) || held.first_k > first_k) {
        return false;
      }
      const auto offset = static_cast<std::size_t>(first_k - held.first_k);
      if (offset + (last - first + 1) > held.z_left_m.size()) return false;
      for (std::size_t i = first; i <= last; ++i) {
        const std::size_t j = offset + (i - first);
        if (!(std::abs(held.z_left_m[j] - preview.z_left_m[i]) <= o.hold_height_tolerance_m) ||
            !(std::abs(held.z_right_m[j] - preview.z_right_m[i]) <= o.hold_height_tolerance_m)) {
          return false;
        }
      }
      return true;
    };
    for (std::size_t m = 0; m < settings.size(); ++m) {
      StretchAnswer& answer = sims->answers[k][m];
      const bool complete = answer.answered && answer.search.checked_below;
      if (complete) {
        HeldAnswer held;
        held.kind = stretch.kind;
        held.begin_m = stretch.begin_m;
        held.end_m = stretch.end_m;
        held.limits = settings[m].limits;
        held.cap_mps = std::min(settings[m].cap_mps, stretch.max_speed_mps);
        held.ds_m = ds;
        held.first_k = first_k;
        held.z_left_m.assign(preview.z_left_m.begin() + first, preview.z_left_m.begin() + last + 1);
        held.z_right_m.assign(preview.z_right_m.begin() + first, preview.z_right_m.begin() + last + 1);
        held.search = answer.search;
        held.criteria = answer.at_answer;
        kept.push_back(std::move(held));
        continue;
      }
      if (!answer.deadline_hit || answer.failed) continue;
      for (const HeldAnswer& held : ws->held) {
        if (!matching(held, settings[m])) continue;
        answer.answered = true;
        answer.possible = true;
        answer.search = held.search;
        answer.at_answer = held.criteria;
        answer.reason = "held: its last complete answer (this decision's budget left its runs out; the heights "
                        "under it within " + DescribeValue(o.hold_height_tolerance_m) + " m of those)";
        kept.push_back(held);
        break;
      }
    }
  }
  ws->held = std::move(kept);
}

}  // namespace tsa
