// SpeedDecider: every mode's decision on an assessed preview: the stretches simulated once for all of
// them, then each mode's windows, braking envelope and commanded speed; an impassable stretch stops the
// vehicle before it.
#include <algorithm>
#include <cmath>
#include <limits>

#include "speed_decision_internal.h"
#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {

using decision_internal::CutPreview;
using decision_internal::KnownFraction;
using decision_internal::MaskStretches;
using decision_internal::SteadyNowS;

namespace {
void FallBack(const std::string& why, double speed_mps, double preview_length_m, ModeDecision* decision) {
  decision->source = LimitSource::kFallback;
  decision->max_speed_mps = speed_mps;
  decision->speed_at_point_estimate_mps = speed_mps;
  decision->reason = why;
  decision->degraded = true;
  decision->profile = SpeedProfile{{0.0, std::max(preview_length_m, 0.0)}, {speed_mps, speed_mps}};
}

// A feature's cause range touching a window counts; a tile must share some of the window's ground.
bool Overlaps(const Stretch& stretch, const SpeedWindow& window) {
  if (stretch.kind == StretchKind::kTile) return stretch.begin_m < window.s_end_m && stretch.end_m > window.s_start_m;
  return stretch.begin_m <= window.s_end_m && stretch.end_m >= window.s_start_m;
}

void AddNote(const std::string& note, std::string* reason) {
  if (note.empty() || reason->find(note) != std::string::npos) return;
  *reason = reason->empty() ? note : *reason + "; " + note;
}
}  // namespace

