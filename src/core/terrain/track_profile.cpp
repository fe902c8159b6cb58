#include "terrain_speed_arbiter/core/terrain/track_profile.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/csv.h"
#include "terrain_speed_arbiter/core/common/text_file.h"

namespace tsa {

void CopySamples(const TrackProfiles& from, std::size_t first, std::size_t last, TrackProfiles* out) {
  out->ds_m = from.ds_m;
  out->s_start_m = from.s_m(first);
  out->single_track = from.single_track;
  out->map_cell_m = from.map_cell_m;
  out->behind_vehicle_m = 0.0;
  const auto begin = static_cast<std::ptrdiff_t>(first), end = static_cast<std::ptrdiff_t>(last) + 1;
  out->z_left_m.assign(from.z_left_m.begin() + begin, from.z_left_m.begin() + end);
  out->z_right_m.assign(from.z_right_m.begin() + begin, from.z_right_m.begin() + end);
  out->noise_var_left_m2.clear();
  out->noise_var_right_m2.clear();
}

double TrackProfiles::valid_fraction() const {
  if (size() == 0) return 0.0;
  std::size_t known = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    if (std::isfinite(z_left_m[i]) && std::isfinite(z_right_m[i])) ++known;
  }
  return static_cast<double>(known) / static_cast<double>(size());
}

std::string TrackProfiles::Inconsistency() const {
  if (z_left_m.size() != z_right_m.size()) {
    return "left and right tracks differ in length (" + std::to_string(z_left_m.size()) + " vs " +
           std::to_string(z_right_m.size()) + " samples)";
  }
  if (noise_var_left_m2.size() != noise_var_right_m2.size() ||
      (!noise_var_left_m2.empty() && noise_var_left_m2.size() != z_left_m.size())) {
    return "noise variances (" + std::to_string(noise_var_left_m2.size()) + " left, " +
           std::to_string(noise_var_right_m2.size()) + " right) must be empty or one per sample (" +
           std::to_string(z_left_m.size()) + ")";
  }
  if (!(std::isfinite(map_cell_m) && map_cell_m >= 0.0)) return "map_cell_m must be finite and >= 0";
  if (!std::isfinite(s_start_m)) return "s_start_m is not finite";
  if (size() > 0 && !(std::isfinite(ds_m) && ds_m > 0.0)) return "ds_m must be finite and > 0";
  if (!(std::isfinite(behind_vehicle_m) && behind_vehicle_m >= 0.0 && behind_vehicle_m <= length_m())) {
    return "behind_vehicle_m must be finite, >= 0 and within the samples' length " + DescribeValue(length_m()) + " m, got " +
           DescribeValue(behind_vehicle_m);
  }
  return {};
}

ProfileReadResult ParseProfileCsv(const std::string& text) {
  ProfileReadResult result;
  std::size_t columns = 0;
  std::vector<double> s_values;
  TrackProfiles& profiles = result.profiles;

  for (const CsvRecord& record : SplitCsvRecords(text)) {
    const std::vector<std::string>& cells = record.cells;
    if (columns == 0) {
      if (cells.size() == 2 && cells[0] == "s" && cells[1] == "z") {
        columns = 2;
      } else if (cells.size() == 3 && cells[0] == "s" && cells[1] == "z_left" && cells[2] == "z_right") {
        columns = 3;
      } else {
        result.status = Status::Failure(CsvWhere(record) + "expected header 's,z' or 's,z_left,z_right', got '" +
                                        record.text + "'");
        return result;
      }
      continue;
    }
    if (cells.size() != columns) {
      result.status = Status::Failure(CsvWhere(record) + "expected " + std::to_string(columns) +
                                      " columns, got " + std::to_string(cells.size()));
      return result;
    }
    double values[3] = {0.0, 0.0, 0.0};
    for (std::size_t c = 0; c < columns; ++c) {
      if (!ParseCsvNumber(cells[c], &values[c])) {
        result.status = Status::Failure(CsvWhere(record) + "column " + std::to_string(c + 1) +
                                        " is not a number: '" + cells[c] + "'");
        return result;
      }
      if (std::isinf(values[c]) || (c == 0 && std::isnan(values[c]))) {
        result.status = Status::Failure(CsvWhere(record) + "column " + std::to_string(c + 1) +
                                        " must be finite (heights may be nan for unknown), got '" + cells[c] + "'");
        return result;
      }
    }
    s_values.push_back(values[0]);
    profiles.z_left_m.push_back(values[1]);
    profiles.z_right_m.push_back(columns == 3 ? values[2] : values[1]);
  }

  if (columns == 0) {
    result.status = Status::Failure("no header: expected 's,z' or 's,z_left,z_right'");
    return result;
  }
  if (s_values.size() < 2) {
    result.status = Status::Failure("expected at least 2 samples, got " + std::to_string(s_values.size()));
    return result;
  }
  const double ds = (s_values.back() - s_values.front()) / static_cast<double>(s_values.size() - 1);
  if (!(ds > 0.0)) {
    result.status = Status::Failure("s must increase, got s from " + std::to_string(s_values.front()) + " to " +
                                    std::to_string(s_values.back()));
    return result;
  }
  // Finite s values can still span more than double's range (-1e308 .. 1e308): ds is then infinite and
  // every step comparison below is NaN or inf, so they would all pass.
  if (!std::isfinite(ds)) {
    result.status = Status::Failure("s spans more than a double can hold (" + std::to_string(s_values.front()) +
                                    " to " + std::to_string(s_values.back()) + ")");
    return result;
  }
  const double tolerance = 1e-4 * ds;
  for (std::size_t i = 1; i < s_values.size(); ++i) {
    const double step = s_values[i] - s_values[i - 1];
    if (std::abs(step - ds) > tolerance) {
      result.status = Status::Failure("s must be uniform with step " + std::to_string(ds) + " m, got step " +
                                      std::to_string(step) + " m before sample " + std::to_string(i));
      return result;
    }
    if (std::abs(s_values[i] - (s_values.front() + static_cast<double>(i) * ds)) > tolerance) {
      result.status = Status::Failure("s drifts from a uniform grid at sample " + std::to_string(i));
      return result;
    }
  }
  profiles.s_start_m = s_values.front();
  profiles.ds_m = ds;
  profiles.single_track = (columns == 2);
  result.status = Status::Ok();
  return result;
}

ProfileReadResult ReadProfileCsv(const std::string& path) {
  return ParseTextFile<ProfileReadResult>(path, "profile", [](const std::string& text) { return ParseProfileCsv(text); });
}

void WriteProfileCsv(const std::string& path, const TrackProfiles& profiles) {
  const std::string problem = profiles.Inconsistency();
  if (!problem.empty()) throw std::invalid_argument("WriteProfileCsv: " + problem);
  std::ofstream file(path);
  if (!file) throw std::runtime_error("cannot write profile file '" + path + "'");
  file << (profiles.single_track ? "s,z\n" : "s,z_left,z_right\n");
  char buffer[96];
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    if (profiles.single_track) {
      std::snprintf(buffer, sizeof buffer, "%.9g,%.9g\n", profiles.s_m(i), profiles.z_left_m[i]);
    } else {
      std::snprintf(buffer, sizeof buffer, "%.9g,%.9g,%.9g\n", profiles.s_m(i), profiles.z_left_m[i],
                    profiles.z_right_m[i]);
    }
    file << buffer;
  }
  if (!file) throw std::runtime_error("error while writing profile file '" + path + "'");
}

}  // namespace tsa
