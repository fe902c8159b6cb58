// Octomap -> HeightGrid through liboctomap: column tops, z band, files, and malformed streams that must
// fail cleanly (never hang, never grow without bound).
#include "terrain_speed_arbiter/adapters/octomap_height_grid.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include <unistd.h>

#include "../support/map_messages.h"

namespace tsa {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("tsa_" + std::to_string(::getpid()) + "_" + name)).string();
}

template <class Tree>
void Occupy(Tree* tree, double x, double y, double z) {
  tree->updateNode(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)), true);
}

// Ground at z in [0, 0.2] (top 0.2) over x, y in [0, 1) at 0.1 m, a 0.5 m step at x in [0.5, 0.6),
// and a canopy voxel at z = 3 over (0.25, 0.25).
octomap::OcTree SmallTree() {
  octomap::OcTree tree(0.1);
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      const double x = 0.05 + 0.1 * i;
      const double y = 0.05 + 0.1 * j;
      Occupy(&tree, x, y, 0.05);
      Occupy(&tree, x, y, 0.15);
      if (i == 5) Occupy(&tree, x, y, 0.55);
    }
  }
  Occupy(&tree, 0.25, 0.25, 3.05);
  tree.updateNode(octomap::point3d(0.95f, 0.95f, 0.45f), false);  // a free voxel above the ground: ignored
  return tree;
}

template <class Tree>
octomap_msgs::Octomap ToMessage(const Tree& tree, bool binary) {
  return tsa_test::OctomapMessage(tree, binary, "/map");
}

OctomapGridOptions BelowTwoMetres() {
  OctomapGridOptions options;
  options.z_max_m = 2.0;
  return options;
}

void ExpectSmallTreeHeights(const HeightGridResult& result) {
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  const HeightGrid& grid = result.grid;
  EXPECT_EQ(grid.frame_id(), "map");
  ASSERT_EQ(grid.size_x(), 10);
  ASSERT_EQ(grid.size_y(), 10);
  EXPECT_NEAR(grid.origin_x_m(), 0.0, 1e-9);
  EXPECT_NEAR(grid.origin_y_m(), 0.0, 1e-9);
  for (int iy = 0; iy < 10; ++iy) {
    for (int ix = 0; ix < 10; ++ix) {
      EXPECT_NEAR(grid.height(ix, iy), ix == 5 ? 0.6 : 0.2, 1e-5) << ix << "," << iy;
    }
  }
  EXPECT_EQ(result.skipped, 1u);  // the canopy
}

TEST(OctomapToHeightGrid, BinaryAndFullMessagesGiveTheColumnTops) {
  octomap::OcTree tree = SmallTree();
  ExpectSmallTreeHeights(OctomapToHeightGrid(ToMessage(tree, true), BelowTwoMetres()));
  ExpectSmallTreeHeights(OctomapToHeightGrid(ToMessage(tree, false), BelowTwoMetres()));
  tree.prune();  // the ground merges into larger leaves, which must cover all their columns
  ExpectSmallTreeHeights(OctomapToHeightGrid(ToMessage(tree, true), BelowTwoMetres()));
}

TEST(OctomapToHeightGrid, TheZBandKeepsTheCanopyOut) {
  const octomap::OcTree tree = SmallTree();
  const auto everything = OctomapToHeightGrid(ToMessage(tree, true), OctomapGridOptions{});
  ASSERT_TRUE(everything.status.ok) << everything.status.reason;
  int ix = 0;
  int iy = 0;
  ASSERT_TRUE(everything.grid.CellAt(0.25, 0.25, &ix, &iy));
  EXPECT_NEAR(everything.grid.height(ix, iy), 3.1, 1e-5);
  OctomapGridOptions ground_only;
  ground_only.z_max_m = 0.3;  // the step's voxel centre (0.55) is out too
  const auto ground = OctomapToHeightGrid(ToMessage(tree, true), ground_only);
  ASSERT_TRUE(ground.status.ok);
  EXPECT_NEAR(ground.grid.height(ix, iy), 0.2, 1e-5);
  EXPECT_NEAR(ground.grid.height(5, 3), 0.2, 1e-5);
  OctomapGridOptions nothing;
  nothing.z_min_m = 10.0;
  const auto none = OctomapToHeightGrid(ToMessage(tree, true), nothing);
  EXPECT_FALSE(none.status.ok);
  EXPECT_NE(none.status.reason.find("no occupied voxel has its centre in the z band"), std::string::npos);
}