// Windows: each by the database at its own roughness (the discrete features taken out), capped by the
// simulated answer of every stretch that overlaps it; unknown stretches get the unknown-terrain speed.
// A stretch whose simulation could not answer caps its windows with the database's answer for the
// reduced limits (1 - unverified_margin) x each limit, a feature also with the unknown-terrain speed when
// nothing of its response is known. Then the braking envelope, the commanded speed, its predicted criteria
// and the one that binds.
void SpeedDecider::DecideWindows(const ModeSetting& setting, std::size_t m, const TrackProfiles& preview,
                                 const RoadAssessment& road, const std::vector<SpeedWindow>& windows,
                                 const std::vector<RoughnessBound>& window_roughness, const Simulations& sims,
                                 const SpeedSearchResult& by_database, bool at_point, ModeDecision* decision) const {
  if (windows.empty()) {
    FallBack("preview too short for a window", setting.unknown_speed_mps, road.preview_length_m, decision);
    return;
  }
  const double margin_limit = setting.reference_limit * (1.0 - options_.unverified_margin);
  LimitSource first_source = LimitSource::kDatabase;
  RoughnessBound first_roughness = setting.roughness;
  const StretchAnswer* first_binding = nullptr;
  bool first_verified = !sims.stretches.empty();
  bool first_has_tile = false;
  for (std::size_t j = 0; j < windows.size(); ++j) {
    const SpeedWindow& window = windows[j];
    double speed = setting.unknown_speed_mps;
    LimitSource source = LimitSource::kFallback;
    RoughnessBound window_s0 = setting.roughness;
    const StretchAnswer* binding = nullptr;
    if (KnownFraction(preview, window.first_sample, window.sample_count) < options_.min_valid_fraction) {
      AddNote("unknown stretches in the window at s = " + DescribeValue(window.s_start_m) + " m", &decision->reason);
      if (j == 0) first_verified = false;
    } else {
      window_s0 = window_roughness[j];
      bool below_database = false;
      const SpeedSearchResult window_db = WindowDatabaseSearch(setting, window_s0, at_point, &below_database);
      if (window_db.status.ok) {
        speed = window_db.v_det_mps;
        source = LimitSource::kDatabase;
      } else if (by_database.status.ok) {
        speed = by_database.v_det_mps;
        source = LimitSource::kDatabase;
      }
      // The database holds no speed below its lowest: where that speed is already over the limits (and the
      // road is not beyond the vehicle), the window may go as fast as the simulations of a tile and of
      // every other stretch over it allow, up to that lowest speed; without them it keeps the database's 0.
      if (below_database) {
        speed = std::min(database_.speeds_mps().front(), setting.cap_mps);
        source = LimitSource::kSimulation;
      }
      bool simulated_over = false, all_simulated = true;
      for (std::size_t k = 0; k < sims.stretches.size(); ++k) {
        const Stretch& stretch = sims.stretches[k];
        if (!Overlaps(stretch, window)) continue;
        if (std::isfinite(stretch.max_speed_mps) && !below_database) continue;  // it answers below the database only
        if (j == 0 && stretch.kind == StretchKind::kTile) first_has_tile = true;
        const StretchAnswer& answer = sims.answers[k][m];
        const std::string where = (stretch.kind == StretchKind::kTile ? "tile " : "feature ") + DescribeValue(stretch.begin_m) +
                                  ".." + DescribeValue(stretch.end_m) + " m";
        all_simulated = all_simulated && answer.answered;
        if (answer.answered) {
          if (stretch.kind == StretchKind::kTile) simulated_over = true;
          const double allowed_mps = answer.search.v_det_mps / (1.0 + options_.speed_tracking_margin);
          if (allowed_mps <= speed) {
            speed = allowed_mps;
            source = LimitSource::kSimulation;
            binding = &answer;
          }
          if (!answer.reason.empty()) AddNote(where + ": " + answer.reason, &decision->reason);
          continue;
        }
        if (!answer.possible && stretch.kind == StretchKind::kTile) continue;  // the preview's tail: the database's
        if (j == 0) first_verified = false;
        if (!answer.possible) {
          // A feature too near the preview's end to be simulated yet: no more than the unknown-terrain speed
          // over it; the braking envelope carries it back.
          if (setting.unknown_speed_mps < speed) {
            speed = setting.unknown_speed_mps;
            source = LimitSource::kFallback;
          }
          AddNote(where + ": " + answer.reason + ", the unknown-terrain speed over it", &decision->reason);
          continue;
        }
        // The simulation could not answer (it failed, or the budget left it out): the database's answer
        // for the reduced limit, never more than the database gives; with nothing known of a feature's
        // response, no more than the unknown-terrain speed either.
        const SpeedSearchResult margin =
            DatabaseSearch(setting, margin_limit, setting.db_cap_mps, window_s0, setting.v1_mps, at_point, nullptr);
        double capped = margin.status.ok ? margin.v_det_mps : 0.0;
        if (stretch.kind == StretchKind::kFeature) {
          if (by_database.status.ok) capped = std::min(capped, by_database.v_det_mps);
          capped = std::min(capped, setting.unknown_speed_mps);
        }
        if (capped < speed || stretch.kind == StretchKind::kFeature) {
          speed = std::min(speed, capped);
          source = stretch.kind == StretchKind::kFeature ? LimitSource::kFallback : LimitSource::kDatabase;
        }
        decision->degraded = true;
        AddNote(where + " unverified (" + answer.reason + "): the database's answer with margin " +
                    DescribeValue(options_.unverified_margin) +
                    (stretch.kind == StretchKind::kFeature ? ", at most the unknown-terrain speed" : ""),
                &decision->reason);
      }
      if (below_database) {
        if (simulated_over && all_simulated) {
          AddNote("below the database's lowest speed at s = " + DescribeValue(window.s_start_m) + " m: the simulated answer",
                  &decision->reason);
        } else {
          speed = 0.0;
          source = LimitSource::kDatabase;
          binding = nullptr;
        }
      }
    }
    decision->windows.s_start_m.push_back(window.s_start_m);
    decision->windows.s_end_m.push_back(window.s_end_m);
    decision->windows.speed_mps.push_back(std::max(speed, 0.0));
    if (j == 0) {
      first_source = source;
      first_roughness = window_s0;
      first_binding = binding;
    }
  }
  decision->profile = BrakingEnvelope(decision->windows, options_.a_brake_mps2, options_.profile_ds_m);
  decision->max_speed_mps = std::min(SpeedAt(decision->profile, decision_internal::VehicleS(preview)), setting.cap_mps);
  decision->source = first_source;
  // Verified: every stretch that can be simulated on this preview has its simulated answer (one the
  // preview's end cuts is simulated once more of it is seen; until then its windows are capped as above),
  // and with verification a tile covers the first window.
  bool all_answered = !sims.stretches.empty();
  for (std::size_t k = 0; k < sims.stretches.size(); ++k) {
    if (std::isfinite(sims.stretches[k].max_speed_mps)) continue;  // windows below the database: 0 unless answered
    const StretchAnswer& answer = sims.answers[k][m];
    all_answered = all_answered && (answer.answered || !answer.possible);
  }
  decision->verified = all_answered && first_verified && (!options_.verify || first_has_tile);
  decision->search = first_binding != nullptr ? first_binding->search : by_database;
  decision->predicted = RideCriteriaValues{};
  RideCriterion binding_criterion = setting.limits.front().criterion;
  bool bound = false;
  if (first_binding != nullptr) {
    decision->predicted = first_binding->at_answer;
    bound = !std::isnan(setting.Index(decision->predicted, &binding_criterion));
  } else if (first_source == LimitSource::kDatabase) {
    const double speed = std::max(decision->max_speed_mps, database_.speeds_mps().front());
    for (const RideCriterion c : AllRideCriteria()) {
      if (!database_.HasCriterion(c)) continue;
      const DatabaseRead read = Read(c, first_roughness, at_point);
      const AccelLookupResult at_speed = database_.Lookup(speed, read.s0_micro_m3, read.options);
      if (at_speed.status.ok) decision->predicted.Set(c, at_speed.a_mps2);
    }
    bound = !std::isnan(setting.Index(decision->predicted, &binding_criterion));
  }
  decision->predicted_accel_mps2 = decision->predicted.Get(RideCriterion::kPeak);
  decision->binding_criterion = bound ? CriterionKey(binding_criterion) : "";
}

