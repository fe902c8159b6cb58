// A test course: a long path (kilometres) made of stretches (random road, bump, step, pothole, grade),
// read from a YAML file (format terrain_speed_arbiter/course) and laid out as left and right wheel-track
// heights along a curving centreline in the world frame (doc/course.md).
//
// Every stretch starts at the height where the one before it ended on each track (the carried level), so
// the tracks are continuous between stretches; only steps and pothole edges are vertical. A random
// surface depends on its own stretch alone (seed, S(Omega0), length, ds, coherence, track width), so
// editing one stretch leaves the shape of every other stretch's road as it was.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"
#include "terrain_speed_arbiter/core/terrain/height_grid.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {

/// What a stretch carries besides its surface.
enum class StretchType {
  kRoad,     ///< a random surface only
  kBump,     ///< a bump (cosine or half-round) that returns to the level after it
  kStep,     ///< a vertical step; the new level persists for the rest of the course
  kPothole,  ///< a hole with vertical edges and a flat bottom
  kGrade,    ///< a constant grade; the rise persists for the rest of the course
};

/// "road", "bump", "step", "pothole", "grade".
const char* StretchTypeName(StretchType type);

/// A stretch's random surface (absent = flat).
struct StretchSurface {
  bool random = false;       ///< false: flat (the fields below are unused)
  char road_class = '\0';    ///< paper class 'A'..'H' when given by class, '\0' when given by s0
  int sub_level = 0;         ///< 1..6 with a class, 0 = the class average (or given by s0)
  double s0_micro_m3 = 0.0;  ///< S(Omega0) the road is generated with [1e-6 m^3], finite, > 0
  std::uint64_t seed = 0;    ///< seed of the road generator
};

/// One stretch of the course. Feature fields are used by their type only; positions are from the
/// stretch's start [m].
struct CourseStretch {
  StretchType type = StretchType::kRoad;
  std::string name;       ///< may be empty
  double length_m = 0.0;  ///< length along the centreline [m], finite, > 0
  /// Heading change over the stretch [rad], spread uniformly (constant curvature turn_rad / length_m,
  /// positive to the left); |turn_rad| / length_m <= 1 / track_width_m.
  double turn_rad = 0.0;
  StretchSurface surface;
  double height_m = 0.0;          ///< bump: height [m] > 0; step: rise [m], nonzero (negative: a step down)
  double depth_m = 0.0;           ///< pothole: depth [m] > 0
  double feature_length_m = 0.0;  ///< bump / pothole: length along the path [m], in (0, length_m)
  double at_m = 0.0;              ///< bump / pothole / step: where the feature starts [m]; it fits in the stretch
  BumpShape shape = BumpShape::kCosine;  ///< bump: kCosine or kHalfRound
  BumpTracks side = BumpTracks::kBoth;   ///< bump / pothole / step: the track(s) that carry it
  double grade_percent = 0.0;            ///< grade: rise per length [%], |grade_percent| <= kMaxCourseGradePercent
};

/// Steepest grade a grade stretch may have [%].
constexpr double kMaxCourseGradePercent = 60.0;
/// A random surface is faded in from the carried level over this length [m] (or the whole stretch when shorter).
constexpr double kCourseFadeIn_m = 5.0;
/// Largest number of profile samples a course may have (total length / ds).
constexpr double kMaxCourseSamples = 1e7;

/// A course: where it starts, how its profile is sampled, and its stretches in order.
struct Course {
  std::string name;
  double ds_m = 0.05;                                 ///< profile sample spacing [m], in (0, 0.5]
  double start_x_m = 0.0;                             ///< centreline start in the world frame [m]
  double start_y_m = 0.0;                             ///< [m]
  double start_heading_rad = 0.0;                     ///< initial heading, counter-clockwise from +x [rad], finite
  CoherenceModel coherence = CoherenceModel::kAmmon;  ///< kAmmon or kIsotropic: left/right coherence of the roads
  double track_width_m = 0.0;  ///< distance between the wheel tracks [m], finite, > 0 (reference vehicle: 1.6)
  std::vector<CourseStretch> stretches;  ///< non-empty, in order along the path

  /// Sum of the stretch lengths [m].
  double length_m() const;
  /// True when every field is in range and every feature fits in its stretch; else `why` names the
  /// field as the file does ("course.stretches[3] (bump 'speed bump'): bump_length_m: expected ...").
  bool IsValid(std::string* why) const;
};

/// "stretches[k] (type 'name')", or "stretches[k] (type)" for an unnamed stretch (k from 0).
std::string StretchLabel(const Course& course, std::size_t index);

/// Result of reading a course.
struct CourseLoadResult {
  Status status;  ///< failure naming the field (and the stretch) on any bad input
  Course course;  ///< valid only when status.ok
};

/// Parses course YAML text (format terrain_speed_arbiter/course, format_version 1). Never throws:
/// malformed YAML, unknown keys, missing or out-of-range fields come back in the status.
CourseLoadResult ParseCourse(const std::string& yaml_text);
/// Reads and parses a course file.
CourseLoadResult LoadCourse(const std::string& path);

/// A centreline pose in the world frame.
struct CoursePose {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;  ///< counter-clockwise from +x [rad] (not wrapped)
};

/// Left and right track heights at one arc length [m].
struct TrackHeights {
  double left_m = 0.0;
  double right_m = 0.0;
};