// A corridor as a building scan gives it: a floor at 0 m and a ceiling 2.8 m up over every column. Each
// column's highest voxel is the ceiling; with the band the node sets (2 m above a vehicle standing on the
// floor, base frame 0.7 m up) the floor is the ground, and the ceiling's voxels are counted above the band.
TEST(OctomapToHeightGrid, ACeilingAboveTheBandIsNotTheGround) {
  octomap::OcTree tree(0.08);
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 25; ++j) {
      const double x = 0.04 + 0.08 * i, y = 0.04 + 0.08 * j;
      Occupy(&tree, x, y, -0.04);
      Occupy(&tree, x, y, 2.84);
    }
  }
  const auto everything = OctomapToHeightGrid(ToMessage(tree, true), OctomapGridOptions{});
  ASSERT_TRUE(everything.status.ok) << everything.status.reason;
  EXPECT_NEAR(everything.grid.height(10, 10), 2.88, 1e-5);  // without a band: the ceiling
  OctomapGridOptions band;
  band.z_max_m = 0.7 + 2.0;
  const auto floor = OctomapToHeightGrid(ToMessage(tree, true), band);
  ASSERT_TRUE(floor.status.ok) << floor.status.reason;
  for (int ix = 0; ix < floor.grid.size_x(); ++ix) {
    for (int iy = 0; iy < floor.grid.size_y(); ++iy) EXPECT_NEAR(floor.grid.height(ix, iy), 0.0, 1e-5) << ix << "," << iy;
  }
  EXPECT_EQ(floor.above_band, floor.skipped);
  EXPECT_GE(floor.above_band, 1u);
}

TEST(OctomapToHeightGrid, ColorAndStampedTreesReadAsFullStreams) {
  octomap::ColorOcTree color(0.1);
  octomap::OcTreeStamped stamped(0.1);
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      color.updateNode(octomap::point3d(0.05f + 0.1f * i, 0.05f + 0.1f * j, 0.15f), true)->setColor(10, 20, 30);
      Occupy(&stamped, 0.05 + 0.1 * i, 0.05 + 0.1 * j, 0.15);
    }
  }
  for (const auto& message : {ToMessage(color, false), ToMessage(stamped, false), ToMessage(color, true)}) {
    const auto result = OctomapToHeightGrid(message, OctomapGridOptions{});
    ASSERT_TRUE(result.status.ok) << message.id << ": " << result.status.reason;
    EXPECT_NEAR(result.grid.height(4, 7), 0.2, 1e-5) << message.id;
    EXPECT_EQ(result.used, 100u);
  }
}

TEST(OctomapToHeightGrid, CoarserCellsReduceTheColumnTops) {
  const octomap::OcTree tree = SmallTree();
  OctomapGridOptions options = BelowTwoMetres();
  options.resolution_m = 0.2;
  const auto mean = OctomapToHeightGrid(ToMessage(tree, true), options);
  ASSERT_TRUE(mean.status.ok) << mean.status.reason;
  ASSERT_EQ(mean.grid.size_x(), 5);
  // Cell x in [0.4, 0.6) holds columns with tops 0.2 and 0.6.
  EXPECT_NEAR(mean.grid.height(2, 1), 0.4, 1e-5);
  options.statistic = CellStatistic::kMax;
  EXPECT_NEAR(OctomapToHeightGrid(ToMessage(tree, true), options).grid.height(2, 1), 0.6, 1e-5);
  options.resolution_m = 0.05;
  const auto finer = OctomapToHeightGrid(ToMessage(tree, true), options);
  EXPECT_FALSE(finer.status.ok);
  EXPECT_NE(finer.status.reason.find("finer than the octree's voxels"), std::string::npos);
}