std::vector<ModeDecision> SpeedDecider::DecidePassable(const std::vector<const OperationMode*>& modes,
                                                       const TrackProfiles& preview, const RoadAssessment& road,
                                                       DecisionWorkspace* ws, SimulationCounts* counts) const {
  std::vector<ModeDecision> decisions(modes.size());
  std::vector<ModeSetting> settings;
  std::vector<std::size_t> active;  // modes that go on to the search
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const ModeSetting setting = Setting(*modes[m], road);
    ModeDecision& decision = decisions[m];
    decision.status = Status::Ok();
    decision.mode = modes[m]->name;
    decision.accel_limit_mps2 = modes[m]->accel_limit_mps2;
    decision.limits = setting.limits;
    decision.confidence = options_.confidence;
    decision.speed_cap_mps = setting.cap_mps;
    std::string why;
    if (!road.status.ok) {
      why = "road not assessed: " + road.status.reason;
    } else if (setting.cap_mps < options_.search.min_speed_mps) {
      why = "speed cap below the minimum speed of the search";
    }
    if (!why.empty()) {
      FallBack(why, setting.unknown_speed_mps, road.preview_length_m, &decision);
      continue;
    }
    settings.push_back(setting);
    active.push_back(m);
  }
  if (active.empty()) return decisions;

  // The stretches to simulate: the discrete features on this preview (it ends before an impassable
  // stretch, which has its own speed) and, with verification, tiles covering it.
  const double s_first = preview.s_start_m, s_last = preview.s_m(preview.size() - 1);
  std::vector<Stretch> stretches;
  for (const Stretch& stretch : road.discrete_stretches) {
    if (stretch.begin_m <= s_last) stretches.push_back(stretch);
  }
  // The windows along the path and their roughness, shared by the modes.
  if (!road.discrete_stretches.empty()) MaskStretches(preview, road.discrete_stretches, &ws->masked_preview);
  const std::vector<SpeedWindow> windows = SplitIntoPathWindows(preview, options_.windows);
  const std::vector<RoughnessBound> window_roughness = WindowRoughnesses(
      road.discrete_stretches.empty() ? preview : ws->masked_preview, windows, decision_internal::RoadRoughness(road), ws);
  // Tiles: with verification, covering the preview; without it, over the windows below the database in
  // some mode, simulated up to the database's lowest speed only.
  const auto add_tiles = [&](double from_m, double to_m, double tile_m, double max_speed_mps) {
    for (double t = std::floor(from_m / tile_m) * tile_m; t < to_m; t += tile_m) {
      if (!stretches.empty() && stretches.back().kind == StretchKind::kTile && stretches.back().begin_m >= t) continue;
      Stretch tile;
      tile.kind = StretchKind::kTile;
      tile.begin_m = t;
      tile.end_m = t + tile_m;
      tile.max_speed_mps = max_speed_mps;
      stretches.push_back(tile);
    }
  };
  if (options_.verify) {
    add_tiles(s_first, s_last, options_.stretches.tile_length_m, std::numeric_limits<double>::infinity());
  } else {
    for (std::size_t j = 0; j < windows.size(); ++j) {
      if (KnownFraction(preview, windows[j].first_sample, windows[j].sample_count) < options_.min_valid_fraction) continue;
      bool below = false;
      for (std::size_t i = 0; i < settings.size() && !below; ++i) WindowDatabaseSearch(settings[i], window_roughness[j], false, &below);
      if (below) {
        add_tiles(windows[j].s_start_m, std::min(windows[j].s_end_m, s_last), options_.stretches.below_database_tile_length_m,
                  database_.speeds_mps().front());
      }
    }
  }
  std::stable_sort(stretches.begin(), stretches.end(), [](const Stretch& a, const Stretch& b) { return a.begin_m < b.begin_m; });
  bool below_database_tiles = false;
  for (const Stretch& stretch : stretches) below_database_tiles = below_database_tiles || std::isfinite(stretch.max_speed_mps);
  const bool bridge = below_database_tiles && !road.discrete_stretches.empty();
  if (bridge) decision_internal::BridgeStretches(preview, road.discrete_stretches, &ws->bridged_preview);
  const Simulations sims = Simulate(settings, preview, stretches, bridge ? &ws->bridged_preview : nullptr, ws);
  counts->stretches += sims.counts.stretches;
  counts->runs += sims.counts.runs;
  counts->reused += sims.counts.reused;
  counts->skipped += sims.counts.skipped;
  counts->simulated_s += sims.counts.simulated_s;

  for (std::size_t i = 0; i < active.size(); ++i) {
    const ModeSetting& setting = settings[i];
    ModeDecision& decision = decisions[active[i]];
    // The decision at the confidence, and the same at the point estimate beside it.
    SpeedSearchResult by_database, by_database_at_point;
    std::string beyond_database;  // why the database says the vehicle cannot traverse, where it does
    if (setting.db_cap_mps >= options_.search.min_speed_mps) {
      by_database = DatabaseSearch(setting, setting.reference_limit, setting.db_cap_mps, setting.roughness, setting.v1_mps, false,
                                   &beyond_database);
      by_database_at_point =
          DatabaseSearch(setting, setting.reference_limit, setting.db_cap_mps, setting.roughness, setting.v1_mps, true, nullptr);
    } else {
      by_database.status = by_database_at_point.status = Status::Failure("database top speed below the minimum speed");
    }
    if (stretches.empty() && !by_database.status.ok) {
      decision.search = by_database;
      FallBack("database: " + by_database.status.reason, setting.unknown_speed_mps, road.preview_length_m, &decision);
      continue;
    }
    ModeDecision at_point = decision;
    DecideWindows(setting, i, preview, road, windows, window_roughness, sims, by_database_at_point, true, &at_point);
    decision.speed_at_point_estimate_mps = at_point.max_speed_mps;
    DecideWindows(setting, i, preview, road, windows, window_roughness, sims, by_database, false, &decision);
    if (decision.max_speed_mps == 0.0 && !beyond_database.empty() && decision.source == LimitSource::kDatabase) {
      AddNote("cannot traverse: " + beyond_database, &decision.reason);
    }
  }
  return decisions;
}

