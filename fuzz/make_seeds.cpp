// Writes the seed corpora of the fuzz targets: the inputs the unit tests use (test/core, test/ros),
// in each target's input form. Usage: make_seeds OUT_DIR (creates OUT_DIR/<target>/seed_NN).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <grid_map_msgs/GridMap.h>
#include <nav_msgs/Path.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>
#include <ros/serialization.h>
#include <sensor_msgs/PointCloud2.h>

#include "../test/support/map_messages.h"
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

using tsa_test::Serialize;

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
// layer_options: bits 2-5 of the layer byte (the variance layer named, the hole filling).
std::vector<std::uint8_t> GridMapSeed(int rows, int cols, std::uint16_t outer, std::uint16_t inner, bool two_layers,
                                      bool with_nan, std::uint8_t layer_options = 0) {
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
  w.U8(static_cast<std::uint8_t>(layers | layer_options));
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

// The input form of wire_check_fuzz.cpp (serialized messages): `bytes`, each of its cuts in `cuts`
// (a prefix of that many bytes; sizes past the end are left out), and the bytes with one byte appended.
void AddWithCuts(Corpus* corpus, const std::vector<std::uint8_t>& bytes, const std::vector<std::size_t>& cuts) {
  corpus->Add(bytes);
  for (const std::size_t n : cuts) {
    if (n < bytes.size()) corpus->Add(bytes.data(), n);
  }
  auto longer = bytes;
  longer.push_back(0);
  corpus->Add(longer);
}

// `bytes` with the 32-bit length prefix at `offset` replaced by `length`.
std::vector<std::uint8_t> Patched(std::vector<std::uint8_t> bytes, std::size_t offset, std::uint32_t length) {
  tsa_test::Patch(&bytes, offset, length);
  return bytes;
}

void AddWireCheckSeeds(const fs::path& out, const std::vector<sensor_msgs::PointCloud2>& clouds) {
  namespace ser = ros::serialization;
  Corpus wire(out, "wire_check");
  // Length prefixes that ask for more than the bytes, or whose byte count wraps in 32 bits (x 4, x 72).
  const std::uint32_t kHuge[] = {0xFFFFFFFFu, 0x7FFFFFFFu, 0x40000001u, 0x3FFFFFF0u, 0x038E38E4u};

  // GridMap: two layers with a circular-buffer start, and one of no layers at all.
  tsa_test::GridMapGeometry geometry;
  geometry.rows = 4;
  geometry.cols = 3;
  geometry.resolution_m = 0.5;
  geometry.center_x_m = 1.25;
  geometry.outer_start_index = 1;
  geometry.inner_start_index = 2;
  grid_map_msgs::GridMap map = tsa_test::GridMapWithoutLayers(geometry);
  map.basic_layers = {"elevation"};
  tsa_test::AddGridMapLayer(&map, geometry, "elevation", [](int r, int c) { return 0.1f * static_cast<float>(r + 4 * c); });
  tsa_test::AddGridMapLayer(&map, geometry, "variance", [](int, int) { return NAN; });
  const auto map_bytes = Serialize(map);
  AddWithCuts(&wire, map_bytes, {0, 15, ser::serializationLength(map.info), map_bytes.size() / 2, map_bytes.size() - 4, map_bytes.size() - 1});
  wire.Add(Serialize(tsa_test::GridMapWithoutLayers(geometry)));
  const std::size_t layers_at = ser::serializationLength(map.info);
  const std::size_t first_data_at = layers_at + ser::serializationLength(map.layers) + ser::serializationLength(map.basic_layers) + 4 +
                                    ser::serializationLength(map.data[0].layout);
  for (const std::uint32_t n : kHuge) {
    wire.Add(Patched(map_bytes, layers_at, n));
    wire.Add(Patched(map_bytes, first_data_at, n));
  }
  wire.Add(Patched(map_bytes, layers_at + ser::serializationLength(map.layers) + ser::serializationLength(map.basic_layers), 3));  // data[] count

  // PointCloud2: the clouds of pointcloud2_wire, the x, y, z cloud of the rostests.
  std::vector<sensor_msgs::PointCloud2> all = clouds;
  all.push_back(tsa_test::XyzCloud(5, 16));
  for (std::size_t i = 0; i < 5; ++i) tsa_test::SetCloudPoint(&all.back(), i, 0.1f * i, -0.2f * i, 0.05f);
  for (const auto& cloud : all) {
    const auto bytes = Serialize(cloud);
    AddWithCuts(&wire, bytes, {bytes.size() / 2, bytes.size() - 1});
  }
  const auto cloud_bytes = Serialize(all.back());
  const std::size_t cloud_data_at = cloud_bytes.size() - 1 - all.back().data.size() - 4;
  const std::size_t fields_at = ser::serializationLength(all.back().header) + 8;
  for (const std::uint32_t n : kHuge) {
    wire.Add(Patched(cloud_bytes, cloud_data_at, n));
    wire.Add(Patched(cloud_bytes, fields_at, n));
  }

  // Octomap: a binary and a full stream of a small tree.
  octomap::OcTree tree(0.1);
  FillTree(&tree);
  for (const bool binary : {true, false}) {
    const octomap_msgs::Octomap message = tsa_test::OctomapMessage(tree, binary);
    const auto bytes = Serialize(message);
    AddWithCuts(&wire, bytes, {bytes.size() / 2, bytes.size() - 1});
    const std::size_t id_at = ser::serializationLength(message.header) + 1;
    const std::size_t data_at = bytes.size() - message.data.size() - 4;
    for (const std::uint32_t n : kHuge) {
      wire.Add(Patched(bytes, id_at, n));
      wire.Add(Patched(bytes, data_at, n));
    }
  }

  // Path: three stamped poses (one with its own frame), and an empty path.
  nav_msgs::Path path;
  path.header.frame_id = "map";
  for (int i = 0; i < 3; ++i) {
    geometry_msgs::PoseStamped pose;
    pose.header.frame_id = i == 1 ? "odom" : "map";
    pose.pose.position.x = 0.5 * i;
    pose.pose.orientation.w = 1.0;
    path.poses.push_back(pose);
  }
  const auto path_bytes = Serialize(path);
  AddWithCuts(&wire, path_bytes, {path_bytes.size() / 2, path_bytes.size() - 1});
  wire.Add(Serialize(nav_msgs::Path()));
  const std::size_t poses_at = ser::serializationLength(path.header);
  for (const std::uint32_t n : kHuge) wire.Add(Patched(path_bytes, poses_at, n));
  wire.Add(Patched(path_bytes, poses_at + 4 + 4 + 8, 0xFFFFFFF0u));  // poses[0].header.frame_id, after seq and stamp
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

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::cerr << "make_seeds: cannot read " << path << "\n";
    std::exit(2);
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// `text` with the first occurrence of `from` replaced by `to` (unchanged when absent).
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) {
    std::cerr << "make_seeds: '" << from << "' not found\n";
    std::exit(2);
  }
  return text.replace(at, from.size(), to);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];

  const CloudSpec clouds[] = {
      {0, 16, 1, false, 0, false}, {4, 4, 3, false, 8, true}, {7, 5, 2, true, 0, false}, {11, 3, 3, true, 16, true},
      {24, 6, 5, false, 0, true}, {75, 5, 4, true, 0, true}};  // hole filling on (seq / 12 % 4 = 2, 2)
  Corpus wire(out, "pointcloud2_wire");
  Corpus fields(out, "pointcloud2_fields");
  std::vector<sensor_msgs::PointCloud2> made_clouds;
  for (const CloudSpec& spec : clouds) {
    const auto cloud = MakeCloud(spec);
    wire.Add(Serialize(cloud));
    fields.Add(Structured(cloud, static_cast<std::uint8_t>((spec.seq % 3) << 1 | (spec.seq % 4) << 3)));
    fields.Add(Structured(cloud, static_cast<std::uint8_t>((spec.seq % 3) << 1 | 2 << 5)));  // holes filled
    made_clouds.push_back(cloud);
  }
  AddWireCheckSeeds(out, made_clouds);

  Corpus grid_map(out, "grid_map");
  grid_map.Add(GridMapSeed(4, 3, 0, 0, false, false));
  grid_map.Add(GridMapSeed(4, 3, 1, 2, false, true));
  grid_map.Add(GridMapSeed(2, 5, 1, 4, true, false));
  grid_map.Add(GridMapSeed(6, 5, 2, 3, true, true, 2 << 4));            // variance layer, holes filled
  grid_map.Add(GridMapSeed(6, 5, 0, 0, false, true, 3 << 2 | 1 << 4));  // variance layer named but absent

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
  // Vehicle and modes YAML: the shipped files, then variants the unit tests refuse or accept (flow style,
  // a field missing, out of range, not a number, NaN, huge, an alias).
  const std::string vehicle_text = ReadFile(std::string(TSA_ROOT_DIR) + "/config/vehicle_666.yaml");
  Corpus vehicle(out, "vehicle_yaml");
  vehicle.Add(vehicle_text);
  const std::pair<const char*, const char*> vehicle_edits[] = {
      {"mass: 1200.0", "mass: -1200.0"},
      {"mass: 1200.0", "mass: .nan"},
      {"mass: 1200.0", "mass: 1e300"},
      {"length: 0.45", "length: 1e-300"},
      {"ixx: 450.0", "ixx: 4500.0"},
      {"ixy: 0.0", "ixy: 900.0"},
      {"nominal_angle_deg: 20.0", "nominal_angle_deg: 90.0"},
      {"com_fraction: 0.5", "com_fraction: 1.5"},
      {"radius: 0.40", "radius: [0.4]"},
      {"front_left:   [ 1.559862,  0.80, -0.25]", "front_left:   [ 1.559862,  0.80]"},
      {"chassis_mount_from_pivot: [-0.28, 0.0, 0.30]", "chassis_mount_from_pivot: &m [-0.28, 0.0, 0.30]"},
      {"stiffness: 80000.0", "stiffness: 8.0e4\n  stiffness: 1"},
      {"speed_limit: 9.0", "speed_limit: .inf"},
      {"gravity: 9.80665", "gravity: 0"},
      {"kp: 2000.0", "kp: 0x7d0"},
      // The optional passability section: stated, malformed, unknown.
      {"speed_limit: 9.0", "speed_limit: 9.0\npassability:\n  max_step_up_m: 0.5\n  max_grade_deg: 30\n  ground_clearance_m: 0.3"},
      {"speed_limit: 9.0", "speed_limit: 9.0\npassability:\n  max_step_down_m: .nan"},
      {"speed_limit: 9.0", "speed_limit: 9.0\npassability:\n  max_cross_slope_deg: -5"},
      {"speed_limit: 9.0", "speed_limit: 9.0\npassability:\n  max_stepup_m: 0.3"},
      {"speed_limit: 9.0", "speed_limit: 9.0\npassability: [1, 2]"},
  };
  for (const auto& edit : vehicle_edits) vehicle.Add(Replaced(vehicle_text, edit.first, edit.second));
  vehicle.Add(vehicle_text.substr(0, vehicle_text.size() / 2));
  vehicle.Add("{}");

  const std::string modes_text = ReadFile(std::string(TSA_ROOT_DIR) + "/config/modes.yaml");
  Corpus modes(out, "operation_modes");
  modes.Add(modes_text);
  const std::pair<const char*, const char*> modes_edits[] = {
      {"accel_limit_g: 0.8", "accel_limit_g: -0.8"},
      {"accel_limit_g: 0.8", "accel_limit_g: 1e308"},
      {"speed_cap_mps: 3.0", "speed_cap_mps: .inf"},
      {"name: driving", "name: patrol"},
      {"name: patrol", "name: [patrol]"},
      {"description: slow", "description: {a: b}"},
      {"accel_limit_g: 1.4", "accel_limit_g: one"},
  };
  for (const auto& edit : modes_edits) modes.Add(Replaced(modes_text, edit.first, edit.second));
  modes.Add("modes: [{name: a, accel_limit_g: 1, speed_cap_mps: 3}, {name: b, accel_limit_g: 2e-320, speed_cap_mps: 1e-300}]");
  modes.Add("modes: []");
  modes.Add("modes: [*x]");
  Corpus courses(out, "course");
  for (const char* name : {"mixed", "rough", "trail"}) courses.Add(ReadFile(std::string(TSA_ROOT_DIR) + "/config/courses/" + name + ".yaml"));
  const std::string short_course =
      "format: terrain_speed_arbiter/course\nformat_version: 1\nname: short\nds_m: 0.1\ntrack_width_m: 1.6\n"
      "stretches:\n  - {type: road, length_m: 40, turn_deg: 30, class: D, seed: 1}\n"
      "  - {type: bump, length_m: 10, height_m: 0.1, bump_length_m: 0.5, side: left}\n"
      "  - {type: pothole, length_m: 10, depth_m: 0.1, pothole_length_m: 0.6, class: C, seed: 2}\n"
      "  - {type: step, length_m: 10, height_m: -0.1, at_m: 3}\n  - {type: grade, length_m: 20, percent: 8}\n";
  courses.Add(short_course);
  const std::pair<const char*, const char*> course_edits[] = {
      {"type: bump", "type: hump"},          {"length_m: 40", "length_m: -40"},  {"class: D", "class: J"},
      {"turn_deg: 30", "turn_deg: 3000"},    {"seed: 1", "seed: -1"},            {"ds_m: 0.1", "ds_m: 1e-9"},
      {"percent: 8", "percent: .nan"},       {"at_m: 3", "at_m: 10"},            {"height_m: -0.1", "height_m: 0"},
      {"track_width_m: 1.6", "track_width_m: 1e300"},
  };
  for (const auto& edit : course_edits) courses.Add(Replaced(short_course, edit.first, edit.second));
  std::cout << "seeds written to " << out.string() << "\n";
  return 0;
}