// A column top is quantized to its voxel: variance r^2 / 12, divided by the number of column tops a
// coarser cell averages.
TEST(OctomapToHeightGrid, CellsStateTheVoxelQuantizationVariance) {
  const octomap::OcTree tree = SmallTree();
  const double quantization = 0.1 * 0.1 / 12.0;
  const auto native = OctomapToHeightGrid(ToMessage(tree, true), BelowTwoMetres());
  ASSERT_TRUE(native.status.ok) << native.status.reason;
  ASSERT_TRUE(native.grid.has_variance());
  for (const float v : native.grid.variances_m2()) EXPECT_NEAR(v, quantization, 1e-9);
  OctomapGridOptions options = BelowTwoMetres();
  options.resolution_m = 0.2;
  const auto mean = OctomapToHeightGrid(ToMessage(tree, true), options);
  ASSERT_TRUE(mean.status.ok) << mean.status.reason;
  EXPECT_NEAR(mean.grid.variance_m2(2, 1), quantization / 4.0, 1e-9);  // four column tops averaged
  options.statistic = CellStatistic::kMax;
  EXPECT_NEAR(OctomapToHeightGrid(ToMessage(tree, true), options).grid.variance_m2(2, 1), quantization, 1e-9);
  options.cell_variance = false;
  EXPECT_FALSE(OctomapToHeightGrid(ToMessage(tree, true), options).grid.has_variance());
}

// 0.04 m voxels into 0.1 m cells: the column centres 0.02, 0.06, 0.10, ... fall on every other cell
// boundary (0.1, 0.3, ...), and belong to the cell above it, so the cells average 2, 3, 2, 3 columns.
TEST(OctomapToHeightGrid, ColumnCentresOnACellBoundaryBelongToTheCellAbove) {
  octomap::OcTree tree(0.04);
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 5; ++j) Occupy(&tree, 0.02 + 0.04 * i, 0.02 + 0.04 * j, 0.02);
  }
  OctomapGridOptions options;
  options.resolution_m = 0.1;
  options.fill_holes_max_cells = 0;
  const auto result = OctomapToHeightGrid(ToMessage(tree, true), options);
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  ASSERT_EQ(result.grid.size_x(), 4);
  ASSERT_EQ(result.grid.size_y(), 2);
  const double quantization = 0.04 * 0.04 / 12.0;
  const int columns[4] = {2, 3, 2, 3};
  for (int ix = 0; ix < 4; ++ix) {
    EXPECT_NEAR(result.grid.variance_m2(ix, 0), quantization / (columns[ix] * 2), 1e-12) << ix;  // rows: 0.02, 0.06
    EXPECT_NEAR(result.grid.variance_m2(ix, 1), quantization / (columns[ix] * 3), 1e-12) << ix;  // 0.10, 0.14, 0.18
  }
}

TEST(OctomapToHeightGrid, FillsAMissingColumn) {
  octomap::OcTree tree(0.1);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      if (i == 2 && j == 3) continue;  // one column without ground
      Occupy(&tree, 0.05 + 0.1 * i, 0.05 + 0.1 * j, 0.05 + 0.1 * i);
    }
  }
  const auto filled = OctomapToHeightGrid(ToMessage(tree, true), OctomapGridOptions{});
  ASSERT_TRUE(filled.status.ok) << filled.status.reason;
  EXPECT_EQ(filled.filled_cells, 1u);
  EXPECT_TRUE(filled.grid.filled(2, 3));
  EXPECT_NEAR(filled.grid.height(2, 3), 0.3, 1e-5);  // the ground's top between its neighbours
  EXPECT_TRUE(std::isnan(filled.grid.variance_m2(2, 3)));
  EXPECT_DOUBLE_EQ(filled.grid.KnownFraction(), 1.0);
  OctomapGridOptions off;
  off.fill_holes_max_cells = 0;
  const auto unfilled = OctomapToHeightGrid(ToMessage(tree, true), off);
  EXPECT_EQ(unfilled.filled_cells, 0u);
  EXPECT_TRUE(std::isnan(unfilled.grid.height(2, 3)));
}

