#include "terrain_speed_arbiter/core/decision/passability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/dynamics/simulator.h"

namespace tsa {
namespace {

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[160];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

// The push a wheel of load 1 needs to roll onto a step of height h (its own traction at the edge included),
// against what the other wheels give per unit load.
bool CanClimb(double h, double r, double mu, double other_wheels_per_load) {
  const double cos_theta = 1.0 - h / r;
  if (!(cos_theta > 0.0)) return false;
  const double tan_theta = std::sqrt(1.0 - cos_theta * cos_theta) / cos_theta;
  return (tan_theta - mu) / (1.0 + mu * tan_theta) <= mu * other_wheels_per_load;
}

bool IsStepKind(RoadFeatureKind kind) { return kind == RoadFeatureKind::kStepUp || kind == RoadFeatureKind::kStepDown; }

// Contiguous runs of samples where |value| > limit, as stretches.
void AddRuns(const TrackProfiles& p, const std::vector<double>& values, double limit, const char* quantity,
             std::vector<ImpassableStretch>* out) {
  std::size_t i = 0;
  const std::size_t n = std::min(values.size(), p.size());
  while (i < n) {
    if (!(std::abs(values[i]) > limit)) {
      ++i;
      continue;
    }
    ImpassableStretch stretch;
    stretch.quantity = quantity;
    stretch.limit = limit;
    stretch.s_start_m = p.s_m(i);
    while (i < n && std::abs(values[i]) > limit) {
      stretch.value = std::max(stretch.value, std::abs(values[i]));
      stretch.s_end_m = p.s_m(i);
      ++i;
    }
    out->push_back(stretch);
  }
}

}  // namespace

std::string ImpassableStretch::Describe() const {
  const bool slope = quantity == "grade" || quantity == "cross slope";
  if (slope) {
    return quantity + Format(" of %.1f deg at s = %.1f", RadToDeg(value), s_start_m) +
           Format("-%.1f m (limit %.1f deg)", s_end_m, RadToDeg(limit));
  }
  return quantity + Format(" of %.2f m at s = %.1f", value, s_start_m) + Format("-%.1f m (limit %.2f m)", s_end_m, limit);
}

PassabilityLimitsResult DerivePassabilityLimits(const VehicleModel& model) {
  PassabilityLimitsResult result;
  const VehicleParams& p = model.params();
  const RestResult rest = SolveRestOnFlatGround(model);
  if (!rest.status.ok) {
    result.status = Status::Failure("passability needs the vehicle's rest on flat ground: " + rest.status.reason);
    return result;
  }
  PassabilityLimits& limits = result.limits;
  const double r = p.wheel_radius_m, mu = p.tyre_friction;
  const double weight = model.total_mass_kg() * p.gravity_mps2;

  // The geometry at rest (level, arms at the solved angles): wheel centres, the whole vehicle's centre of mass.
  double com_x = 0.0, com_z = p.chassis_mass_kg * rest.com_height_m;  // mass-weighted sums; the chassis at x = 0
  double front_x = -1e300, rear_x = 1e300, max_load = 0.0, lowest_chassis_z = 1e300;
  std::array<double, kNumWheels> axle_x{};
  for (int i = 0; i < kNumWheels; ++i) {
    const double angle = p.arm_nominal_angle_rad - rest.arm_angle_rad[i];  // below the chassis plane
    const Eigen::Vector3d& pivot = p.pivot_m[i];
    const double ax = pivot.x() - p.arm_length_m * std::cos(angle);
    const double az = rest.com_height_m + pivot.z() - p.arm_length_m * std::sin(angle);
    const double arm_x = pivot.x() - p.arm_com_fraction * p.arm_length_m * std::cos(angle);
    const double arm_z = rest.com_height_m + pivot.z() - p.arm_com_fraction * p.arm_length_m * std::sin(angle);
    com_x += p.arm_mass_kg * arm_x + p.wheel_mass_kg * ax;
    com_z += p.arm_mass_kg * arm_z + p.wheel_mass_kg * az;
    axle_x[i] = ax;
    front_x = std::max(front_x, ax);
    rear_x = std::min(rear_x, ax);
    max_load = std::max(max_load, rest.tyre_load_n[i]);
    lowest_chassis_z = std::min(lowest_chassis_z, rest.com_height_m + pivot.z());
  }
  com_x /= model.total_mass_kg();
  com_z /= model.total_mass_kg();
  double spacing = 0.0;
  for (int side = 0; side < 2; ++side) {
    std::vector<double> xs;
    for (int i = 0; i < kNumWheels; ++i) {
      if (IsLeftWheel(i) == (side == 0)) xs.push_back(axle_x[i]);
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 1; k < xs.size(); ++k) spacing = std::max(spacing, xs[k] - xs[k - 1]);
  }
  limits.wheel_radius_m = r;
  limits.axle_spacing_m = spacing;
  limits.front_axle_ahead_m = front_x;
  limits.rear_axle_behind_m = -rear_x;
  limits.slope_window_m = front_x - rear_x;
  const double track_width = std::abs(p.pivot_m[0].y() - p.pivot_m[3].y());

  std::string& text = limits.description;
  const auto stated_or = [&text](double stated, double derived, const std::string& name, const std::string& how,
                                 bool degrees) {
    const bool given = !std::isnan(stated);
    const double value = given ? stated : derived;
    text += name + " " + (degrees ? Format("%.1f deg", RadToDeg(value)) : Format("%.3f m", value)) +
            (given ? " (stated in the vehicle file)" : " (derived: " + how + ")") + "\n";
    return value;
  };

  // Step up: 0.9 r, or the largest height the other wheels can push the most loaded one onto.
  double step_up = 0.9 * r;
  const double others = (weight - max_load) / max_load;
  if (!CanClimb(step_up, r, mu, others)) {
    double low = 0.0, high = step_up;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (low + high);
      (CanClimb(mid, r, mu, others) ? low : high) = mid;
    }
    step_up = low;
  }
  limits.max_step_up_m = stated_or(p.passability.max_step_up_m, step_up, "max_step_up", "0.9 wheel radius, traction holds",
                                   false);
  limits.max_step_down_m = stated_or(p.passability.max_step_down_m, 0.9 * r, "max_step_down", "0.9 wheel radius", false);

