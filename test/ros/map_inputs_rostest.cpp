// Map inputs. Three arbiters, map_type grid_map, cloud and octomap, get the same terrain (a
// class E random road) as a GridMap at 0.1 m, a point cloud of 4 points per 0.1 m cell and an OcTree of
// 0.02 m voxels, with the same path and tf: their limits must agree. Then each receives malformed
// messages of its kind (and all of them malformed paths): each node stays up, keeps its rate, never
// raises its limit and is fail-safe while the input is bad, and recovers when good input returns.
#include "rostest_support.h"

#include <limits>
#include <map>
#include <random>

namespace {

using terrain_speed_arbiter::SpeedLimits;
using tsa_test::Feeder;
using tsa_test::IsFailsafe;
using tsa_test::IsOk;
using tsa_test::ModeLimit;
using tsa_test::Recorder;

// A mode's limit at the roughness's point estimate (the paper's rule).
double PointLimit(const SpeedLimits& m, const std::string& mode) {
  for (const auto& limit : m.limits) {
    if (limit.mode == mode) return limit.max_speed_at_point_estimate;
  }
  return std::nan("");
}

constexpr double kFallback = 0.5;  // fallback_speed of arbiter_test.yaml [m/s]
constexpr double kRateHz = 10.0;
const char* kModes[] = {"patrol", "driving", "attack", "retreat"};

Feeder* feeder = nullptr;
std::map<std::string, Recorder*> nodes;  // by map type
tsa_test::Terrain* terrain = nullptr;

SpeedLimits Decided(const std::string& type) {
  SpeedLimits m;
  EXPECT_TRUE(nodes[type]->WaitFor([](const SpeedLimits& x) { return IsOk(x) && x.commanded_speed > kFallback; }, 40.0, &m))
      << type << ": no decided limit";
  return m;
}

TEST(MapInputs, SameTerrainSameLimits) {
  const SpeedLimits grid_map = Decided("grid_map");
  const SpeedLimits cloud = Decided("cloud");
  const SpeedLimits octomap = Decided("octomap");
  for (const SpeedLimits* other : {&cloud, &octomap}) {
    const std::string name = other == &cloud ? "cloud" : "octomap";
    // Roughness within 40 % (S(Omega0) estimates of the same road through different binning: exact
    // cell values alias the road's short waves into the noise band, where they read as noise and are
    // removed; averaged cells alias less), the same class, and every mode's limit at the point estimate
    // within 0.5 m/s, patrol's within 0.8 (the test database has one level per class: 40 % of roughness
    // between two levels moves patrol's limit by up to 0.8 m/s there, measured 0.74 for the octomap's S0
    // 926 against the grid map's 670). At the confidence each map's limit is bounded by its own estimate's
    // spread (clouds and voxels state more noise than exact cells): at most its point estimate's.
    EXPECT_NEAR(other->road.roughness, grid_map.road.roughness, 0.4 * grid_map.road.roughness) << name;
    EXPECT_EQ(other->road.road_class, grid_map.road.road_class) << name;
    for (const char* mode : kModes) {
      EXPECT_NEAR(PointLimit(*other, mode), PointLimit(grid_map, mode), std::string(mode) == "patrol" ? 0.8 : 0.5) << name << " " << mode;
      EXPECT_LE(ModeLimit(*other, mode), PointLimit(*other, mode) + 1e-9) << name << " " << mode;
    }
    std::cout << name << " vs grid_map: S0 " << other->road.roughness << " vs " << grid_map.road.roughness;
    for (const char* mode : kModes) {
      std::cout << ", " << mode << " " << ModeLimit(*other, mode) << " (" << PointLimit(*other, mode) << ") vs "
                << ModeLimit(grid_map, mode) << " (" << PointLimit(grid_map, mode) << ")";
    }
    std::cout << std::endl;
  }
  // The limits are decided by the terrain, not by the caps (patrol 3, driving 6, attack/retreat 9).
  EXPECT_LT(ModeLimit(grid_map, "patrol"), 3.0 - 0.1);
}

// Spoils the input with `spoil` for hold_s: the node of `type` (or every node, for "all") must go
// fail-safe, never above what stood before, at its rate; `restore` brings it back.
void Malformed(const std::string& type, const std::function<void()>& spoil, const std::function<void()>& restore,
               double hold_s = 2.5) {
  std::vector<std::string> types = type == "all" ? std::vector<std::string>{"grid_map", "cloud", "octomap"}
                                                 : std::vector<std::string>{type};
  std::map<std::string, double> before;
  for (const std::string& t : types) before[t] = Decided(t).commanded_speed;
  const double t0 = ros::WallTime::now().toSec();
  spoil();
  ros::WallDuration(hold_s).sleep();
  const double t1 = ros::WallTime::now().toSec();
  restore();
  for (const std::string& t : types) {
    const auto received = nodes[t]->Since(t0);
    // Settled: fail-safe at least 1 s after the input went bad (a decision on the last good input
    // may still finish just after it); from then on it must stay at the fallback.
    bool failsafe = false;
    std::string reason;
    for (const auto& r : received) {
      if (r.wall_s > t1) break;
      EXPECT_LE(r.msg.commanded_speed, before[t] + 1e-9) << t << ": the limit rose on malformed input";
      if (failsafe) EXPECT_LE(r.msg.commanded_speed, kFallback) << t << ": rose again while the input stays malformed";
      if (IsFailsafe(r.msg) && !failsafe && r.wall_s >= t0 + 1.0) {
        failsafe = true;
        reason = r.msg.reason;
        EXPECT_EQ(r.msg.commanded_speed, kFallback) << t;
      }
    }
    EXPECT_TRUE(failsafe) << t << ": not fail-safe on malformed input";
    std::cout << t << ": fail-safe reason: " << reason << std::endl;
    EXPECT_GT(tsa_test::Rate(received, t0, t1), 0.6 * kRateHz) << t << ": publishing rate on malformed input";
    Decided(t);  // it is alive and recovers
  }
}

TEST(MalformedGridMap, ShortData) {
  grid_map_msgs::GridMap bad = feeder->grid_map_template();
  bad.data[0].data.resize(bad.data[0].data.size() / 2);
  Malformed("grid_map", [&] { feeder->SetGridMapOverride(&bad); }, [] { feeder->SetGridMapOverride(nullptr); });
}

TEST(MalformedGridMap, MissingLayer) {
  grid_map_msgs::GridMap bad = feeder->grid_map_template();
  bad.layers = {"traversability"};
  Malformed("grid_map", [&] { feeder->SetGridMapOverride(&bad); }, [] { feeder->SetGridMapOverride(nullptr); });
}

TEST(MalformedGridMap, NoLayoutAndZeroResolution) {
  grid_map_msgs::GridMap bad = feeder->grid_map_template();
  bad.data[0].layout.dim.clear();
  bad.info.resolution = 0.0;
  Malformed("grid_map", [&] { feeder->SetGridMapOverride(&bad); }, [] { feeder->SetGridMapOverride(nullptr); });
}

TEST(MalformedGridMap, AllUnknown) {
  grid_map_msgs::GridMap bad = feeder->grid_map_template();
  std::fill(bad.data[0].data.begin(), bad.data[0].data.end(), std::numeric_limits<float>::quiet_NaN());
  Malformed("grid_map", [&] { feeder->SetGridMapOverride(&bad); }, [] { feeder->SetGridMapOverride(nullptr); });
}

TEST(MalformedCloud, TruncatedData) {
  sensor_msgs::PointCloud2 bad = tsa_test::MakeCloud(*terrain);
  bad.data.resize(bad.data.size() - 7);
  Malformed("cloud", [&] { feeder->SetCloudOverride(&bad); }, [] { feeder->SetCloudOverride(nullptr); });
}

TEST(MalformedCloud, NoZFieldAndBadStep) {
  sensor_msgs::PointCloud2 bad = tsa_test::MakeCloud(*terrain);
  bad.fields.resize(2);
  bad.point_step = 4;
  Malformed("cloud", [&] { feeder->SetCloudOverride(&bad); }, [] { feeder->SetCloudOverride(nullptr); });
}

TEST(MalformedOctomap, GarbageBytes) {
  octomap_msgs::Octomap bad;
  bad.header.frame_id = "map";
  bad.binary = true;
  bad.id = "OcTree";
  bad.resolution = tsa_test::kVoxel;
  std::mt19937_64 rng(5);
  for (int i = 0; i < 4096; ++i) bad.data.push_back(static_cast<std::int8_t>(rng() & 0xff));
  Malformed("octomap", [&] { feeder->SetOctomapOverride(&bad); }, [] { feeder->SetOctomapOverride(nullptr); });
}

TEST(MalformedOctomap, TruncatedTreeAndUnknownId) {
  octomap_msgs::Octomap bad = tsa_test::MakeOctomap(*terrain);
  bad.data.resize(bad.data.size() / 3);
  Malformed("octomap", [&] { feeder->SetOctomapOverride(&bad); }, [] { feeder->SetOctomapOverride(nullptr); });
  bad = tsa_test::MakeOctomap(*terrain);
  bad.id = "NotATree";
  bad.resolution = -1.0;
  Malformed("octomap", [&] { feeder->SetOctomapOverride(&bad); }, [] { feeder->SetOctomapOverride(nullptr); });
}

TEST(MalformedPath, Empty) {
  nav_msgs::Path bad = tsa_test::MakePath();
  bad.poses.clear();
  Malformed("all", [&] { feeder->SetPathOverride(&bad); }, [] { feeder->SetPathOverride(nullptr); });
}

TEST(MalformedPath, NotFinite) {
  nav_msgs::Path bad = tsa_test::MakePath();
  for (std::size_t i = 0; i < bad.poses.size(); i += 3) bad.poses[i].pose.position.y = std::nan("");
  Malformed("all", [&] { feeder->SetPathOverride(&bad); }, [] { feeder->SetPathOverride(nullptr); });
}

TEST(MalformedPath, UnknownFrameAndZeroStamp) {
  nav_msgs::Path bad = tsa_test::MakePath();
  bad.header.frame_id = "/nowhere";
  Malformed("all", [&] { feeder->SetPathOverride(&bad); }, [] { feeder->SetPathOverride(nullptr); });
  bad = tsa_test::MakePath();
  bad.header.stamp = ros::Time(0);
  // A zero stamp is refused, so the last good path ages out (path_timeout 2 s).
  Malformed("all", [&] { feeder->SetPathOverride(&bad, true); }, [] { feeder->SetPathOverride(nullptr); }, 4.5);
}

}  // namespace

int main(int argc, char** argv) {
  return tsa_test::RostestMain(argc, argv, "map_inputs_rostest", [](ros::NodeHandle& nh) {
    tsa_test::Terrain terrain_instance(1024.0, 83);
    Feeder feeder_instance(nh);
    feeder_instance.AddGridMap("/grid_map/elevation_map", tsa_test::MakeGridMap(terrain_instance));
    feeder_instance.AddCloud("/cloud/terrain_cloud", tsa_test::MakeCloud(terrain_instance));
    feeder_instance.AddOctomap("/octomap/octomap_binary", tsa_test::MakeOctomap(terrain_instance));
    Recorder grid_map(nh, "/grid_map"), cloud(nh, "/cloud"), octomap(nh, "/octomap");
    nodes = {{"grid_map", &grid_map}, {"cloud", &cloud}, {"octomap", &octomap}};
    feeder = &feeder_instance;
    terrain = &terrain_instance;
    feeder_instance.Start();
    return RUN_ALL_TESTS();
  });
}
