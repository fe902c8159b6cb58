#include "terrain_speed_arbiter/core/course/course.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/roughness/road_psd.h"
#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

namespace tsa {
namespace {

const char kHeader[] =
    "format: terrain_speed_arbiter/course\n"
    "format_version: 1\n"
    "name: test\n"
    "track_width_m: 1.6\n";

/// A course of the header and these stretch lines (each a flow mapping).
std::string CourseText(const std::vector<std::string>& stretches, const std::string& extra = "") {
  std::string text = std::string(kHeader) + extra + "stretches:\n";
  for (const std::string& line : stretches) text += "  - " + line + "\n";
  return text;
}

Course Parsed(const std::string& text) {
  const CourseLoadResult loaded = ParseCourse(text);
  EXPECT_TRUE(loaded.status.ok) << loaded.status.reason;
  return loaded.course;
}

CourseLayout Laid(const Course& course) {
  CourseLayoutResult laid = CourseLayout::Build(course);
  EXPECT_TRUE(laid.status.ok) << laid.status.reason;
  return laid.layout;
}

CourseLayout LaidText(const std::vector<std::string>& stretches, const std::string& extra = "") {
  return Laid(Parsed(CourseText(stretches, extra)));
}

std::size_t SampleAt(const CourseLayout& layout, double s_m) {
  return static_cast<std::size_t>(std::lround(s_m / layout.Profiles().ds_m));
}

/// A number with all its digits, for YAML text.
std::string Digits(double value) {
  std::ostringstream out;
  out << std::setprecision(17) << value;
  return out.str();
}

std::string ShippedCourse(const std::string& name) { return std::string(TSA_SOURCE_DIR) + "/config/courses/" + name; }

// ---------------------------------------------------------------------------------------------- shipped

struct ShippedExpectation {
  const char* file;
  double length_m;
  std::string classes;                  // the classes its random surfaces use
  double min_feature_m, max_feature_m;  // heights of its bumps, steps (|height|) and potholes (depth)
};

TEST(ShippedCourses, LoadLayOutAndHaveTheirStatedLengthAndComposition) {
  const std::vector<ShippedExpectation> courses = {
      {"mixed.yaml", 3000.0, "ABCDEF", 0.10, 0.20},
      {"rough.yaml", 2000.0, "EF", 0.10, 0.30},
      {"trail.yaml", 3000.0, "CD", 0.05, 0.15},
  };
  for (const ShippedExpectation& expected : courses) {
    SCOPED_TRACE(expected.file);
    const CourseLoadResult loaded = LoadCourse(ShippedCourse(expected.file));
    ASSERT_TRUE(loaded.status.ok) << loaded.status.reason;
    const Course& course = loaded.course;
    EXPECT_DOUBLE_EQ(course.length_m(), expected.length_m);
    EXPECT_DOUBLE_EQ(course.track_width_m, 1.6);
    const CourseLayoutResult laid = CourseLayout::Build(course);
    ASSERT_TRUE(laid.status.ok) << laid.status.reason;
    EXPECT_NEAR(laid.layout.length_m(), expected.length_m, 1e-9);
    EXPECT_EQ(laid.layout.Profiles().size(), static_cast<std::size_t>(std::lround(expected.length_m / 0.05)) + 1);
    std::string classes;
    double feature_min = 1e9, feature_max = 0.0, random_length_m = 0.0;
    for (const CourseStretch& st : course.stretches) {
      if (st.surface.random) {
        random_length_m += st.length_m;
        if (classes.find(st.surface.road_class) == std::string::npos) classes += st.surface.road_class;
      }
      const double feature_m = st.type == StretchType::kPothole ? st.depth_m : std::fabs(st.height_m);
      if (st.type == StretchType::kBump || st.type == StretchType::kStep || st.type == StretchType::kPothole) {
        feature_min = std::min(feature_min, feature_m);
        feature_max = std::max(feature_max, feature_m);
      }
      if (st.type == StretchType::kGrade) {
        EXPECT_GE(std::fabs(st.grade_percent), 5.0);
        EXPECT_LE(std::fabs(st.grade_percent), 15.0);
      }
    }
    EXPECT_EQ(classes, expected.classes);  // in order of first appearance
    EXPECT_GE(feature_min, expected.min_feature_m - 1e-12);
    EXPECT_LE(feature_max, expected.max_feature_m + 1e-12);
    EXPECT_GT(random_length_m, 0.9 * expected.length_m);
  }
}

// ---------------------------------------------------------------------------------------------- heights

TEST(CourseHeights, ContinuousBetweenStretchesExceptAtSteps) {
  for (const char* file : {"mixed.yaml", "rough.yaml", "trail.yaml"}) {
    SCOPED_TRACE(file);
    const CourseLoadResult loaded = LoadCourse(ShippedCourse(file));
    ASSERT_TRUE(loaded.status.ok) << loaded.status.reason;
    const CourseLayout layout = Laid(loaded.course);
    const TrackProfiles& p = layout.Profiles();
    for (std::size_t k = 1; k < layout.spans().size(); ++k) {
      const StretchSpan& span = layout.spans()[k];
      const std::size_t i = SampleAt(layout, span.s_begin_m);
      // The first sample of a stretch sits on the level carried from the one before.
      EXPECT_NEAR(p.z_left_m[i], span.level_left_m, 1e-12) << "stretch " << k;
      EXPECT_NEAR(p.z_right_m[i], span.level_right_m, 1e-12) << "stretch " << k;
      // No jump across the boundary: the change there is no larger than the surface's own changes nearby.
      double nearby = 1e-9;
      for (std::size_t j = i - 40; j < i + 40; ++j) {
        if (j == i - 1) continue;
        nearby = std::max(
            {nearby, std::fabs(p.z_left_m[j + 1] - p.z_left_m[j]), std::fabs(p.z_right_m[j + 1] - p.z_right_m[j])});
      }
      EXPECT_LE(std::fabs(p.z_left_m[i] - p.z_left_m[i - 1]), 1.5 * nearby) << "stretch " << k;
      EXPECT_LE(std::fabs(p.z_right_m[i] - p.z_right_m[i - 1]), 1.5 * nearby) << "stretch " << k;
    }
  }
  // A step at the very start of a stretch is the one jump at a boundary, and it is the step's height.
  const CourseLayout layout = LaidText(
      {"{type: step, length_m: 10, height_m: 0.3, at_m: 5}", "{type: step, length_m: 10, height_m: -0.1, at_m: 0}"});
  const TrackProfiles& p = layout.Profiles();
  EXPECT_DOUBLE_EQ(p.z_left_m[SampleAt(layout, 9.95)], 0.3);
  EXPECT_DOUBLE_EQ(p.z_left_m[SampleAt(layout, 10.0)], 0.2);
  EXPECT_DOUBLE_EQ(p.z_right_m[SampleAt(layout, 10.0)], 0.2);
}

TEST(CourseHeights, RoadRoughnessEstimatesBackToItsS0) {
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  RoadPsdEstimate estimate;
  int checked = 0;
  for (const char* file : {"mixed.yaml", "rough.yaml", "trail.yaml"}) {
    const CourseLoadResult loaded = LoadCourse(ShippedCourse(file));
    ASSERT_TRUE(loaded.status.ok) << loaded.status.reason;
    const CourseLayout layout = Laid(loaded.course);
    const TrackProfiles& p = layout.Profiles();
    for (std::size_t k = 0; k < layout.spans().size(); ++k) {
      const CourseStretch& st = loaded.course.stretches[k];
      if (!st.surface.random || st.length_m < 100.0) continue;
      SCOPED_TRACE(std::string(file) + " " + StretchLabel(loaded.course, k));
      // The stretch after its fade-in, on its own (a grade is removed by the estimator's detrend).
      const std::size_t begin = SampleAt(layout, layout.spans()[k].s_begin_m + kCourseFadeIn_m);
      const std::size_t end = SampleAt(layout, layout.spans()[k].s_end_m);
      TrackProfiles road;
      road.ds_m = p.ds_m;
      road.s_start_m = p.s_m(begin);
      road.z_left_m.assign(p.z_left_m.begin() + static_cast<long>(begin), p.z_left_m.begin() + static_cast<long>(end));
      road.z_right_m.assign(p.z_right_m.begin() + static_cast<long>(begin),
                            p.z_right_m.begin() + static_cast<long>(end));
      estimator.Estimate(road, &estimate);
      ASSERT_TRUE(estimate.status.ok) << estimate.status.reason;
      const double truth = st.surface.s0_micro_m3;
      const bool in_interval = truth >= estimate.s0_ci95_low_micro_m3 && truth <= estimate.s0_ci95_high_micro_m3;
      EXPECT_TRUE(in_interval || (estimate.s0_micro_m3 < 1.5 * truth && estimate.s0_micro_m3 > truth / 1.5))
          << "S0 " << truth << " estimated " << estimate.s0_micro_m3 << " [" << estimate.s0_ci95_low_micro_m3 << ", "
          << estimate.s0_ci95_high_micro_m3 << "]";
      if (st.surface.road_class != '\0') EXPECT_EQ(estimate.level.road_class, st.surface.road_class);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 25);  // every road of 100 m or more in the three courses
}

TEST(CourseHeights, BumpsHaveTheirShapeHeightAndPlace) {
  const CourseLayout layout = LaidText({
      "{type: bump, length_m: 20, height_m: 0.15, bump_length_m: 0.8}",  // centred: 9.6 .. 10.4
      "{type: bump, length_m: 10, height_m: 0.2, bump_length_m: 0.4, at_m: 2, shape: halfround, side: right}",
  });
  const TrackProfiles& p = layout.Profiles();
  // Cosine bump on both tracks, centred: top at 10.0, ends at 9.6 and 10.4.
  EXPECT_NEAR(p.z_left_m[SampleAt(layout, 10.0)], 0.15, 1e-12);
  EXPECT_NEAR(p.z_right_m[SampleAt(layout, 10.0)], 0.15, 1e-12);
  EXPECT_NEAR(p.z_left_m[SampleAt(layout, 9.8)], 0.075, 1e-12);  // a quarter of the way: h (1 - cos(pi/2)) / 2
  EXPECT_NEAR(p.z_left_m[SampleAt(layout, 9.6)], 0.0, 1e-12);
  EXPECT_NEAR(p.z_left_m[SampleAt(layout, 10.4)], 0.0, 1e-12);
  EXPECT_EQ(p.z_left_m[SampleAt(layout, 9.55)], 0.0);
  EXPECT_EQ(p.z_left_m[SampleAt(layout, 10.45)], 0.0);
  // Half-round on the right track only, from 22.0 to 22.4: z = h sqrt(1 - (2u - 1)^2).
  EXPECT_NEAR(p.z_right_m[SampleAt(layout, 22.2)], 0.2, 1e-12);
  EXPECT_NEAR(p.z_right_m[SampleAt(layout, 22.1)], 0.2 * std::sqrt(0.75), 1e-12);
  EXPECT_EQ(p.z_right_m[SampleAt(layout, 21.95)], 0.0);
  EXPECT_EQ(p.z_right_m[SampleAt(layout, 22.45)], 0.0);
  for (std::size_t i = SampleAt(layout, 20.0); i < p.size(); ++i) EXPECT_EQ(p.z_left_m[i], 0.0);
}

TEST(CourseHeights, PotholeStepAndGradeAreExactAndTheLevelsPersist) {
  const CourseLayout layout = LaidText({
      "{type: pothole, length_m: 10, depth_m: 0.2, pothole_length_m: 1.0, at_m: 3}",  // left (default), 3 .. 4
      "{type: step, length_m: 10, height_m: 0.25, at_m: 4, side: right}",             // right rises at 14
      "{type: grade, length_m: 50, percent: 10}",                                     // 20 .. 70, rise 5 m
      "{type: step, length_m: 10, height_m: -0.1}",                                   // both down at 75
  });
  const TrackProfiles& p = layout.Profiles();
  // Pothole on the left track: vertical edges at 3 and 4, flat bottom, the right track untouched.
  EXPECT_EQ(p.z_left_m[SampleAt(layout, 2.95)], 0.0);
  for (double s = 3.0; s < 3.99; s += 0.05) EXPECT_DOUBLE_EQ(p.z_left_m[SampleAt(layout, s)], -0.2) << s;
  EXPECT_EQ(p.z_left_m[SampleAt(layout, 4.0)], 0.0);
  for (std::size_t i = 0; i < SampleAt(layout, 14.0); ++i) EXPECT_EQ(p.z_right_m[i], 0.0);
  // Step up on the right at 14, held to the end of the course (plus the grade and the last step).
  EXPECT_EQ(p.z_right_m[SampleAt(layout, 14.0)], 0.25);
  EXPECT_EQ(p.z_left_m[SampleAt(layout, 14.0)], 0.0);
  EXPECT_EQ(p.z_right_m[SampleAt(layout, 19.95)], 0.25);
  // Grade: 10 % from 20 to 70 on both tracks, the rise persisting.
  EXPECT_NEAR(p.z_left_m[SampleAt(layout, 45.0)], 2.5, 1e-9);
  EXPECT_NEAR(p.z_right_m[SampleAt(layout, 45.0)], 2.75, 1e-9);
  EXPECT_NEAR(p.z_left_m[SampleAt(layout, 70.0)], 5.0, 1e-9);
  EXPECT_NEAR(p.z_left_m[SampleAt(layout, 74.95)], 5.0, 1e-9);
  // The last step, down on both tracks at 75.
  EXPECT_NEAR(p.z_left_m[SampleAt(layout, 75.0)], 4.9, 1e-9);
  EXPECT_NEAR(p.z_right_m[SampleAt(layout, 80.0)], 5.15, 1e-9);
  EXPECT_NEAR(layout.spans()[3].level_right_m, 5.25, 1e-9);
  // HeightsAt interpolates between samples.
  const TrackHeights mid = layout.HeightsAt(45.025);
  EXPECT_NEAR(mid.left_m, 2.5025, 1e-9);
}

TEST(CourseHeights, EditingOneSeedLeavesTheOtherRoadsAsTheyWere) {
  const auto course_with = [](int middle_seed) {
    return LaidText({"{type: road, length_m: 100, class: D, seed: 1}",
                     "{type: road, length_m: 100, class: D, seed: " + std::to_string(middle_seed) + "}",
                     "{type: bump, length_m: 20, class: C, sub_level: 2, seed: 3, height_m: 0.1, bump_length_m: 0.5}",
                     "{type: road, length_m: 100, s0: 300, seed: 4}"});
  };
  const CourseLayout a = course_with(2), b = course_with(99);
  const TrackProfiles &pa = a.Profiles(), &pb = b.Profiles();
  ASSERT_EQ(pa.size(), pb.size());
  const std::size_t s100 = SampleAt(a, 100.0), s200 = SampleAt(a, 200.0);
  for (std::size_t i = 0; i < s100; ++i) ASSERT_EQ(pa.z_left_m[i], pb.z_left_m[i]);
  bool middle_differs = false;
  for (std::size_t i = s100 + 1; i < s200; ++i) middle_differs |= pa.z_left_m[i] != pb.z_left_m[i];
  EXPECT_TRUE(middle_differs);
  // After the edited stretch only the carried level moves: each later stretch keeps its shape.
  for (std::size_t k = 2; k < 4; ++k) {
    const StretchSpan &sa = a.spans()[k], &sb = b.spans()[k];
    for (std::size_t i = SampleAt(a, sa.s_begin_m); i < SampleAt(a, sa.s_end_m); ++i) {
      ASSERT_NEAR(pa.z_left_m[i] - sa.level_left_m, pb.z_left_m[i] - sb.level_left_m, 1e-12) << i;
      ASSERT_NEAR(pa.z_right_m[i] - sa.level_right_m, pb.z_right_m[i] - sb.level_right_m, 1e-12) << i;
    }
  }
  EXPECT_NE(a.spans()[2].level_left_m, b.spans()[2].level_left_m);
}

TEST(CourseHeights, FlatStretchesAreFlatAndTheSamplesCoverTheLength) {
  const CourseLayout layout = LaidText({"{type: step, length_m: 10.02, height_m: 0.1}"});
  EXPECT_EQ(layout.Profiles().size(), 201u);  // 0 .. 10.0; 10.02 is past the last sample
  EXPECT_NEAR(layout.length_m(), 10.02, 1e-12);
  EXPECT_EQ(layout.Profiles().z_left_m.front(), 0.0);
  EXPECT_EQ(layout.Profiles().z_left_m.back(), 0.1);
}

// ---------------------------------------------------------------------------------------------- geometry

TEST(CourseGeometry, QuarterTurnEndsAtTheRadiusExactly) {
  const double length_m = 40.0;
  const double radius_m = length_m / (0.5 * kPi);
  for (double turn_deg : {90.0, -90.0}) {
    SCOPED_TRACE(turn_deg);
    const CourseLayout layout = LaidText(
        {"{type: bump, length_m: 40, turn_deg: " + std::to_string(turn_deg) + ", height_m: 0.1, bump_length_m: 1}"});
    const CoursePose end = layout.PoseAt(length_m);
    const double side = turn_deg > 0 ? 1.0 : -1.0;
    EXPECT_NEAR(end.x_m, radius_m, 1e-9);
    EXPECT_NEAR(end.y_m, side * radius_m, 1e-9);
    EXPECT_NEAR(end.heading_rad, side * 0.5 * kPi, 1e-12);
    // Every point of the arc lies on the circle about (0, side R).
    for (double s = 0.0; s <= length_m; s += 1.7) {
      const CoursePose pose = layout.PoseAt(s);
      EXPECT_NEAR(std::hypot(pose.x_m, pose.y_m - side * radius_m), radius_m, 1e-9);
    }
  }
}

TEST(CourseGeometry, StretchesFollowOnFromTheStartPose) {
  const CourseLayout layout =
      LaidText({"{type: road, name: straight, length_m: 30, class: A, seed: 1}",
                "{type: road, name: left, length_m: 31.4159265358979, turn_deg: 180, class: A, seed: 2}",
                "{type: road, name: back, length_m: 20, class: A, seed: 3}"},
               "start: {x_m: 100, y_m: -50, heading_deg: 90}\n");
  ASSERT_EQ(layout.spans().size(), 3u);
  EXPECT_DOUBLE_EQ(layout.spans()[1].s_begin_m, 30.0);
  EXPECT_NEAR(layout.spans()[2].s_begin_m, 61.4159265358979, 1e-12);
  EXPECT_EQ(layout.StretchIndexAt(0.0), 0u);
  EXPECT_EQ(layout.StretchIndexAt(29.999), 0u);
  EXPECT_EQ(layout.StretchIndexAt(30.0), 1u);
  EXPECT_EQ(layout.StretchIndexAt(layout.length_m()), 2u);
  EXPECT_THROW(layout.StretchIndexAt(-0.1), std::invalid_argument);
  EXPECT_THROW(layout.PoseAt(layout.length_m() + 0.1), std::invalid_argument);
  // North 30 m, a half turn of radius 10 to the left (west), then south 20 m.
  const CoursePose end = layout.PoseAt(layout.length_m());
  EXPECT_NEAR(end.x_m, 80.0, 1e-9);
  EXPECT_NEAR(end.y_m, -40.0, 1e-9);
  EXPECT_NEAR(end.heading_rad, 1.5 * kPi, 1e-12);
}

TEST(CourseGeometry, ASelfCrossingPathIsRefusedNamingBothStretches) {
  // East 40 m, three quarters of a circle of radius 10 to the left, then south across the first stretch.
  const Course crossing =
      Parsed(CourseText({"{type: road, name: east, length_m: 40, class: A, seed: 1}",
                         "{type: road, name: loop, length_m: 47.1238898038469, turn_deg: 270, class: A, seed: 2}",
                         "{type: road, name: down, length_m: 30, class: A, seed: 3}"}));
  const CourseLayoutResult laid = CourseLayout::Build(crossing);
  ASSERT_FALSE(laid.status.ok);
  EXPECT_NE(laid.status.reason.find("course: stretch 2 (road 'down') passes within 0"), std::string::npos)
      << laid.status.reason;
  EXPECT_NE(
      laid.status.reason.find("of stretch 0 (road 'east'): the path crosses itself closer than the track width 1.6 m"),
      std::string::npos)
      << laid.status.reason;
}

/// East 30 m ('out'), a left half turn of radius r1, west 40 m, a left half turn of radius r2, then east
/// 25 m ('again') at y = 2 (r1 - r2), alongside 'out' from x = 0 on.
Course Racetrack(double r1_m, double r2_m) {
  const std::string half1 = Digits(kPi * r1_m + 1e-9), half2 = Digits(kPi * r2_m + 1e-9);
  return Parsed(
      CourseText({"{type: bump, name: out, length_m: 30, height_m: 0.1, bump_length_m: 1}",
                  "{type: bump, name: turn1, length_m: " + half1 + ", turn_deg: 180, height_m: 0.1, bump_length_m: 1}",
                  "{type: bump, name: back, length_m: 40, height_m: 0.1, bump_length_m: 1}",
                  "{type: bump, name: turn2, length_m: " + half2 + ", turn_deg: 180, height_m: 0.1, bump_length_m: 1}",
                  "{type: bump, name: again, length_m: 25, height_m: 0.1, bump_length_m: 1}"}));
}

TEST(CourseGeometry, ACloseParallelPassIsRefusedAndAWiderOneAccepted) {
  const CourseLayoutResult close = CourseLayout::Build(Racetrack(5.0, 4.4));  // 1.2 m north of 'out'
  ASSERT_FALSE(close.status.ok);
  EXPECT_EQ(close.status.reason,
            "course: stretch 4 (bump 'again') passes within 1.2 m of stretch 0 (bump 'out'): the path crosses itself "
            "closer than the track width 1.6 m");
  const CourseLayoutResult wide = CourseLayout::Build(Racetrack(5.0, 4.0));  // 2 m north of 'out'
  EXPECT_TRUE(wide.status.ok) << wide.status.reason;
  // Half turns at the tightest legal radius (the track width): neither counts as the path passing
  // itself (it comes back 3.2 m away), but the last stretch then runs over the first.
  const CourseLayoutResult tight = CourseLayout::Build(Racetrack(1.6, 1.6));
  ASSERT_FALSE(tight.status.ok);
  EXPECT_NE(tight.status.reason.find("course: stretch 4 (bump 'again') passes within 0"), std::string::npos)
      << tight.status.reason;
  const Course hairpin = Parsed(CourseText(
      {"{type: bump, length_m: 30, height_m: 0.1, bump_length_m: 1}",
       "{type: bump, length_m: " + Digits(kPi * 1.6 + 1e-9) + ", turn_deg: 180, height_m: 0.1, bump_length_m: 1}",
       "{type: bump, length_m: 30, height_m: 0.1, bump_length_m: 1}"}));
  const CourseLayoutResult laid = CourseLayout::Build(hairpin);
  EXPECT_TRUE(laid.status.ok) << laid.status.reason;
}

// ---------------------------------------------------------------------------------------------- refusals

struct Refusal {
  std::string text;      // the whole file
  std::string expected;  // the status reason, or the start of it
};

TEST(CourseFile, BadInputIsRefusedNamingTheFieldAndTheStretch) {
  const std::string road = "{type: road, length_m: 50, class: C, seed: 1}";
  const auto with = [&](const std::string& line) { return CourseText({road, road, road, line}); };
  const std::vector<Refusal> refusals = {
      {with("{type: bump, name: speed bump, length_m: 20, height_m: 0.1, bump_length_m: -1}"),
       "course.stretches[3] (bump 'speed bump'): bump_length_m: expected > 0, got -1"},
      {with("{type: bump, length_m: 20, height_m: 0.1, bump_length_m: 0.5, colour: red}"),
       "course.stretches[3] (bump): colour: unknown field for a bump stretch (expected type, name, length_m, turn_deg, "
       "class, sub_level, s0, seed, height_m, bump_length_m, shape, at_m, side)"},
      {with("{type: step, length_m: 20, height_m: 0.1, percent: 5}"),
       "course.stretches[3] (step): percent: unknown field for a step stretch"},
      {with("{type: ramp, length_m: 20}"),
       "course.stretches[3]: type: expected one of road, bump, step, pothole, grade, got 'ramp'"},
      {with("{length_m: 20}"), "course.stretches[3]: type: missing field"},
      {with("{type: road, name: r, length_m: -5, class: C, seed: 1}"),
       "course.stretches[3] (road 'r'): length_m: expected > 0, got -5"},
      {with("{type: road, name: r, length_m: 0, class: C, seed: 1}"),
       "course.stretches[3] (road 'r'): length_m: expected > 0, got 0"},
      {with("{type: road, length_m: .inf, class: C, seed: 1}"),
       "course.stretches[3] (road): length_m: expected a finite number, got '.inf'"},
      {with("{type: road, length_m: 10, class: J, seed: 1}"),
       "course.stretches[3] (road): class: expected one of A to H, got 'J'"},
      {with("{type: road, length_m: 10, class: C, sub_level: 7, seed: 1}"),
       "course.stretches[3] (road): sub_level: expected an integer in 1..6, got 7"},
      {with("{type: road, length_m: 10, class: C, sub_level: 0, seed: 1}"),
       "course.stretches[3] (road): sub_level: expected an integer in 1..6, got 0"},
      {with("{type: road, length_m: 10, sub_level: 2, s0: 100, seed: 1}"),
       "course.stretches[3] (road): sub_level: given without class"},
      {with("{type: road, length_m: 10, class: C, s0: 100, seed: 1}"),
       "course.stretches[3] (road): class, s0: give one of them, not both"},
      {with("{type: road, length_m: 10, s0: -4, seed: 1}"),
       "course.stretches[3] (road): s0: expected > 0 [1e-6 m^3], got -4"},
      {with("{type: road, name: no seed, length_m: 10, class: C}"),
       "course.stretches[3] (road 'no seed'): seed: missing field"},
      {with("{type: road, length_m: 10, class: C, seed: -3}"),
       "course.stretches[3] (road): seed: expected an integer >= 0, got -3"},
      {with("{type: road, length_m: 10}"), "course.stretches[3] (road): a road stretch needs a random surface"},
      {with("{type: bump, length_m: 20, height_m: 0.1, bump_length_m: 0.5, seed: 4}"),
       "course.stretches[3] (bump): seed: given without a random surface (class or s0)"},
      {with("{type: bump, length_m: 20, height_m: 0, bump_length_m: 0.5}"),
       "course.stretches[3] (bump): height_m: expected > 0, got 0"},
      {with("{type: bump, length_m: 20, height_m: 0.1, bump_length_m: 25}"),
       "course.stretches[3] (bump): bump_length_m: expected < length_m 20, got 25"},
      {with("{type: bump, length_m: 20, height_m: 0.1, bump_length_m: 1, at_m: 19.5}"),
       "course.stretches[3] (bump): at_m: expected the bump [at_m, at_m + bump_length_m] within the stretch [0, 20], "
       "got [19.5, 20.5]"},
      {with("{type: bump, length_m: 20, height_m: 0.1, bump_length_m: 1, at_m: -1}"),
       "course.stretches[3] (bump): at_m: expected the bump [at_m, at_m + bump_length_m] within the stretch [0, 20], "
       "got [-1, 0]"},
      {with("{type: bump, length_m: 20, height_m: 0.1, bump_length_m: 1, shape: ramp}"),
       "course.stretches[3] (bump): shape: expected cosine or halfround, got 'ramp'"},
      {with("{type: bump, length_m: 20, height_m: 0.1, bump_length_m: 1, side: middle}"),
       "course.stretches[3] (bump): side: expected both, left or right, got 'middle'"},
      {with("{type: bump, length_m: 20, height_m: 0.1}"), "course.stretches[3] (bump): bump_length_m: missing field"},
      {with("{type: pothole, length_m: 20, depth_m: -0.1, pothole_length_m: 1}"),
       "course.stretches[3] (pothole): depth_m: expected > 0, got -0.1"},
      {with("{type: pothole, length_m: 20, depth_m: 0.1, pothole_length_m: 1, at_m: 19.5}"),
       "course.stretches[3] (pothole): at_m: expected the pothole [at_m, at_m + pothole_length_m] within the stretch "
       "[0, 20], got [19.5, 20.5]"},
      {with("{type: step, length_m: 20, height_m: 0}"),
       "course.stretches[3] (step): height_m: expected a finite nonzero value (negative: a step down), got 0"},
      {with("{type: step, length_m: 20, height_m: 0.1, at_m: 20}"),
       "course.stretches[3] (step): at_m: expected in [0, length_m 20), got 20"},
      {with("{type: grade, length_m: 20, percent: 61}"),
       "course.stretches[3] (grade): percent: expected |percent| <= 60, got 61"},
      {with("{type: grade, length_m: 20, percent: abc}"),
       "course.stretches[3] (grade): percent: expected a number, got 'abc'"},
      {with("{type: road, name: hairpin, length_m: 2, turn_deg: 90, class: C, seed: 1}"),
       "course.stretches[3] (road 'hairpin'): turn_deg: expected |turn_deg| <= 71.61972439 (a curvature radius of at "
       "least the "
       "track width 1.6 m over length_m 2), got 90 (radius 1.273239545 m)"},
      {with("[1, 2]"), "course.stretches[3]: expected a mapping"},
      // The top level.
      {CourseText({road}, "colour: red\n"),
       "course.colour: unknown field (expected format, format_version, name, ds_m, start, "
       "coherence, track_width_m, stretches)"},
      {CourseText({road}, "ds_m: 0\n"), "course.ds_m: expected a value in (0, 0.5], got 0"},
      {CourseText({road}, "coherence: independent\n"),
       "course.coherence: expected ammon or isotropic, got 'independent'"},
      {CourseText({road}, "start: {x_m: 1, z_m: 2}\n"),
       "course.start.z_m: unknown field (expected x_m, y_m, heading_deg)"},
      {"format: terrain_speed_arbiter/course\nformat_version: 1\nname: t\nstretches:\n  - " + road + "\n",
       "course.track_width_m: missing field"},
      {"format: terrain_speed_arbiter/course\nformat_version: 1\nname: t\ntrack_width_m: -1\nstretches:\n  - " + road +
           "\n",
       "course.track_width_m: expected > 0, got -1"},
      {std::string(kHeader) + "stretches: []\n", "course.stretches: expected a non-empty list"},
      {"format: terrain_speed_arbiter/database\nformat_version: 1\n",
       "course.format: expected 'terrain_speed_arbiter/course', "
       "got 'terrain_speed_arbiter/database'"},
      {"format: terrain_speed_arbiter/course\nformat_version: 2\n", "course.format_version: expected 1, got 2"},
      {"stretches: [\n", "course: not valid YAML: "},
      {"- 1\n", "course: expected a YAML mapping at the top"},
  };
  for (const Refusal& refusal : refusals) {
    SCOPED_TRACE(refusal.text);
    const CourseLoadResult loaded = ParseCourse(refusal.text);
    ASSERT_FALSE(loaded.status.ok);
    EXPECT_EQ(loaded.status.reason.substr(0, refusal.expected.size()), refusal.expected) << loaded.status.reason;
    EXPECT_TRUE(loaded.course.stretches.empty());
  }
  // The same checks guard a course built in code.
  Course course = Parsed(CourseText({road}));
  course.stretches[0].length_m = -1.0;
  const CourseLayoutResult laid = CourseLayout::Build(course);
  EXPECT_FALSE(laid.status.ok);
  EXPECT_EQ(laid.status.reason, "course.stretches[0] (road): length_m: expected > 0, got -1");
  EXPECT_EQ(LoadCourse("/nonexistent/course.yaml").status.reason, "cannot open course file '/nonexistent/course.yaml'");
}

TEST(CourseFile, DefaultsAndSurfaces) {
  const Course course = Parsed(CourseText(
      {"{type: road, length_m: 50, class: F, seed: 7}", "{type: road, length_m: 50, class: F, sub_level: 2, seed: 8}",
       "{type: road, length_m: 50, s0: 123.5, seed: 18446744073709551}",
       "{type: bump, length_m: 20, height_m: 0.1, bump_length_m: 0.5}",
       "{type: pothole, length_m: 20, depth_m: 0.1, pothole_length_m: 1}",
       "{type: step, length_m: 20, height_m: -0.1}"},
      "coherence: isotropic\n"));
  EXPECT_EQ(course.name, "test");
  EXPECT_DOUBLE_EQ(course.ds_m, 0.05);
  EXPECT_EQ(course.coherence, CoherenceModel::kIsotropic);
  EXPECT_EQ(course.start_x_m, 0.0);
  EXPECT_EQ(course.start_heading_rad, 0.0);
  const auto& st = course.stretches;
  EXPECT_DOUBLE_EQ(st[0].surface.s0_micro_m3, PaperClass('F').average_micro_m3);
  EXPECT_DOUBLE_EQ(st[1].surface.s0_micro_m3, PaperSubLevelS0('F', 2));
  EXPECT_EQ(st[1].surface.sub_level, 2);
  EXPECT_DOUBLE_EQ(st[2].surface.s0_micro_m3, 123.5);
  EXPECT_EQ(st[2].surface.road_class, '\0');
  EXPECT_EQ(st[2].surface.seed, 18446744073709551ull);
  EXPECT_FALSE(st[3].surface.random);
  EXPECT_EQ(st[3].shape, BumpShape::kCosine);
  EXPECT_EQ(st[3].side, BumpTracks::kBoth);
  EXPECT_DOUBLE_EQ(st[3].at_m, 9.75);  // centred
  EXPECT_EQ(st[4].side, BumpTracks::kLeft);
  EXPECT_DOUBLE_EQ(st[4].at_m, 9.5);
  EXPECT_EQ(st[5].side, BumpTracks::kBoth);
  EXPECT_DOUBLE_EQ(st[5].at_m, 10.0);  // the middle
  EXPECT_EQ(StretchLabel(course, 3), "stretches[3] (bump)");
}

// ---------------------------------------------------------------------------------------------- local grid

/// RMS difference of the extracted tracks from the course's over the samples both have.
double ExtractionRms(const CourseLayout& layout, const HeightGrid& grid, double s_from_m, double s_to_m) {
  std::vector<Eigen::Vector2d> path;
  for (double s = s_from_m; s <= s_to_m + 1e-9; s += 0.1) {
    const CoursePose pose = layout.PoseAt(std::min(s, s_to_m));
    path.emplace_back(pose.x_m, pose.y_m);
  }
  TrackExtractionOptions options;
  options.track_width_m = layout.course().track_width_m;
  options.ds_m = layout.Profiles().ds_m;
  options.preview_length_m = s_to_m - s_from_m - 1.0;
  const TrackExtractionResult extracted = ExtractTrackProfiles(grid, path, options);
  EXPECT_TRUE(extracted.status.ok) << extracted.status.reason;
  EXPECT_EQ(extracted.valid_fraction, 1.0);
  const TrackProfiles& got = extracted.profiles;
  EXPECT_GT(got.size(), 100u);
  double sum2 = 0.0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const TrackHeights want = layout.HeightsAt(s_from_m + got.s_m(i));
    sum2 += (got.z_left_m[i] - want.left_m) * (got.z_left_m[i] - want.left_m) +
            (got.z_right_m[i] - want.right_m) * (got.z_right_m[i] - want.right_m);
  }
  return std::sqrt(sum2 / (2.0 * static_cast<double>(got.size())));
}

TEST(CourseLocalGrid, TrackExtractionOverItGivesBackTheProfiles) {
  const CourseLayout layout =
      LaidText({"{type: road, name: straight, length_m: 100, class: B, seed: 11}",
                "{type: road, name: curve, length_m: 100, turn_deg: 120, class: B, seed: 12}",
                "{type: grade, name: climb, length_m: 60, turn_deg: -40, percent: 8, class: A, seed: 13}",
                "{type: step, name: one side, length_m: 60, turn_deg: 30, height_m: 0.2, at_m: 1, side: left}"},
               "start: {x_m: 500, y_m: 300, heading_deg: 30}\n");
  struct Window {
    const char* what;
    double s_from_m, s_to_m;
  };
  for (const Window& w :
       {Window{"straight", 40.0, 80.0}, Window{"curve", 130.0, 170.0},
        Window{"curve into a climbing curve", 180.0, 220.0}, Window{"left track 0.2 m up", 270.0, 310.0}}) {
    SCOPED_TRACE(w.what);
    const HeightGrid grid = layout.LocalGrid(w.s_from_m, w.s_to_m, 0.1, 0.5);
    EXPECT_EQ(grid.frame_id(), "world");
    EXPECT_DOUBLE_EQ(grid.resolution_m(), 0.1);
    const double rms_m = ExtractionRms(layout, grid, w.s_from_m, w.s_to_m);
    EXPECT_LT(rms_m, 0.003) << rms_m;
    // On the centreline the height is the tracks' mean; out in the margin the nearer track's.
    const double s_mid = 0.5 * (w.s_from_m + w.s_to_m);
    const CoursePose pose = layout.PoseAt(s_mid);
    const TrackHeights z = layout.HeightsAt(s_mid);
    const double nx = -std::sin(pose.heading_rad), ny = std::cos(pose.heading_rad);
    EXPECT_NEAR(grid.Sample(pose.x_m, pose.y_m), 0.5 * (z.left_m + z.right_m), 0.005);
    EXPECT_NEAR(grid.Sample(pose.x_m + 1.1 * nx, pose.y_m + 1.1 * ny), z.left_m, 0.005);
    EXPECT_NEAR(grid.Sample(pose.x_m - 1.1 * nx, pose.y_m - 1.1 * ny), z.right_m, 0.005);
    // Beyond the band (track width / 2 + margin = 1.3 m) and beyond its ends: unknown.
    EXPECT_TRUE(std::isnan(grid.Sample(pose.x_m + 1.6 * nx, pose.y_m + 1.6 * ny)));
    const CoursePose before = layout.PoseAt(w.s_from_m - 1.0);
    int ix = 0, iy = 0;
    if (grid.CellAt(before.x_m, before.y_m, &ix, &iy)) EXPECT_TRUE(std::isnan(grid.height(ix, iy)));
    // Known cells are about the band's area: length x 2.6 m.
    std::size_t known = 0;
    for (float h : grid.heights_m()) known += std::isfinite(h) ? 1 : 0;
    EXPECT_NEAR(static_cast<double>(known) * 0.01, (w.s_to_m - w.s_from_m + 0.2) * 2.6, 0.05 * 40.0 * 2.6);
  }
  EXPECT_THROW(layout.LocalGrid(50.0, 40.0, 0.1, 0.5), std::invalid_argument);
  EXPECT_THROW(layout.LocalGrid(-1.0, 40.0, 0.1, 0.5), std::invalid_argument);
  EXPECT_THROW(layout.LocalGrid(0.0, layout.length_m() + 1.0, 0.1, 0.5), std::invalid_argument);
  EXPECT_THROW(layout.LocalGrid(0.0, 40.0, 0.0, 0.5), std::invalid_argument);
  EXPECT_THROW(layout.LocalGrid(0.0, 40.0, 0.1, -0.5), std::invalid_argument);
}

TEST(CourseLocalGrid, CellsAreHeightAtXyAtTheirCentresAndItIsUnknownBeyondTheEnds) {
  const CourseLayout layout = LaidText({"{type: road, length_m: 60, turn_deg: 60, class: C, seed: 5}",
                                        "{type: pothole, length_m: 20, depth_m: 0.2, pothole_length_m: 1, side: left}"});
  const HeightGrid grid = layout.LocalGrid(30.0, 75.0, 0.1, 1.0);
  std::size_t compared = 0, differing = 0;
  for (std::size_t i = 0; i < grid.cell_count(); ++i) {
    const int ix = static_cast<int>(i % grid.size_x()), iy = static_cast<int>(i / grid.size_x());
    if (std::isnan(grid.height(ix, iy))) continue;
    ++compared;
    differing += std::fabs(layout.HeightAtXy(grid.CellCenterX(ix), grid.CellCenterY(iy), 52.0) - grid.height(ix, iy)) > 1e-6;
  }
  EXPECT_TRUE(compared > 10000 && differing == 0) << differing << " of " << compared << " cells differ";
  EXPECT_TRUE(std::isnan(layout.HeightAtXy(-0.5, 0.0, 1.0)));  // behind the start (the origin, heading +x)
}

}  // namespace
}  // namespace tsa