TEST(LoadOctomapFile, ReadsBtAndOtFiles) {
  const octomap::OcTree tree = SmallTree();
  const std::string bt = TempPath("map.bt");
  const std::string ot = TempPath("map.ot");
  ASSERT_TRUE(tree.writeBinaryConst(bt));
  ASSERT_TRUE(tree.write(ot));
  const auto from_bt = LoadOctomapFile(bt, BelowTwoMetres(), "/odom");
  const auto from_ot = LoadOctomapFile(ot, BelowTwoMetres(), "odom");
  std::filesystem::remove(bt);
  std::filesystem::remove(ot);
  ASSERT_TRUE(from_bt.status.ok) << from_bt.status.reason;
  ASSERT_TRUE(from_ot.status.ok) << from_ot.status.reason;
  EXPECT_EQ(from_bt.grid.frame_id(), "odom");
  EXPECT_EQ(from_bt.grid.heights_m(), from_ot.grid.heights_m());
  EXPECT_NEAR(from_ot.grid.height(5, 5), 0.6, 1e-5);
}

TEST(LoadOctomapFile, RejectsMalformedFilesWithAReason) {
  std::stringstream data;
  SmallTree().writeBinaryData(data);
  const std::string tree_bytes = data.str();
  const std::string header = "# Octomap OcTree binary file\n# comment\nid OcTree\nsize ";
  struct Case {
    const char* name;
    std::string content;
    const char* reason_part;
  };
  std::size_t nodes = 0;
  ASSERT_TRUE(ValidateOctreeStream(reinterpret_cast<const std::uint8_t*>(tree_bytes.data()), tree_bytes.size(), true, 4,
                                   1000000, &nodes).ok);
  const std::string size = std::to_string(nodes);
  const Case cases[] = {
      {"not octomap", "hello\nworld\n", "is not an OctoMap file"},
      {"empty file", "", "no header line"},
      {"no data line", header + size + "\nres 0.1\n", "no 'data' line"},
      {"no size line", "# Octomap OcTree binary file\nid OcTree\nres 0.1\ndata\n" + tree_bytes, "no 'size' line"},
      {"size mismatch", header + "7\nres 0.1\ndata\n" + tree_bytes, "announces 7 nodes"},
      {"bad res", header + size + "\nres abc\ndata\n" + tree_bytes, "res is not a number"},
      {"zero res", header + size + "\nres 0\ndata\n" + tree_bytes, "resolution must be finite and > 0"},
      {"unknown id", "# Octomap OcTree binary file\nid OcTreeFancy\nsize " + size + "\nres 0.1\ndata\n" + tree_bytes, "unknown octree id 'OcTreeFancy'"},
      {"truncated", header + size + "\nres 0.1\ndata\n" + tree_bytes.substr(0, tree_bytes.size() / 2), "truncated"},
      {"no tree", header + "0\nres 0.1\ndata\n", "stream is empty"},
  };
  const std::string path = TempPath("bad.bt");
  for (const Case& c : cases) {
    std::ofstream(path, std::ios::binary) << c.content;
    const auto result = LoadOctomapFile(path, OctomapGridOptions{});
    EXPECT_FALSE(result.status.ok) << c.name;
    EXPECT_NE(result.status.reason.find(c.reason_part), std::string::npos)
        << c.name << ": expected '" << c.reason_part << "' in: " << result.status.reason;
  }
  std::filesystem::remove(path);
  EXPECT_FALSE(LoadOctomapFile("/nonexistent/map.bt", OctomapGridOptions{}).status.ok);
}

