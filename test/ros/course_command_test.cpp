// `tsa drive-course` end to end: the built tool drives a 150 m course (class B, a 0.10 m bump, class C)
// in attack mode on the reference vehicle and the committed database (its JSON, its trace CSV, its text
// summary) and a 100 m course with a 0.12 m bump in patrol (its exceedances); the refusals with their
// exit codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "command_test_support.h"

namespace {

// Three stretches, 150 m: [0, 70) class B, [70, 90) the bump, [90, 150] class C on a gentle curve.
std::string CourseText(const std::string& bump_length_m = "20") {
  return "format: terrain_speed_arbiter/course\nformat_version: 1\nname: cli short\nds_m: 0.05\ntrack_width_m: 1.6\n"
         "stretches:\n"
         "  - {type: road, name: smooth B, length_m: 70, class: B, seed: 11}\n"
         "  - {type: bump, name: bump 0.10, length_m: " + bump_length_m + ", height_m: 0.10, bump_length_m: 0.5}\n"
         "  - {type: road, name: medium C, length_m: 60, turn_deg: 15, class: C, seed: 12}\n";
}

const double kLength_m = 150.0;
const double kStretchEnds_m[] = {70.0, 90.0, 150.0};
const char* const kStretchNames[] = {"smooth B", "bump 0.10", "medium C"};

class CourseCommand : public tsa_test::CommandTest {
 protected:
  void SetUp() override {
    CommandTest::SetUp();
    std::ofstream(Path("course.yaml")) << CourseText();
  }
  std::string Out() const { return Read("out.txt"); }
  std::string Err() const { return Read("err.txt"); }
  YAML::Node Json() const { return YAML::Load(Out()); }  // JSON is read as YAML
};

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

TEST_F(CourseCommand, DrivesAShortCourseAndReportsItAsJsonWithATrace) {
  ASSERT_EQ(Run("drive-course --course " + Path("course.yaml") + " --mode attack --json --trace " + Path("trace.csv")), 0)
      << Out() << Err();
  const YAML::Node run = Json();
  for (const char* key : {"course", "course_file", "length_m", "mode", "sensor", "accel_limit_mps2", "status", "distance_m",
                          "time_s", "mean_speed_mps", "exceedances", "worst_ratio", "fallback_time_s", "fallback_share",
                          "decisions", "oracle", "wall_s"}) {
    EXPECT_TRUE(run[key]) << key;
  }
  EXPECT_EQ(run["course"].as<std::string>(), "cli short");
  EXPECT_EQ(run["course_file"].as<std::string>(), Path("course.yaml"));
  EXPECT_DOUBLE_EQ(run["length_m"].as<double>(), kLength_m);
  EXPECT_EQ(run["mode"].as<std::string>(), "attack");
  EXPECT_EQ(run["sensor"].as<std::string>(), "ideal");
  EXPECT_NEAR(run["accel_limit_mps2"].as<double>(), 2.0 * 9.80665, 1e-9);
  EXPECT_EQ(run["status"].as<std::string>(), "ok");
  EXPECT_DOUBLE_EQ(run["distance_m"].as<double>(), kLength_m);
  const double time_s = run["time_s"].as<double>();
  // Attack's cap is 9 m/s and the run starts rolling at 0.5 m/s: no faster than the cap, no slower than a crawl.
  EXPECT_GT(time_s, kLength_m / 9.0);
  EXPECT_LT(time_s, kLength_m / 1.0);
  EXPECT_NEAR(run["mean_speed_mps"].as<double>(), kLength_m / time_s, 1e-6);
  const YAML::Node exceedances = run["exceedances"];
  const std::size_t count = exceedances["count"].as<std::size_t>();
  ASSERT_EQ(exceedances["list"].size(), count);
  EXPECT_NEAR(exceedances["per_km"].as<double>(), count / (kLength_m / 1000.0), 1e-9);
  double total_s = 0.0;
  for (const YAML::Node& e : exceedances["list"]) {
    const std::size_t stretch = e["stretch"].as<std::size_t>();
    ASSERT_LT(stretch, 3u);
    EXPECT_EQ(e["stretch_name"].as<std::string>(), kStretchNames[stretch]);
    EXPECT_LE(e["start_s_m"].as<double>(), e["end_s_m"].as<double>());
    EXPECT_GT(e["worst_ratio"].as<double>(), 0.4);
    EXPECT_NEAR(e["worst_accel_mps2"].as<double>(), e["worst_ratio"].as<double>() * 2.0 * 9.80665, 1e-6);
    total_s += e["duration_s"].as<double>();
  }
  EXPECT_NEAR(exceedances["total_duration_s"].as<double>(), total_s, 1e-6);
  EXPECT_GT(run["worst_ratio"].as<double>(), 0.0);
  EXPECT_EQ(run["fallback_time_s"].as<double>(), 0.0);  // the ideal sensor: every input fresh and valid
  EXPECT_EQ(run["fallback_share"].as<double>(), 0.0);
  // Every 0.1 s, on the course and on the lead-in and the run-out too.
  EXPECT_GE(run["decisions"].as<double>(), time_s / 0.1);
  EXPECT_LE(run["decisions"].as<double>(), 3.0 * time_s / 0.1);
  EXPECT_GT(run["wall_s"].as<double>(), 0.0);

  // The oracle: every stretch passable, its time finite; the closed loop, which meets the course from its
  // lead-in at the arbiter's speed, takes longer than the best constant speeds with hindsight (0.9: room for
  // a closed loop that sails through a stretch the oracle slows for), yet not many times longer.
  const YAML::Node oracle = run["oracle"];
  ASSERT_TRUE(oracle.IsMap()) << Out();
  const double oracle_time_s = oracle["time_s"].as<double>();
  EXPECT_TRUE(std::isfinite(oracle_time_s));
  EXPECT_GE(oracle_time_s, kLength_m / 9.0 - 1e-6);
  const double ratio = oracle["ratio"].as<double>();
  EXPECT_NEAR(ratio, time_s / oracle_time_s, 1e-6);
  EXPECT_GE(ratio, 0.9);
  EXPECT_LE(ratio, 5.0);
  EXPECT_GT(oracle["runs"].as<long>(), 0);
  ASSERT_EQ(oracle["stretches"].size(), 3u);
  std::vector<double> oracle_speed_mps;
  for (std::size_t k = 0; k < 3; ++k) {
    const YAML::Node s = oracle["stretches"][k];
    EXPECT_EQ(s["name"].as<std::string>(), kStretchNames[k]);
    EXPECT_DOUBLE_EQ(s["s_begin_m"].as<double>(), k == 0 ? 0.0 : kStretchEnds_m[k - 1]);
    EXPECT_NEAR(s["s_end_m"].as<double>(), kStretchEnds_m[k], 1e-9);
    EXPECT_FALSE(s["impassable"].as<bool>()) << k;
    EXPECT_GT(s["speed_mps"].as<double>(), 0.0);
    for (const char* key : {"breaking_speed_mps", "at_top_speed", "reason", "binding_criterion"}) EXPECT_TRUE(s[key]) << key;
    oracle_speed_mps.push_back(s["speed_mps"].as<double>());
  }
  std::cout << "attack on the 150 m course: " << time_s << " s, oracle " << oracle_time_s << " s, ratio " << ratio
            << ", exceedances " << count << ", wall " << run["wall_s"].as<double>() << " s\n";

  // The trace: the header, a row every 0.1 s, stretch / oracle / heights only on the course.
  EXPECT_FALSE(std::filesystem::exists(Path("trace.csv.partial")));
  std::ifstream trace(Path("trace.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(trace, line));
  EXPECT_EQ(line, "time_s,s_m,speed_mps,command_mps,limit_mps,peak_accel_mps2,accel_limit_mps2,fallback,stretch,oracle_mps,"
                  "z_left_m,z_right_m,accel_mps2,com_s_m");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(trace, line)) rows.push_back(SplitCsv(line));
  ASSERT_GT(rows.size(), static_cast<std::size_t>(time_s / 0.1));
  bool before = false, on = false, after = false;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::vector<std::string>& row = rows[i];
    ASSERT_EQ(row.size(), 14u) << i;
    EXPECT_LT(std::stod(row[13]), std::stod(row[1])) << i;                   // the centre of mass behind the front wheels
    if (i > 0) EXPECT_NEAR(std::stod(row[0]) - std::stod(rows[i - 1][0]), 0.1, 1.5e-3) << i;
    EXPECT_TRUE(row[7] == "0" || row[7] == "1") << i;
    EXPECT_NEAR(std::stod(row[6]), 2.0 * 9.80665, 1e-5);
    const double s_m = std::stod(row[1]);
    if (s_m < 0.0 || s_m > kLength_m) {
      before = before || s_m < 0.0;
      after = after || s_m > kLength_m;
      EXPECT_EQ(row[8], "-1") << i;
      EXPECT_TRUE(row[9].empty() && row[10].empty() && row[11].empty()) << i << ": " << line;
      continue;
    }
    on = true;
    EXPECT_LE(std::abs(std::stod(row[12])), std::stod(row[5]) + 1e-6) << i;  // the instant's ride within the row's peak
    EXPECT_EQ(row[7], "0") << i;  // on the course the ideal sensor keeps the supervisor off its fallback
    const int stretch = std::stoi(row[8]);
    ASSERT_TRUE(stretch >= 0 && stretch < 3) << i;
    EXPECT_LE(s_m, kStretchEnds_m[stretch] + 1e-6) << i;
    if (stretch > 0) EXPECT_GE(s_m, kStretchEnds_m[stretch - 1] - 1e-6) << i;
    EXPECT_NEAR(std::stod(row[9]), oracle_speed_mps[stretch], 1e-3) << i;
    EXPECT_LT(std::abs(std::stod(row[10])) + std::abs(std::stod(row[11])), 2.0) << i;  // heights of a gentle course
  }
  EXPECT_TRUE(before && on && after);
}

// Patrol over a 0.12 m bump after 80 m of class B: the closed loop has exceeded the peak limit there
// (doc/course.md, Closed loop). Whether it does is the loop's business, not the tool's: the test checks
// that each exceedance listed is reported whole and consistently, however many there are.
TEST_F(CourseCommand, ReportsEachExceedanceWithItsStretch) {
  std::ofstream(Path("bump.yaml")) << "format: terrain_speed_arbiter/course\nformat_version: 1\nname: bump\nds_m: 0.05\n"
                                      "track_width_m: 1.6\nstretches:\n"
                                      "  - {type: road, name: smooth, length_m: 80, class: B, seed: 1}\n"
                                      "  - {type: bump, name: the bump, length_m: 20, height_m: 0.12, bump_length_m: 0.6}\n";
  // The arbiter keeps patrol within its limit over the bump: counting from 0.4 times the limit shows the crossings.
  ASSERT_EQ(Run("drive-course --course " + Path("bump.yaml") + " --mode patrol --no-oracle --json --exceedance-margin -0.6"), 0)
      << Out() << Err();
  const YAML::Node run = Json();
  EXPECT_TRUE(run["oracle"].IsNull());
  const double limit_mps2 = 0.8 * 9.80665;
  EXPECT_NEAR(run["accel_limit_mps2"].as<double>(), limit_mps2, 1e-9);
  const YAML::Node exceedances = run["exceedances"];
  const std::size_t count = exceedances["count"].as<std::size_t>();
  ASSERT_EQ(exceedances["list"].size(), count);
  EXPECT_NEAR(exceedances["per_km"].as<double>(), count / 0.1, 1e-9);
  std::cout << "patrol over the 0.12 m bump: " << count << " crossing(s) of 0.4 x the limit, worst a / limit "
            << run["worst_ratio"].as<double>() << "\n";
  EXPECT_GE(count, 1u);
  double total_s = 0.0, worst = 0.0;
  for (const YAML::Node& e : exceedances["list"]) {
    const std::size_t stretch = e["stretch"].as<std::size_t>();
    ASSERT_LT(stretch, 2u);
    EXPECT_EQ(e["stretch_name"].as<std::string>(), stretch == 0 ? "smooth" : "the bump");
    const double start_m = e["start_s_m"].as<double>();
    EXPECT_LE(start_m, e["end_s_m"].as<double>());
    EXPECT_EQ(stretch, start_m < 80.0 ? 0u : 1u) << start_m;
    EXPECT_GT(e["duration_s"].as<double>(), 0.0);
    EXPECT_GT(e["worst_ratio"].as<double>(), 0.4);
    EXPECT_NEAR(e["worst_accel_mps2"].as<double>(), e["worst_ratio"].as<double>() * limit_mps2, 1e-6);
    total_s += e["duration_s"].as<double>();
    worst = std::max(worst, e["worst_ratio"].as<double>());
  }
  EXPECT_NEAR(exceedances["total_duration_s"].as<double>(), total_s, 1e-6);
  EXPECT_GE(run["worst_ratio"].as<double>(), worst);
}

TEST_F(CourseCommand, PrintsATextSummary) {
  ASSERT_EQ(Run("drive-course --course " + Path("course.yaml") + " --mode attack --no-oracle"), 0) << Out() << Err();
  std::cout << Out();
  for (const char* part : {"course cli short", "150.0 m, 3 stretches", "mode attack: peak limit 19.613 m/s^2 (2.00 g)",
                           "sensor ideal", "drove 150.0 m in ", "mean speed", "decisions", "exceedances (above 110 % of the limit)",
                           "at the fallback: 0.00 s, 0.0 % of the time", "oracle: not computed (--no-oracle)",
                           "wall time of the run: "}) {
    EXPECT_NE(Out().find(part), std::string::npos) << part << "\n" << Out();
  }
}

TEST_F(CourseCommand, RefusesBadArgumentsAsUsageErrors) {
  const std::string course = " --course " + Path("course.yaml");
  EXPECT_EQ(Run("drive-course" + course + " --mode cruise --no-oracle"), 2) << Out();
  EXPECT_NE(Err().find("patrol, driving, attack, retreat"), std::string::npos) << Err();
  EXPECT_NE(Err().find("cruise"), std::string::npos) << Err();

  EXPECT_EQ(Run("drive-course" + course + " --mode attack --sensor sonar"), 2) << Out();
  EXPECT_NE(Err().find("ideal|lidar"), std::string::npos) << Err();
  EXPECT_NE(Err().find("sonar"), std::string::npos) << Err();

  EXPECT_EQ(Run("drive-course" + course + " --mode attack --exceedance-margin -1"), 2) << Out();
  EXPECT_NE(Err().find("exceedance_margin: expected a finite value > -1, got -1"), std::string::npos) << Err();

  std::ofstream(Path("negative.yaml")) << CourseText("-20");
  EXPECT_EQ(Run("drive-course --course " + Path("negative.yaml") + " --mode attack"), 2) << Out();
  EXPECT_NE(Err().find("stretches[1] (bump 'bump 0.10')"), std::string::npos) << Err();
  EXPECT_NE(Err().find("length_m"), std::string::npos) << Err();

  EXPECT_EQ(Run("drive-course --course " + Path("missing.yaml") + " --mode attack"), 2) << Out();
  EXPECT_NE(Err().find(Path("missing.yaml")), std::string::npos) << Err();

  EXPECT_EQ(Run("drive-course --mode attack"), 2);
  EXPECT_NE(Err().find("--course is required"), std::string::npos) << Err();

  // An unwritable trace fails before the run, naming the path and why.
  EXPECT_EQ(Run("drive-course" + course + " --mode attack --trace " + Path("no/such/dir/trace.csv")), 1) << Out();
  EXPECT_NE(Err().find(Path("no/such/dir/trace.csv")), std::string::npos) << Err();
  EXPECT_NE(Err().find("No such file or directory"), std::string::npos) << Err();
}

}  // namespace
