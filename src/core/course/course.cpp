// The course file: parsing (structure, types, unknown keys, defaults) and Course::IsValid (ranges and
// fits). Messages name the file's keys, with the stretch (doc/course.md, Errors).
#include "terrain_speed_arbiter/core/course/course.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/text_file.h"
#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/common/yaml_fields.h"
#include "terrain_speed_arbiter/core/roughness/road_psd.h"

namespace tsa {
namespace {

constexpr char kFormatName[] = "terrain_speed_arbiter/course";
constexpr int kFormatVersion = 1;

std::string Join(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) out += (i == 0 ? "" : ", ") + words[i];
  return out;
}

/// Throws naming the first key of `map` that is not in `allowed`.
void RefuseUnknownKeys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& prefix,
                       const std::string& context) {
  for (const auto& entry : map) {
    const std::string key = entry.first.as<std::string>("");
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw YamlFieldError(prefix + key + ": unknown field" + context + " (expected " + Join(allowed) + ")");
    }
  }
}

/// Reads the fields of one mapping, every message starting with `prefix` ("course.ds_m: ..." at the top,
/// "course.stretches[3] (bump 'x'): height_m: ..." in a stretch).
class FieldReader {
 public:
  FieldReader(const YAML::Node& map, std::string prefix) : map_(map), prefix_(std::move(prefix)) {}

  bool Has(const std::string& key) const { return static_cast<bool>(map_[key]); }
  const std::string& prefix() const { return prefix_; }