  const double com_height = com_z;  // above the flat ground at z = 0
  const double sliding = std::atan(mu);
  const double drive_ratio = kNumWheels * p.drive_torque_limit_nm / (r * weight);
  const double driving = drive_ratio >= 1.0 ? 0.5 * kPi : std::asin(drive_ratio);
  const double tipping_pitch = std::atan(std::min(front_x - com_x, com_x - rear_x) / com_height);
  const double grade = std::min({sliding, driving, tipping_pitch});
  limits.max_grade_rad = stated_or(
      p.passability.max_grade_rad, grade, "max_grade",
      Format("friction %.1f deg, drive torque %.1f deg, tipping %.1f deg", RadToDeg(sliding), RadToDeg(driving),
             RadToDeg(tipping_pitch)),
      true);
  const double tipping_roll = std::atan(0.5 * track_width / com_height);
  limits.max_cross_slope_rad =
      stated_or(p.passability.max_cross_slope_rad, std::min(sliding, tipping_roll), "max_cross_slope",
                Format("friction %.1f deg, tipping %.1f deg", RadToDeg(sliding), RadToDeg(tipping_roll)), true);
  limits.ground_clearance_m = stated_or(p.passability.ground_clearance_m, lowest_chassis_z, "ground_clearance",
                                        "the arm pivots' height at rest", false);
  result.status = Status::Ok();
  return result;
}

std::vector<ImpassableStretch> FindImpassableStretches(const TrackProfiles& profiles, const RoadFeatures& features,
                                                       const PassabilityLimits& limits) {
  std::vector<ImpassableStretch> out;
  const double r = limits.wheel_radius_m;
  // Steps, bumps and potholes: the ground a wheel covers around the detector's maximum.
  for (const RoadFeature& f : features.features) {
    double limit = limits.max_step_up_m;  // a bump is climbed
    const char* quantity = "bump";
    if (f.kind == RoadFeatureKind::kStepUp) {
      quantity = "step up";
    } else if (f.kind == RoadFeatureKind::kStepDown) {
      quantity = "step down";
      limit = limits.max_step_down_m;
    } else if (f.kind == RoadFeatureKind::kPothole) {  // driven into and climbed out of
      quantity = "pothole";
      limit = std::min(limits.max_step_up_m, limits.max_step_down_m);
    }
    if (!(f.height_m > limit)) continue;
    const double half = IsStepKind(f.kind) ? r : 2.0 * r;
    out.push_back({f.s_m - half, f.s_m + half, quantity, f.height_m, limit});
  }
  // Grades, cross slopes and the belly: their windows (the axles' spans) read a step as a steep slope or a
  // ridge under the belly; where a step or bump beyond its own limit is there already, such a reading adds
  // nothing and is dropped.
  std::vector<ImpassableStretch> spans;
  AddRuns(profiles, features.grade_rad, limits.max_grade_rad, "grade", &spans);
  AddRuns(profiles, features.cross_slope_rad, limits.max_cross_slope_rad, "cross slope", &spans);

  // High-centering: ground above the line between two consecutive axles, outside the tyres' footprints.
  const double ds = profiles.ds_m;
  const std::size_t n = profiles.size();
  const std::size_t span = static_cast<std::size_t>(std::llround(limits.axle_spacing_m / ds));
  const std::size_t skip = static_cast<std::size_t>(std::ceil(r / ds));
  if (span > 2 * skip + 1 && n > span) {
    std::vector<double> excess(n, 0.0);
    for (int track = 0; track < (profiles.single_track ? 1 : 2); ++track) {
      const std::vector<double>& z = track == 0 ? profiles.z_left_m : profiles.z_right_m;
      for (std::size_t a = 0; a + span < n; ++a) {
        const double za = z[a], zb = z[a + span];
        if (!std::isfinite(za) || !std::isfinite(zb)) continue;
        for (std::size_t k = a + skip; k + skip <= a + span; ++k) {
          if (!std::isfinite(z[k])) continue;
          const double line = za + (zb - za) * static_cast<double>(k - a) / static_cast<double>(span);
          excess[k] = std::max(excess[k], z[k] - line);
        }
      }
    }
    AddRuns(profiles, excess, limits.ground_clearance_m, "ground clearance", &spans);
  }
  const std::size_t obstacles = out.size();
  for (const ImpassableStretch& span : spans) {
    bool covered = false;
    for (std::size_t k = 0; k < obstacles && !covered; ++k) {
      covered = span.s_start_m <= out[k].s_end_m + limits.slope_window_m &&
                span.s_end_m >= out[k].s_start_m - limits.slope_window_m;
    }
    if (!covered) out.push_back(span);
  }
  std::sort(out.begin(), out.end(), [](const ImpassableStretch& a, const ImpassableStretch& b) { return a.s_start_m < b.s_start_m; });
  return out;
}

}  // namespace tsa
