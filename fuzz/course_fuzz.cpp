// Course YAML text -> ParseCourse (never throws), then, for a course short enough to lay out quickly,
// CourseLayout::Build (never throws). A refused course gives a reason; an accepted one is valid, has a
// finite positive length, and its layout (when it is laid out) has finite track heights every ds_m over
// the whole length, finite poses at both ends and a local grid of its start (for a track width up to 10 m).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input.h"
#include "terrain_speed_arbiter/core/course/course.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tsa_fuzz::PropertyFailed;
  const tsa::CourseLoadResult loaded = tsa::ParseCourse(std::string(reinterpret_cast<const char*>(data), size));
  if (!loaded.status.ok) {
    if (loaded.status.reason.empty()) PropertyFailed("refused course", "no reason given");
    return 0;
  }
  const tsa::Course& course = loaded.course;
  std::string why;
  if (!course.IsValid(&why)) PropertyFailed("accepted course", "not valid: " + why);
  const double length_m = course.length_m();
  if (!(std::isfinite(length_m) && length_m > 0.0)) PropertyFailed("accepted course", "length not finite and > 0");
  // Laying out costs a road generation per random stretch: only short, coarse courses (the seeds' kind).
  if (length_m > 300.0 || course.ds_m < 0.02) return 0;
  const tsa::CourseLayoutResult built = tsa::CourseLayout::Build(course);
  if (!built.status.ok) {
    if (built.status.reason.empty()) PropertyFailed("refused layout", "no reason given");
    return 0;
  }
  const tsa::CourseLayout& layout = built.layout;
  const tsa::TrackProfiles& profiles = layout.Profiles();
  if (profiles.size() < 2 || !(profiles.length_m() <= layout.length_m() + 1e-9) ||
      !(profiles.length_m() > layout.length_m() - course.ds_m - 1e-9)) {
    PropertyFailed("layout", "profiles do not cover the course every ds_m");
  }
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    if (!std::isfinite(profiles.z_left_m[i]) || !std::isfinite(profiles.z_right_m[i])) {
      PropertyFailed("layout", "a non-finite track height");
    }
  }
  for (const double s : {0.0, layout.length_m()}) {
    const tsa::CoursePose pose = layout.PoseAt(s);
    if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.heading_rad)) {
      PropertyFailed("layout", "a non-finite pose");
    }
  }
  // A band a few metres wide stays far within the grid's cell limit (wider ones are refused by a throw).
  if (course.track_width_m <= 10.0) {
    const tsa::HeightGrid grid = layout.LocalGrid(0.0, std::min(layout.length_m(), 20.0), 0.2, 0.5);
    if (grid.size_x() == 0 || grid.size_y() == 0) PropertyFailed("layout", "an empty local grid");
  }
  return 0;
}
