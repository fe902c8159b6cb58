// `tsa profile` end to end: the built tool on a .pcd, a .bt and an .ot file, its CSV and exit codes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include <octomap/OcTree.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "command_test_support.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace fs = std::filesystem;

namespace {

class ProfileCommand : public tsa_test::CommandTest {
 protected:
  void SetUp() override {
    CommandTest::SetUp();
    // Terrain z = 0.1 x over x in [0, 12), y in [-3, 3): a cloud at 0.05 m spacing and an octree at 0.1 m.
    pcl::PointCloud<pcl::PointXYZ> cloud;
    octomap::OcTree tree(0.1);
    for (int i = 0; i < 240; ++i) {
      for (int j = 0; j < 120; ++j) {
        const float x = 0.025f + 0.05f * i;
        const float y = -3.0f + 0.025f + 0.05f * j;
        cloud.push_back(pcl::PointXYZ(x, y, 0.1f * x));
      }
    }
    for (int i = 0; i < 120; ++i) {
      for (int j = 0; j < 60; ++j) {
        tree.updateNode(octomap::point3d(0.05f + 0.1f * i, -2.95f + 0.1f * j, 0.25f), true);
      }
    }
    ASSERT_EQ(pcl::io::savePCDFileBinary(Path("terrain.pcd"), cloud), 0);
    // The same cloud without the points of the cell column x in [5.0, 5.1): a one-cell crack across.
    pcl::PointCloud<pcl::PointXYZ> cracked;
    for (const auto& p : cloud) {
      if (!(p.x > 5.0f && p.x < 5.1f)) cracked.push_back(p);
    }
    ASSERT_EQ(pcl::io::savePCDFileBinary(Path("cracked.pcd"), cracked), 0);
    ASSERT_TRUE(tree.writeBinaryConst(Path("terrain.bt")));
    ASSERT_TRUE(tree.write(Path("terrain.ot")));
    std::ofstream(Path("path.csv")) << "x,y\n1,0\n11,0\n";
    std::ofstream(Path("outside.csv")) << "x,y\n100,100\n110,100\n";
  }
};

TEST_F(ProfileCommand, FillsHolesAndCountsThem) {
  const std::string maps = " --path " + Path("path.csv") + " --out " + Path("c.csv") + " --max-gap 0";
  ASSERT_EQ(Run("profile --map " + Path("cracked.pcd") + maps), 0) << Read("err.txt");
  std::string json = Read("out.txt");
  EXPECT_NE(json.find("\"filled_cells\":60"), std::string::npos) << json;  // the crack, 60 cells long
  EXPECT_NE(json.find("\"stated_variance\":true"), std::string::npos) << json;
  EXPECT_NE(json.find("\"valid_fraction\":1"), std::string::npos) << json;
  EXPECT_NE(json.find("\"hole_filled_samples\":6"), std::string::npos) << json;  // x = 5.0, 5.05, 5.1 on both tracks
  const auto read = tsa::ReadProfileCsv(Path("c.csv"));
  ASSERT_TRUE(read.status.ok) << read.status.reason;
  for (std::size_t k = 0; k < read.profiles.size(); ++k) EXPECT_NEAR(read.profiles.z_left_m[k], 0.1 * (1.0 + read.profiles.s_m(k)), 1e-4);
  // Without filling the crack's samples stay unknown (no gap filling either).
  ASSERT_EQ(Run("profile --map " + Path("cracked.pcd") + maps + " --fill-holes 0"), 0) << Read("err.txt");
  json = Read("out.txt");
  EXPECT_NE(json.find("\"filled_cells\":0"), std::string::npos) << json;
  EXPECT_EQ(json.find("\"valid_fraction\":1"), std::string::npos) << json;
  EXPECT_EQ(Run("profile --map " + Path("cracked.pcd") + maps + " --fill-holes 33"), 2);
  EXPECT_NE(Read("err.txt").find("--fill-holes: expected 0 .. 32 cells, got 33"), std::string::npos) << Read("err.txt");
  EXPECT_EQ(Run("profile --map " + Path("cracked.pcd") + maps + " --fill-holes -1"), 2);
}

TEST_F(ProfileCommand, WritesTheTrackProfilesOfACloud) {
  ASSERT_EQ(Run("profile --map " + Path("terrain.pcd") + " --path " + Path("path.csv") + " --out " + Path("p.csv")), 0)
      << Read("err.txt");
  const auto read = tsa::ReadProfileCsv(Path("p.csv"));
  ASSERT_TRUE(read.status.ok) << read.status.reason;
  EXPECT_FALSE(read.profiles.single_track);
  EXPECT_DOUBLE_EQ(read.profiles.s_start_m, 0.0);
  EXPECT_NEAR(read.profiles.ds_m, 0.05, 1e-9);
  ASSERT_EQ(read.profiles.size(), 201u);  // 10 m path
  for (std::size_t k = 0; k < read.profiles.size(); ++k) {
    const double x = 1.0 + read.profiles.s_m(k);
    EXPECT_NEAR(read.profiles.z_left_m[k], 0.1 * x, 1e-4) << k;
    EXPECT_NEAR(read.profiles.z_right_m[k], 0.1 * x, 1e-4) << k;
  }
  const std::string json = Read("out.txt");
  EXPECT_NE(json.find("\"valid_fraction\":1"), std::string::npos) << json;
  EXPECT_NE(json.find("\"samples\":201"), std::string::npos) << json;
}

TEST_F(ProfileCommand, ReadsBinaryAndFullOctomapFiles) {
  for (const char* map : {"terrain.bt", "terrain.ot"}) {
    ASSERT_EQ(Run("profile --map " + Path(map) + " --path " + Path("path.csv") + " --out " + Path("o.csv") +
                  " --ds 0.1 --preview 5 --track-width 2"),
              0)
        << Read("err.txt");
    const auto read = tsa::ReadProfileCsv(Path("o.csv"));
    ASSERT_TRUE(read.status.ok) << read.status.reason;
    EXPECT_EQ(read.profiles.size(), 51u);
    EXPECT_NEAR(read.profiles.z_left_m[20], 0.3, 1e-5) << map;  // top of the voxel at z 0.2 .. 0.3
  }
}

TEST_F(ProfileCommand, FailsWithAReasonAndTheRightExitCode) {
  const std::string maps = " --path " + Path("path.csv") + " --out " + Path("x.csv");
  EXPECT_EQ(Run("profile --help"), 0);
  EXPECT_NE(Read("out.txt").find("--track-width"), std::string::npos);
  EXPECT_EQ(Run("profile --map terrain.las" + maps), 2);
  EXPECT_NE(Read("err.txt").find("expected a .pcd, .bt or .ot file"), std::string::npos) << Read("err.txt");
  EXPECT_EQ(Run("profile --map " + Path("terrain.pcd") + " --path " + Path("path.csv")), 2);
  EXPECT_NE(Read("err.txt").find("--out is required"), std::string::npos) << Read("err.txt");
  EXPECT_EQ(Run("profile --map " + Path("terrain.pcd") + maps + " --track-width -1"), 2);
  EXPECT_EQ(Run("profile --map " + Path("terrain.pcd") + maps + " --statistic median"), 2);
  EXPECT_EQ(Run("profile --map " + Path("terrain.pcd") + maps + " --bogus 1"), 2);
  EXPECT_EQ(Run("profile --map " + Path("missing.pcd") + maps), 1);
  EXPECT_NE(Read("err.txt").find("cannot read"), std::string::npos) << Read("err.txt");
  EXPECT_EQ(Run("profile --map " + Path("terrain.bt") + maps + " --resolution 0.05"), 1);
  EXPECT_NE(Read("err.txt").find("finer than the octree's voxels"), std::string::npos) << Read("err.txt");
  EXPECT_EQ(Run("profile --map " + Path("terrain.pcd") + " --path " + Path("outside.csv") + " --out " + Path("x.csv")), 1);
  EXPECT_NE(Read("err.txt").find("outside the map"), std::string::npos) << Read("err.txt");
  EXPECT_FALSE(fs::exists(Path("x.csv")));
}

}  // namespace