  YAML::Node Required(const std::string& key, const std::string& note = "") const {
    const YAML::Node node = map_[key];
    if (!node) throw YamlFieldError(prefix_ + key + ": missing field" + note);
    return node;
  }
  double Number(const std::string& key) const { return YamlNumber(Required(key), prefix_ + key); }
  double NumberOr(const std::string& key, double fallback) const { return Has(key) ? Number(key) : fallback; }
  long long Integer(const std::string& key) const { return YamlInteger(Required(key), prefix_ + key); }
  std::string String(const std::string& key) const { return YamlString(Required(key), prefix_ + key); }
  std::string StringOr(const std::string& key, const std::string& fallback) const {
    return Has(key) ? String(key) : fallback;
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const {
    throw YamlFieldError(prefix_ + key + ": " + message);
  }

 private:
  const YAML::Node& map_;
  std::string prefix_;
};

StretchType ParseStretchType(const FieldReader& reader) {
  const std::string name = reader.String("type");
  for (StretchType type :
       {StretchType::kRoad, StretchType::kBump, StretchType::kStep, StretchType::kPothole, StretchType::kGrade}) {
    if (name == StretchTypeName(type)) return type;
  }
  reader.Fail("type", "expected one of road, bump, step, pothole, grade, got '" + name + "'");
}

BumpTracks ParseSide(const FieldReader& reader, BumpTracks fallback) {
  if (!reader.Has("side")) return fallback;
  const std::string name = reader.String("side");
  if (name == "both") return BumpTracks::kBoth;
  if (name == "left") return BumpTracks::kLeft;
  if (name == "right") return BumpTracks::kRight;
  reader.Fail("side", "expected both, left or right, got '" + name + "'");
}

StretchSurface ParseSurface(const FieldReader& reader, StretchType type) {
  StretchSurface surface;
  const bool has_class = reader.Has("class"), has_s0 = reader.Has("s0");
  if (has_class && has_s0) reader.Fail("class, s0", "give one of them, not both");
  if (reader.Has("sub_level") && !has_class) reader.Fail("sub_level", "given without class");
  if (has_class) {
    const std::string letter = reader.String("class");
    if (letter.size() != 1 || letter[0] < 'A' || letter[0] > 'H') {
      reader.Fail("class", "expected one of A to H, got '" + letter + "'");
    }
    surface.road_class = letter[0];
    if (reader.Has("sub_level")) {
      const long long level = reader.Integer("sub_level");
      if (level < 1 || level > kSubLevelsPerClass) {
        reader.Fail("sub_level", "expected an integer in 1..6, got " + std::to_string(level));
      }
      surface.sub_level = static_cast<int>(level);
      surface.s0_micro_m3 = PaperSubLevelS0(surface.road_class, surface.sub_level);
    } else {
      surface.s0_micro_m3 = PaperClass(surface.road_class).average_micro_m3;
    }
  } else if (has_s0) {
    surface.s0_micro_m3 = reader.Number("s0");
  }
  surface.random = has_class || has_s0;
  if (!surface.random) {
    if (reader.Has("seed")) reader.Fail("seed", "given without a random surface (class or s0)");
    if (type == StretchType::kRoad) {
      throw YamlFieldError(reader.prefix() +
                           "a road stretch needs a random surface: give class (A to H, optional "
                           "sub_level) or s0, and seed");
    }
    return surface;
  }
  reader.Required("seed", " (a random surface needs one)");
  const long long seed = reader.Integer("seed");
  if (seed < 0) reader.Fail("seed", "expected an integer >= 0, got " + std::to_string(seed));
  surface.seed = static_cast<std::uint64_t>(seed);
  return surface;
}

CourseStretch ParseStretch(const YAML::Node& node, std::size_t index) {
  const std::string bare = "course.stretches[" + std::to_string(index) + "]";
  if (!node.IsMap()) throw YamlFieldError(bare + ": expected a mapping");
  CourseStretch stretch;
  {
    const FieldReader early(node, bare + ": ");
    stretch.type = ParseStretchType(early);
    stretch.name = early.StringOr("name", "");
  }
  const std::string prefix = "course.stretches[" + std::to_string(index) + "] (" + StretchTypeName(stretch.type) +
                             (stretch.name.empty() ? "" : " '" + stretch.name + "'") + "): ";
  const FieldReader reader(node, prefix);

  std::vector<std::string> allowed = {"type", "name", "length_m", "turn_deg", "class", "sub_level", "s0", "seed"};
  switch (stretch.type) {
    case StretchType::kRoad:
      break;
    case StretchType::kBump:
      allowed.insert(allowed.end(), {"height_m", "bump_length_m", "shape", "at_m", "side"});
      break;
    case StretchType::kStep:
      allowed.insert(allowed.end(), {"height_m", "at_m", "side"});
      break;
    case StretchType::kPothole:
      allowed.insert(allowed.end(), {"depth_m", "pothole_length_m", "at_m", "side"});
      break;
    case StretchType::kGrade:
      allowed.insert(allowed.end(), {"percent"});
      break;
  }
  RefuseUnknownKeys(node, allowed, prefix, std::string(" for a ") + StretchTypeName(stretch.type) + " stretch");

  stretch.length_m = reader.Number("length_m");
  stretch.turn_rad = DegToRad(reader.NumberOr("turn_deg", 0.0));
  stretch.surface = ParseSurface(reader, stretch.type);
  switch (stretch.type) {
    case StretchType::kRoad:
      break;
    case StretchType::kBump: {
      stretch.height_m = reader.Number("height_m");
      stretch.feature_length_m = reader.Number("bump_length_m");
      const std::string shape = reader.StringOr("shape", "cosine");
      if (shape == "cosine") {
        stretch.shape = BumpShape::kCosine;
      } else if (shape == "halfround") {
        stretch.shape = BumpShape::kHalfRound;
      } else {
        reader.Fail("shape", "expected cosine or halfround, got '" + shape + "'");
      }
      stretch.at_m = reader.NumberOr("at_m", 0.5 * (stretch.length_m - stretch.feature_length_m));
      stretch.side = ParseSide(reader, BumpTracks::kBoth);
      break;
    }
    case StretchType::kStep:
      stretch.height_m = reader.Number("height_m");
      stretch.at_m = reader.NumberOr("at_m", 0.5 * stretch.length_m);
      stretch.side = ParseSide(reader, BumpTracks::kBoth);
      break;
    case StretchType::kPothole:
      stretch.depth_m = reader.Number("depth_m");
      stretch.feature_length_m = reader.Number("pothole_length_m");
      stretch.at_m = reader.NumberOr("at_m", 0.5 * (stretch.length_m - stretch.feature_length_m));
      stretch.side = ParseSide(reader, BumpTracks::kLeft);
      break;
    case StretchType::kGrade:
      stretch.grade_percent = reader.Number("percent");
      break;
  }
  return stretch;
}

Course ParseOrThrow(const std::string& yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw YamlFieldError(std::string("course: not valid YAML: ") + e.what());
  }
  if (!root.IsMap()) throw YamlFieldError("course: expected a YAML mapping at the top");
  const FieldReader reader(root, "course.");
  RefuseUnknownKeys(root,
                    {"format", "format_version", "name", "ds_m", "start", "coherence", "track_width_m", "stretches"},
                    "course.", "");
  const std::string format = reader.String("format");
  if (format != kFormatName) reader.Fail("format", std::string("expected '") + kFormatName + "', got '" + format + "'");
  const long long version = reader.Integer("format_version");
  if (version != kFormatVersion) {
    reader.Fail("format_version", "expected " + std::to_string(kFormatVersion) + ", got " + std::to_string(version));
  }
  Course course;
  course.name = reader.String("name");
  course.ds_m = reader.NumberOr("ds_m", course.ds_m);
  course.track_width_m = reader.Number("track_width_m");
  const std::string coherence = reader.StringOr("coherence", "ammon");
  if (coherence == "ammon") {
    course.coherence = CoherenceModel::kAmmon;
  } else if (coherence == "isotropic") {
    course.coherence = CoherenceModel::kIsotropic;
  } else {
    reader.Fail("coherence", "expected ammon or isotropic, got '" + coherence + "'");
  }
  if (reader.Has("start")) {
    const YAML::Node start = root["start"];
    if (!start.IsMap()) reader.Fail("start", "expected a mapping {x_m, y_m, heading_deg}");
    RefuseUnknownKeys(start, {"x_m", "y_m", "heading_deg"}, "course.start.", "");
    const FieldReader start_reader(start, "course.start.");
    course.start_x_m = start_reader.NumberOr("x_m", 0.0);
    course.start_y_m = start_reader.NumberOr("y_m", 0.0);
    course.start_heading_rad = DegToRad(start_reader.NumberOr("heading_deg", 0.0));
  }
  const YAML::Node stretches = reader.Required("stretches");
  if (!stretches.IsSequence() || stretches.size() == 0) reader.Fail("stretches", "expected a non-empty list");
  for (std::size_t k = 0; k < stretches.size(); ++k) course.stretches.push_back(ParseStretch(stretches[k], k));
  std::string why;
  if (!course.IsValid(&why)) throw YamlFieldError(why);
  return course;
}