TEST(OctomapToHeightGrid, RejectsMalformedMessagesWithAReason) {
  const octomap::OcTree tree = SmallTree();
  const auto binary = ToMessage(tree, true);
  const auto full = ToMessage(tree, false);
  struct Case {
    const char* name;
    octomap_msgs::Octomap message;
    const char* reason_part;
  };
  std::vector<Case> cases;
  const auto with = [&](const char* name, const octomap_msgs::Octomap& base, const char* reason, auto&& edit) {
    octomap_msgs::Octomap message = base;
    edit(message);
    cases.push_back({name, message, reason});
  };
  with("empty data", binary, "stream is empty", [](auto& m) { m.data.clear(); });
  with("empty full data", full, "full stream is empty", [](auto& m) { m.data.clear(); });
  with("zero resolution", binary, "resolution must be finite and > 0, got 0", [](auto& m) { m.resolution = 0.0; });
  with("negative resolution", full, "resolution must be finite and > 0", [](auto& m) { m.resolution = -0.1; });
  with("NaN resolution", binary, "resolution must be finite and > 0, got nan", [](auto& m) { m.resolution = std::nan(""); });
  // Found by fuzz/octomap_full and octomap_binary: a huge resolution made liboctomap's float voxel
  // centres infinite (an "ok" grid without one known cell); a denormal one overflowed the grid
  // arithmetic (UB). Both are outside the accepted voxel sizes now.
  with("huge resolution", full, "resolution 1e+71 m is outside [0.0001, 10000] m", [](auto& m) { m.resolution = 1e71; });
  with("denormal resolution", binary, "is outside [0.0001, 10000] m", [](auto& m) { m.resolution = 5e-315; });
  with("unknown id", full, "unknown octree id 'OcTreeX'", [](auto& m) { m.id = "OcTreeX"; });
  with("empty id", binary, "unknown octree id ''", [](auto& m) { m.id = ""; });
  with("binary data flagged full", binary, "really a full one", [](auto& m) { m.binary = false; });
  with("full data flagged binary", full, "really binary", [](auto& m) { m.binary = true; });
  with("truncated binary", binary, "truncated", [](auto& m) { m.data.resize(m.data.size() - 3); });
  with("truncated full", full, "truncated", [](auto& m) { m.data.resize(m.data.size() - 1); });
  with("trailing bytes", binary, "bytes follow the end of the tree", [](auto& m) { m.data.push_back(0); });
  with("color payload on an OcTree stream", full, "really a full one", [](auto& m) { m.id = "ColorOcTree"; });
  with("root without children", binary, "no voxel below its root", [](auto& m) { m.data.assign(2, 0); });
  for (const Case& c : cases) {
    const HeightGridResult result = OctomapToHeightGrid(c.message, OctomapGridOptions{});
    EXPECT_FALSE(result.status.ok) << c.name;
    EXPECT_NE(result.status.reason.find(c.reason_part), std::string::npos)
        << c.name << ": expected '" << c.reason_part << "' in: " << result.status.reason;
  }
}

TEST(ValidateOctreeStream, CountsTheNodesLiboctomapBuilds) {
  octomap::OcTree tree = SmallTree();
  for (bool binary : {true, false}) {
    const auto message = ToMessage(tree, binary);
    std::size_t nodes = 0;
    const Status status = ValidateOctreeStream(reinterpret_cast<const std::uint8_t*>(message.data.data()),
                                               message.data.size(), binary, 4, 1u << 20, &nodes);
    ASSERT_TRUE(status.ok) << status.reason;
    EXPECT_EQ(nodes, tree.size());
  }
}

