// Writes the seed corpora of the fuzz targets: the inputs the unit tests use (test/core, test/ros),
// in each target's input form. Usage: make_seeds OUT_DIR (creates OUT_DIR/<target>/seed_NN).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <grid_map_msgs/GridMap.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>
#include <ros/serialization.h>
#include <sensor_msgs/PointCloud2.h>

#include "fuzz_input.h"
#include "terrain_speed_arbiter/core/database/accel_database.h"

namespace {

namespace fs = std::filesystem;

class Corpus {
 public:
  Corpus(const fs::path& root, const std::string& target) : dir_(root / target) { fs::create_directories(dir_); }
  void Add(const void* data, std::size_t size) {
    char name[32];
    std::snprintf(name, sizeof name, "seed_%02d", count_++);
    std::ofstream(dir_ / name, std::ios::binary).write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  void Add(const std::string& text) { Add(text.data(), text.size()); }
  void Add(const std::vector<std::uint8_t>& bytes) { Add(bytes.data(), bytes.size()); }

 private:
  fs::path dir_;
  int count_ = 0;
};

struct CloudSpec {
  std::uint32_t seq;  // picks the options of pointcloud2_wire
  std::uint32_t width, height;
  bool float64;
  std::uint32_t row_padding;  // bytes after each row
  bool with_nan;
};

// x, y, z (+ intensity) on a tilted plane, as the adapter tests build them.
sensor_msgs::PointCloud2 MakeCloud(const CloudSpec& spec) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.seq = spec.seq;
  cloud.header.frame_id = "/map";
  cloud.width = spec.width;
  cloud.height = spec.height;
  const std::uint8_t type = spec.float64 ? 8 : 7;
  const std::uint32_t value = spec.float64 ? 8 : 4;
  const char* names[] = {"x", "y", "z", "intensity"};
  for (std::uint32_t i = 0; i < 4; ++i) {
    sensor_msgs::PointField field;
    field.name = names[i];
    field.offset = i * value;
    field.datatype = i == 3 ? 7 : type;
    field.count = 1;
    cloud.fields.push_back(field);
  }
  cloud.point_step = 4 * value;
  cloud.row_step = cloud.point_step * spec.width + spec.row_padding;
  cloud.data.assign(std::size_t{cloud.row_step} * spec.height, 0);
  for (std::uint32_t r = 0; r < spec.height; ++r) {
    for (std::uint32_t c = 0; c < spec.width; ++c) {
      std::uint8_t* p = cloud.data.data() + std::size_t{r} * cloud.row_step + std::size_t{c} * cloud.point_step;
      double xyz[3] = {0.1 * c + 0.05, 0.1 * r + 0.05, 0.2 + 0.05 * c - 0.02 * r};
      if (spec.with_nan && (r + c) % 5 == 0) xyz[2] = NAN;
      for (int a = 0; a < 3; ++a) {
        if (spec.float64) {
          std::memcpy(p + a * 8, &xyz[a], 8);
        } else {
          const float f = static_cast<float>(xyz[a]);
          std::memcpy(p + a * 4, &f, 4);
        }
      }
    }
  }
  return cloud;
}

std::vector<std::uint8_t> Serialize(const sensor_msgs::PointCloud2& cloud) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(cloud));
  ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, cloud);
  return bytes;
}

// The input form of pointcloud2_fields_fuzz.cpp.
std::vector<std::uint8_t> Structured(const sensor_msgs::PointCloud2& cloud, std::uint8_t flags) {
  tsa_fuzz::ByteWriter w;
  w.U8(flags);
  w.U32(cloud.height);
  w.U32(cloud.width);
  w.U32(cloud.point_step);
  w.U32(cloud.row_step);
  w.U8(static_cast<std::uint8_t>(cloud.fields.size()));
  for (const auto& f : cloud.fields) {
    w.U8(f.name == "x" ? 0 : f.name == "y" ? 1 : f.name == "z" ? 2 : 3);
    w.U32(f.offset);
    w.U8(f.datatype);
    w.U32(f.count);
  }
  w.Bytes(cloud.data.data(), cloud.data.size());
  return w.bytes();
}

// The input form of grid_map_fuzz.cpp: rows x cols at 0.5 m, column-major, with start indices.
std::vector<std::uint8_t> GridMapSeed(int rows, int cols, std::uint16_t outer, std::uint16_t inner, bool two_layers,
                                      bool with_nan) {
  tsa_fuzz::ByteWriter w;
  const double r = 0.5;
  w.F64(r);
  w.F64(rows * r);
  w.F64(cols * r);
  w.F64(1.25);
  w.F64(-0.75);
  w.U16(outer);
  w.U16(inner);
  const int layers = two_layers ? 2 : 1;
  w.U8(static_cast<std::uint8_t>(layers));
  if (two_layers) w.U8(1);  // variance first, elevation second
  w.U8(0);
  w.U8(static_cast<std::uint8_t>(layers));
  for (int a = 0; a < layers; ++a) {
    w.U8(2);
    w.U8(0);  // column_index
    w.U32(static_cast<std::uint32_t>(cols));
    w.U32(static_cast<std::uint32_t>(rows * cols));
    w.U8(1);  // row_index
    w.U32(static_cast<std::uint32_t>(rows));
    w.U32(static_cast<std::uint32_t>(rows));
    w.U32(0);
    w.U32(static_cast<std::uint32_t>(rows * cols));
    for (int k = 0; k < rows * cols; ++k) {
      w.F32(with_nan && k % 4 == 1 ? NAN : static_cast<float>(0.1 * k + a));
    }
  }
  return w.bytes();
}