/// The range and fit checks of one stretch; `where` is its prefix. Returns false with `why` set.
bool StretchIsValid(const CourseStretch& st, double track_width_m, const std::string& where, std::string* why) {
  const auto fail = [&](const std::string& key, const std::string& message) {
    return Invalid(why, where + key + ": " + message);
  };
  const std::string d = DescribeValue(st.length_m);
  if (!(std::isfinite(st.length_m) && st.length_m > 0.0)) return fail("length_m", "expected > 0, got " + d);
  if (!std::isfinite(st.turn_rad))
    return fail("turn_deg", "expected a finite number, got " + DescribeValue(RadToDeg(st.turn_rad)));
  // Curvature radius length / |turn| at least the track width: the inner track never turns backwards.
  if (std::fabs(st.turn_rad) * track_width_m > st.length_m) {
    const double max_deg = RadToDeg(st.length_m / track_width_m);
    return fail("turn_deg", "expected |turn_deg| <= " + DescribeValue(max_deg) +
                                " (a curvature radius of at least the track width " + DescribeValue(track_width_m) +
                                " m over length_m " + d + "), got " + DescribeValue(RadToDeg(st.turn_rad)) +
                                " (radius " + DescribeValue(st.length_m / std::fabs(st.turn_rad)) + " m)");
  }
  const StretchSurface& surface = st.surface;
  if (surface.random) {
    if (!(std::isfinite(surface.s0_micro_m3) && surface.s0_micro_m3 > 0.0)) {
      return fail("s0", "expected > 0 [1e-6 m^3], got " + DescribeValue(surface.s0_micro_m3));
    }
    if (surface.road_class != '\0' && (surface.road_class < 'A' || surface.road_class > 'H')) {
      return fail("class", std::string("expected one of A to H, got '") + surface.road_class + "'");
    }
    if (surface.sub_level < 0 || surface.sub_level > kSubLevelsPerClass ||
        (surface.sub_level > 0 && surface.road_class == '\0')) {
      return fail("sub_level", "expected 1..6 with a class, got " + std::to_string(surface.sub_level));
    }
  } else if (st.type == StretchType::kRoad) {
    return Invalid(why, where + "a road stretch needs a random surface");
  }
  const auto fits = [&](const char* length_key, const char* what) {
    const double len = st.feature_length_m;
    if (!(std::isfinite(len) && len > 0.0)) return fail(length_key, "expected > 0, got " + DescribeValue(len));
    if (!(len < st.length_m)) return fail(length_key, "expected < length_m " + d + ", got " + DescribeValue(len));
    if (!(std::isfinite(st.at_m) && st.at_m >= 0.0 && st.at_m + len <= st.length_m)) {
      return fail("at_m", std::string("expected the ") + what + " [at_m, at_m + " + length_key +
                              "] within the stretch [0, " + d + "], got [" + DescribeValue(st.at_m) + ", " +
                              DescribeValue(st.at_m + len) + "]");
    }
    return true;
  };
  switch (st.type) {
    case StretchType::kRoad:
      return true;
    case StretchType::kBump:
      if (!(std::isfinite(st.height_m) && st.height_m > 0.0))
        return fail("height_m", "expected > 0, got " + DescribeValue(st.height_m));
      if (st.shape != BumpShape::kCosine && st.shape != BumpShape::kHalfRound)
        return fail("shape", "expected cosine or halfround");
      return fits("bump_length_m", "bump");
    case StretchType::kPothole:
      if (!(std::isfinite(st.depth_m) && st.depth_m > 0.0))
        return fail("depth_m", "expected > 0, got " + DescribeValue(st.depth_m));
      return fits("pothole_length_m", "pothole");
    case StretchType::kStep:
      if (!(std::isfinite(st.height_m) && st.height_m != 0.0)) {
        return fail("height_m",
                    "expected a finite nonzero value (negative: a step down), got " + DescribeValue(st.height_m));
      }
      if (!(std::isfinite(st.at_m) && st.at_m >= 0.0 && st.at_m < st.length_m)) {
        return fail("at_m", "expected in [0, length_m " + d + "), got " + DescribeValue(st.at_m));
      }
      return true;
    case StretchType::kGrade:
      if (!(std::isfinite(st.grade_percent) && std::fabs(st.grade_percent) <= kMaxCourseGradePercent)) {
        return fail("percent", "expected |percent| <= " + DescribeValue(kMaxCourseGradePercent) + ", got " +
                                   DescribeValue(st.grade_percent));
      }
      return true;
  }
  return fail("type", "unknown stretch type");
}

}  // namespace