TEST(ValidateOctreeStream, BoundsDepthAndNodeCount) {
  // A chain of inner nodes (code 11 on child 0) 17 levels deep: liboctomap would recurse past its depth.
  std::vector<std::uint8_t> chain;
  for (int level = 0; level < 17; ++level) {
    chain.push_back(0x03);
    chain.push_back(0x00);
  }
  const Status deep = ValidateOctreeStream(chain.data(), chain.size(), true, 4, 1000, nullptr);
  EXPECT_FALSE(deep.ok);
  EXPECT_NE(deep.reason.find("deeper than 16 levels"), std::string::npos) << deep.reason;
  // The same for a full stream: a node with children at depth 16.
  std::vector<std::uint8_t> full_chain;
  for (int level = 0; level < 18; ++level) {
    const float log_odds = 1.0f;
    const auto* p = reinterpret_cast<const std::uint8_t*>(&log_odds);
    full_chain.insert(full_chain.end(), p, p + 4);
    full_chain.push_back(level < 17 ? 0x01 : 0x00);
  }
  const Status full_deep = ValidateOctreeStream(full_chain.data(), full_chain.size(), false, 4, 1000, nullptr);
  EXPECT_FALSE(full_deep.ok);
  EXPECT_NE(full_deep.reason.find("deeper than 16 levels"), std::string::npos) << full_deep.reason;
  // A valid tree larger than max_nodes is refused before liboctomap allocates it.
  const auto message = ToMessage(SmallTree(), true);
  OctomapGridOptions options;
  options.max_nodes = 50;
  const auto result = OctomapToHeightGrid(message, options);
  EXPECT_FALSE(result.status.ok);
  EXPECT_NE(result.status.reason.find("more than max_nodes = 50"), std::string::npos) << result.status.reason;
  // A non-finite occupancy value in a full stream.
  auto full = ToMessage(SmallTree(), false);
  const float nan = std::nanf("");
  std::memcpy(full.data.data(), &nan, 4);
  EXPECT_NE(OctomapToHeightGrid(full, OctomapGridOptions{}).status.reason.find("non-finite occupancy"), std::string::npos);
}

TEST(OctomapToHeightGrid, EveryPrefixAndRandomBytesFailCleanlyAndQuickly) {
  const auto binary = ToMessage(SmallTree(), true);
  const auto full = ToMessage(SmallTree(), false);
  const auto start = std::chrono::steady_clock::now();
  for (const auto* base : {&binary, &full}) {
    for (std::size_t n = 0; n < base->data.size(); ++n) {
      octomap_msgs::Octomap message = *base;
      message.data.resize(n);
      EXPECT_FALSE(OctomapToHeightGrid(message, OctomapGridOptions{}).status.ok) << n;
    }
  }
  std::mt19937_64 rng(20240613);
  std::uniform_int_distribution<int> byte(-128, 127);
  std::uniform_int_distribution<std::size_t> length(1, 4096);
  int accepted = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    octomap_msgs::Octomap message = trial % 2 == 0 ? binary : full;
    message.data.resize(length(rng));
    for (auto& b : message.data) b = static_cast<std::int8_t>(byte(rng));
    const auto result = OctomapToHeightGrid(message, OctomapGridOptions{});
    if (result.status.ok) {
      ++accepted;  // a random stream can happen to be a valid small tree; it is then bounded like any other
      EXPECT_LE(result.grid.cell_count(), kDefaultAdapterMaxCells);
    } else {
      EXPECT_FALSE(result.status.reason.empty());
    }
  }
  EXPECT_LT(accepted, 20);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 20.0);  // a guard against hangs, not a timing target
}

TEST(OctomapGridOptions, RejectsInvalidValues) {
  OctomapGridOptions options;
  std::string why;
  options.z_min_m = 1.0;
  options.z_max_m = 1.0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("z_min_m < z_max_m"), std::string::npos);
  options = {};
  options.z_max_m = std::nan("");
  EXPECT_FALSE(options.IsValid(&why));
  options = {};
  options.resolution_m = -0.1;
  EXPECT_FALSE(options.IsValid(&why));
  options = {};
  options.max_nodes = 0;
  EXPECT_THROW(OctomapToHeightGrid(ToMessage(SmallTree(), true), options), std::invalid_argument);
  options = {};
  options.fill_holes_max_cells = kMaxFillHolesCells + 1;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("fill_holes_max_cells must be in [0, 32] cells, got 33"), std::string::npos) << why;
}

}  // namespace
}  // namespace tsa