/// Where one stretch lies on the course.
struct StretchSpan {
  double s_begin_m = 0.0;        ///< arc length of its start [m]
  double s_end_m = 0.0;          ///< arc length of its end [m] (the next stretch's start)
  CoursePose start;              ///< centreline pose at its start
  double curvature_per_m = 0.0;  ///< turn_rad / length_m [1/m], positive to the left
  /// Carried level at its start on each track [m]: where the stretch before ended.
  double level_left_m = 0.0;
  double level_right_m = 0.0;
};

struct CourseLayoutResult;

/// A course laid out: centreline geometry (exact on its constant-curvature arcs) and track heights.
/// Built by CourseLayout::Build; immutable after that, so one layout serves many threads.
class CourseLayout {
 public:
  /// Lays out `course`: refuses an invalid course (Course::IsValid) and a path that crosses itself or
  /// passes closer to itself than the track width (points more than pi * track width apart in arc
  /// length, checked on points every kSelfCrossingSpacing_m), naming both stretches. Never throws.
  static CourseLayoutResult Build(const Course& course);

  /// Spacing of the points the self-crossing check compares [m] (at most a quarter track width).
  static constexpr double kSelfCrossingSpacing_m = 0.25;

  const Course& course() const { return course_; }
  /// Total length of the centreline [m].
  double length_m() const { return length_m_; }
  /// dim course().stretches.size(): where each stretch lies, in order.
  const std::vector<StretchSpan>& spans() const { return spans_; }
  /// Index of the stretch holding s: the k with s_begin <= s < s_end; the last stretch at s = length.
  /// Throws std::invalid_argument unless 0 <= s <= length_m() (s finite).
  std::size_t StretchIndexAt(double s_m) const;
  /// Centreline pose at arc length s [m], 0 <= s <= length_m() (throws otherwise).
  CoursePose PoseAt(double s_m) const;
  /// Track heights at arc length s [m] (0 <= s <= length_m(), throws otherwise): linear between the
  /// profile samples, the last sample held beyond it.
  TrackHeights HeightsAt(double s_m) const;
  /// The left (+track_width/2 to the left of the centreline) and right track heights sampled every
  /// ds_m from s = 0 to the total length (the last sample at or just before it).
  const TrackProfiles& Profiles() const { return profiles_; }

  /// A height grid in the world frame (frame id "world") covering the band of the path between
  /// s_from_m and s_to_m, track_width / 2 + margin_m either side of the centreline, extended one cell
  /// beyond each end (within the course) so that sampling at s_from_m and s_to_m has its stencil.
  /// Each cell in the band takes its height from the nearest centreline point s and its lateral offset
  /// y (left positive): linear between the right (-track_width/2) and left (+track_width/2) track
  /// heights at s, held constant beyond them. Cells outside the band are unknown (NaN). Throws
  /// std::invalid_argument unless 0 <= s_from_m < s_to_m <= length_m(), resolution_m > 0 and
  /// margin_m >= 0 are finite and the grid stays within HeightGrid::kDefaultMaxCells.
  HeightGrid LocalGrid(double s_from_m, double s_to_m, double resolution_m, double margin_m) const;
  /// The geometry of LocalGrid(s_from_m, s_to_m, resolution_m, margin_m), with the same checks: the
  /// grid aligned on multiples of the resolution over the band's bounding box.
  GridGeometry LocalGridGeometry(double s_from_m, double s_to_m, double resolution_m, double margin_m) const;

  /// The height [m] of the field LocalGrid samples at the world point (x, y) [m]: the centreline point
  /// nearest to it, found by Newton from s_guess_m within [0, length_m()] (a guess within a few metres
  /// of it; on a path that comes back near itself, the pass nearest the guess), and the point's lateral
  /// offset y there: linear in y between the right and left track heights, held beyond the tracks, with
  /// no limit on |y|. NaN when the nearest point is an end of the course with (x, y) beyond it. Throws
  /// std::invalid_argument on a non-finite argument or an empty layout.
  double HeightAtXy(double x_m, double y_m, double s_guess_m) const;

 private:
  /// The arc length in [s_low, s_high] nearest the point (x, y) [m], by Newton from s_guess (at most
  /// `iterations` steps), with the point's offsets along the heading and to the left of the centreline
  /// there [m].
  double FootPoint(double x_m, double y_m, double s_guess_m, double s_low_m, double s_high_m, double* along_m = nullptr,
                   double* lateral_m = nullptr, int iterations = 6) const;
  /// The field's height at arc length s (in [0, length_m()]) and lateral offset y [m].
  double FieldHeight(double s_m, double lateral_m) const;
  /// Centreline samples every quarter metre (a quarter track width at most) between the arc lengths
  /// LocalGrid covers for these arguments, and the aligned geometry of their band (checks the arguments).
  struct BandSamples;
  BandSamples SampleBand(double s_from_m, double s_to_m, double resolution_m, double margin_m) const;

  Course course_;
  double length_m_ = 0.0;
  std::vector<StretchSpan> spans_;
  TrackProfiles profiles_;
};

/// Result of CourseLayout::Build.
struct CourseLayoutResult {
  Status status;        ///< failure with the reason (the stretch named) on an invalid course or a self-crossing path
  CourseLayout layout;  ///< valid only when status.ok
};

}  // namespace tsa