const char* StretchTypeName(StretchType type) {
  switch (type) {
    case StretchType::kRoad:
      return "road";
    case StretchType::kBump:
      return "bump";
    case StretchType::kStep:
      return "step";
    case StretchType::kPothole:
      return "pothole";
    case StretchType::kGrade:
      return "grade";
  }
  return "unknown";
}

std::string StretchLabel(const Course& course, std::size_t index) {
  Require(index < course.stretches.size(), "StretchLabel index", "< " + std::to_string(course.stretches.size()), index);
  const CourseStretch& st = course.stretches[index];
  return "stretches[" + std::to_string(index) + "] (" + StretchTypeName(st.type) +
         (st.name.empty() ? "" : " '" + st.name + "'") + ")";
}

double Course::length_m() const {
  double total = 0.0;
  for (const CourseStretch& st : stretches) total += st.length_m;
  return total;
}

bool Course::IsValid(std::string* why) const {
  if (!(std::isfinite(ds_m) && ds_m > 0.0 && ds_m <= 0.5)) {
    return Invalid(why, "course.ds_m: expected a value in (0, 0.5], got " + DescribeValue(ds_m));
  }
  if (!(std::isfinite(track_width_m) && track_width_m > 0.0)) {
    return Invalid(why, "course.track_width_m: expected > 0, got " + DescribeValue(track_width_m));
  }
  if (!(std::isfinite(start_x_m) && std::isfinite(start_y_m) && std::isfinite(start_heading_rad))) {
    return Invalid(why, "course.start: expected finite x_m, y_m, heading_deg");
  }
  if (coherence != CoherenceModel::kAmmon && coherence != CoherenceModel::kIsotropic) {
    return Invalid(why, "course.coherence: expected ammon or isotropic");
  }
  if (stretches.empty()) return Invalid(why, "course.stretches: expected a non-empty list");
  for (std::size_t k = 0; k < stretches.size(); ++k) {
    if (!StretchIsValid(stretches[k], track_width_m, "course." + StretchLabel(*this, k) + ": ", why)) return false;
  }
  const double samples = length_m() / ds_m;
  if (!(samples <= kMaxCourseSamples)) {
    return Invalid(why, "course: expected at most " + DescribeValue(kMaxCourseSamples) +
                            " samples (length / ds_m), got " + DescribeValue(samples));
  }
  return true;
}

CourseLoadResult ParseCourse(const std::string& yaml_text) {
  CourseLoadResult result;
  try {
    result.course = ParseOrThrow(yaml_text);
    result.status = Status::Ok();
  } catch (const std::exception& e) {
    result.course = Course{};
    result.status = Status::Failure(e.what());
  }
  return result;
}

CourseLoadResult LoadCourse(const std::string& path) {
  return ParseTextFile<CourseLoadResult>(path, "course", [](const std::string& text) { return ParseCourse(text); });
}

}  // namespace tsa