std::vector<ModeDecision> SpeedDecider::DecideModes(const std::vector<const OperationMode*>& modes,
                                                    const TrackProfiles& preview, const RoadAssessment& road,
                                                    DecisionWorkspace* ws, SimulationCounts* counts) const {
  Bind(ws);
  const double start_s = SteadyNowS();
  if (road.impassable.empty()) {
    std::vector<ModeDecision> decisions = DecidePassable(modes, preview, road, ws, counts);
    for (ModeDecision& decision : decisions) decision.solve_time_s = SteadyNowS() - start_s;
    return decisions;
  }
  // The ground before the stop by itself; then speed 0 from the stop to the end of the preview, and the
  // braking envelope brings the vehicle to rest before it.
  const double s_first = preview.s_start_m, s_last = preview.s_m(preview.size() - 1);
  const double s_vehicle = decision_internal::VehicleS(preview);
  const double s_stop = std::max(s_first, road.stop_s_m);
  CutPreview(preview, road.stop_s_m, &ws->passable_preview);
  std::vector<ModeDecision> decisions;
  if (s_stop > s_first && ws->passable_preview.size() >= 2) {
    const TrackProfiles passable = ws->passable_preview;
    decisions = DecidePassable(modes, passable, road, ws, counts);
  } else {
    for (const OperationMode* mode : modes) {
      ModeDecision decision;
      decision.mode = mode->name;
      decision.accel_limit_mps2 = mode->accel_limit_mps2;
      decision.limits = ModeLimits(*mode);
      decision.confidence = options_.confidence;
      decision.speed_cap_mps = std::min(mode->speed_cap_mps, simulator_.model().params().speed_limit_mps);
      decision.source = LimitSource::kFallback;
      decisions.push_back(decision);
    }
  }
  std::string reason = "impassable: " + road.impassable.front().Describe();
  if (road.impassable.size() > 1) reason += " (and " + std::to_string(road.impassable.size() - 1) + " more stretches)";
  reason += "; stop before s = " + DescribeValue(s_stop) + " m";
  for (ModeDecision& decision : decisions) {
    if (decision.windows.speed_mps.empty() && s_stop > s_first) {  // the passable part fell back to one speed
      decision.windows.s_start_m.push_back(s_first);
      decision.windows.s_end_m.push_back(s_stop);
      decision.windows.speed_mps.push_back(decision.max_speed_mps);
    }
    decision.windows.s_start_m.push_back(s_stop);
    decision.windows.s_end_m.push_back(std::max(s_stop, s_last));
    decision.windows.speed_mps.push_back(0.0);
    decision.profile = BrakingEnvelope(decision.windows, options_.a_brake_mps2, options_.profile_ds_m);
    // A stop at or behind the vehicle: 0 (not the envelope read between its samples).
    decision.max_speed_mps = s_stop <= s_vehicle ? 0.0 : std::min(SpeedAt(decision.profile, s_vehicle), decision.speed_cap_mps);
    // The point estimate's speed under the same stop: its own, or the stop's envelope where lower.
    const WindowSpeeds stop{{s_first, s_stop}, {s_stop, std::max(s_stop, s_last)}, {decision.speed_cap_mps, 0.0}};
    decision.speed_at_point_estimate_mps = std::min(decision.speed_at_point_estimate_mps,
                                                    SpeedAt(BrakingEnvelope(stop, options_.a_brake_mps2, options_.profile_ds_m), s_vehicle));
    decision.reason = decision.reason.empty() ? reason : reason + "; " + decision.reason;
    decision.solve_time_s = SteadyNowS() - start_s;
    decision.status = Status::Ok();
  }
  return decisions;
}

ModeDecision SpeedDecider::DecideMode(const OperationMode& mode, const TrackProfiles& preview, const RoadAssessment& road,
                                      DecisionWorkspace* ws, SimulationCounts* counts) const {
  SimulationCounts own;
  return DecideModes({&mode}, preview, road, ws, counts != nullptr ? counts : &own).front();
}

}  // namespace tsa