// A few occupied voxels on a slope and a free one above, as in the OctoMap adapter tests.
template <class Tree>
void FillTree(Tree* tree) {
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      tree->updateNode(octomap::point3d(0.05f + 0.1f * i, 0.05f + 0.1f * j, 0.05f + 0.1f * (i / 2)), true);
    }
  }
  tree->updateNode(octomap::point3d(0.95f, 0.95f, 0.45f), false);
  tree->updateNode(octomap::point3d(0.35f, 0.15f, 1.55f), true);  // a canopy voxel for the z band
}

// The input form of octomap_fuzz.h.
std::vector<std::uint8_t> OctomapSeed(std::uint8_t id, std::uint8_t out_resolution, bool band, const std::string& stream) {
  tsa_fuzz::ByteWriter w;
  w.U8(id);
  w.U8(out_resolution);
  w.U8(band ? 1 : 0);
  w.U8(out_resolution % 3);
  w.F64(0.1);
  w.F32(-1.0f);
  w.F32(1.0f);
  w.Bytes(stream.data(), stream.size());
  return w.bytes();
}

tsa::AccelDatabase MakeDatabase() {
  tsa::AccelDatabaseProvenance provenance;
  provenance.vehicle_name = "vehicle_666";
  provenance.vehicle_sha256 = std::string(64, 'a');
  provenance.tool_version = "test";
  provenance.build_date_utc = "2026-12-13T00:00:00Z";
  provenance.base_seed = 42;
  provenance.roads_per_level = 3;
  provenance.generator = YAML::Load("{model: test, length_m: 100}");
  provenance.simulator = YAML::Load("{dt_s: 0.001}");
  const std::vector<double> levels = {16.0, 64.0, 256.0};
  const std::vector<double> speeds = {1.0, 3.0, 5.0};
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> scatter(0.9, 1.1);
  std::vector<tsa::AccelCell> cells;
  for (const double s0 : levels) {
    for (const double v : speeds) {
      tsa::AccelCell cell;
      for (int r = 0; r < 3; ++r) cell.a_max_per_road_mps2.push_back(0.3 * v * std::sqrt(s0 / 64.0) * scatter(random));
      cells.push_back(cell);
    }
  }
  return tsa::AccelDatabase(provenance, levels, speeds, cells);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];

  const CloudSpec clouds[] = {
      {0, 16, 1, false, 0, false}, {4, 4, 3, false, 8, true}, {7, 5, 2, true, 0, false}, {11, 3, 3, true, 16, true}};
  Corpus wire(out, "pointcloud2_wire");
  Corpus fields(out, "pointcloud2_fields");
  for (const CloudSpec& spec : clouds) {
    const auto cloud = MakeCloud(spec);
    wire.Add(Serialize(cloud));
    fields.Add(Structured(cloud, static_cast<std::uint8_t>((spec.seq % 3) << 1 | (spec.seq % 4) << 3)));
  }

  Corpus grid_map(out, "grid_map");
  grid_map.Add(GridMapSeed(4, 3, 0, 0, false, false));
  grid_map.Add(GridMapSeed(4, 3, 1, 2, false, true));
  grid_map.Add(GridMapSeed(2, 5, 1, 4, true, false));

  Corpus binary(out, "octomap_binary");
  Corpus full(out, "octomap_full");
  {
    octomap::OcTree tree(0.1);
    FillTree(&tree);
    std::ostringstream b, f;
    tree.writeBinaryData(b);
    tree.writeData(f);
    binary.Add(OctomapSeed(0, 0, false, b.str()));
    binary.Add(OctomapSeed(0, 32, true, b.str()));
    full.Add(OctomapSeed(0, 0, false, f.str()));
    full.Add(OctomapSeed(0, 16, true, f.str()));
  }
  {
    octomap::ColorOcTree tree(0.1);
    FillTree(&tree);
    std::ostringstream f;
    tree.writeData(f);
    full.Add(OctomapSeed(1, 0, true, f.str()));
  }
  {
    octomap::OcTreeStamped tree(0.1);
    FillTree(&tree);
    std::ostringstream f;
    tree.writeData(f);
    full.Add(OctomapSeed(2, 0, false, f.str()));
  }

  Corpus path(out, "path_csv");
  path.Add("# planner output\nx,y,yaw\n0,0,0\n\n1.5,-2,0.1\n");
  path.Add("x,y\n0,0\n0.3,0\n7,0\n7.05,0\n9,0\n");
  {
    std::ostringstream arc;
    arc << "x,y\n";
    for (int k = 0; k <= 20; ++k) arc << 6.0 * std::sin(k * 0.05) << "," << 6.0 - 6.0 * std::cos(k * 0.05) << "\n";
    path.Add(arc.str());
  }
  path.Add("x,y\n-4,-3\n-4,-3\n2,-3\n2,5\n-4,5\n");  // a duplicate and a hairpin over the unknown block
  path.Add("x,y\n0,1\nnan,1\n");

  Corpus profile(out, "profile_csv");
  profile.Add("s,z_left,z_right\n0,0.1,0.2\n0.05,0.3,0.4\n0.1,0.5,nan\n");
  profile.Add("# comment\ns,z\n1.0,0.25\n1.5,0.5\n");
  profile.Add("s,z\n0,1\n0.1,1\n0.3,1\n0.4,1\n");
  profile.Add("s,z\n0.2,1\n0.1,1\n");

  Corpus database(out, "accel_database");
  const std::string good = tsa::AccelDatabaseToYaml(MakeDatabase());
  database.Add(good);
  database.Add(good.substr(0, good.size() / 2));
  database.Add("[1, 2, 3]");
  std::cout << "seeds written to " << out.string() << "\n";
  return 0;
}
