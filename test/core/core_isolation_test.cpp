// core/ must stay free of ROS, PCL and OctoMap (doc/design.md, Core free of ROS): it is linked by the
// offline tools and tested without roscore. This test reads every core header and source.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;

namespace {

std::vector<std::string> ForbiddenIncludes(const fs::path& root) {
  const std::regex forbidden(
      R"(^\s*#\s*include\s*[<"](ros/|pcl/|pcl_|octomap/|octomap_msgs/|grid_map|sensor_msgs/|nav_msgs/|geometry_msgs/|std_msgs/|tf2|visualization_msgs/|diagnostic_|mujoco))");
  std::vector<std::string> offenders;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream file(entry.path());
    std::string line;
    int number = 0;
    while (std::getline(file, line)) {
      ++number;
      if (std::regex_search(line, forbidden)) {
        offenders.push_back(entry.path().string() + ":" + std::to_string(number) + ": " + line);
      }
    }
  }
  return offenders;
}

}  // namespace

TEST(CoreIsolation, CoreHeadersAndSourcesIncludeNoRosPclOrOctomap) {
  const fs::path root(TSA_SOURCE_DIR);
  for (const fs::path folder : {root / "include/terrain_speed_arbiter/core", root / "src/core"}) {
    ASSERT_TRUE(fs::is_directory(folder)) << folder;
    const auto offenders = ForbiddenIncludes(folder);
    EXPECT_TRUE(offenders.empty()) << "first offender: " << (offenders.empty() ? "" : offenders.front());
  }
}

TEST(CoreIsolation, DetectorFindsAForbiddenInclude) {
  // The check above must be able to fail: plant an offending file in a scratch folder.
  const fs::path scratch = fs::temp_directory_path() / ("tsa_core_isolation_probe_" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  std::ofstream(scratch / "bad.h") << "#pragma once\n#include <ros/ros.h>\n";
  std::ofstream(scratch / "good.h") << "#pragma once\n#include <Eigen/Core>\n";
  const auto offenders = ForbiddenIncludes(scratch);
  fs::remove_all(scratch);
  ASSERT_EQ(offenders.size(), 1u);
  EXPECT_NE(offenders.front().find("bad.h:2"), std::string::npos);
}
