// `tsa drive-course`: the closed loop on a course file (DriveCourse), the course oracle beside it
// (ComputeCourseOracle) and what the run did, as text or JSON, with an optional per-sample trace CSV.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "terrain_speed_arbiter/core/arbiter.h"
#include "terrain_speed_arbiter/core/course/course.h"
#include "terrain_speed_arbiter/core/course/course_drive.h"
#include "terrain_speed_arbiter/core/course/course_oracle.h"
#include "terrain_speed_arbiter/core/dynamics/simulator.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"

namespace tsa {
namespace cli {
namespace {

constexpr double kG_mps2 = 9.80665;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// A config file of the source tree, the default of --vehicle, --db and --modes (as tsa decide's --modes).

// "stretch 3 'speed bump'", or "stretch 3 (bump)" for an unnamed stretch: for the text output.
std::string StretchText(const Course& course, std::size_t index) {
  const CourseStretch& stretch = course.stretches[index];
  return "stretch " + std::to_string(index) +
         (stretch.name.empty() ? std::string(" (") + StretchTypeName(stretch.type) + ")" : " '" + stretch.name + "'");
}

// a / b, NaN when b is not a finite positive number (JSON null, "n/a" in text).
double Ratio(double a, double b) { return std::isfinite(a) && std::isfinite(b) && b > 0.0 ? a / b : kNaN; }

// The trace file, written beside its target (OUT.partial) and renamed over it when complete, so that a
// run killed part-way or a full disk never leaves a file that looks whole. Opened before the run: an
// unwritable place fails at once, not after minutes of simulation.
class AtomicTextFile {
 public:
  explicit AtomicTextFile(std::string path) : path_(std::move(path)), partial_(path_ + ".partial") {
    file_ = std::fopen(partial_.c_str(), "w");
    if (file_ == nullptr) error_ = "cannot create '" + partial_ + "': " + std::strerror(errno);
  }
  ~AtomicTextFile() {
    if (file_ != nullptr) {
      std::fclose(file_);
      std::remove(partial_.c_str());
    }
  }
  AtomicTextFile(const AtomicTextFile&) = delete;
  AtomicTextFile& operator=(const AtomicTextFile&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  std::FILE* stream() const { return file_; }

  /// Flushes, closes and renames; false (with error()) when any write, the close or the rename failed.
  bool Commit() {
    if (!ok()) return false;
    errno = 0;
    const bool written = std::fflush(file_) == 0 && std::ferror(file_) == 0;
    const int write_errno = errno;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!written || !closed) {
      error_ = "cannot write '" + partial_ + "': " + std::strerror(written ? errno : write_errno);
    } else if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
      error_ = "cannot rename '" + partial_ + "' to '" + path_ + "': " + std::strerror(errno);
    }
    if (!ok()) std::remove(partial_.c_str());
    return ok();
  }

 private:
  std::string path_;
  std::string partial_;
  std::FILE* file_ = nullptr;
  std::string error_;
};

// One row per trace sample; stretch, oracle speed and track heights only on the course (0 <= s <= length).
void WriteTrace(std::FILE* out, const CourseLayout& layout, const CourseDriveResult& result, const CourseOracle* oracle) {
  std::fprintf(out, "time_s,s_m,speed_mps,command_mps,limit_mps,peak_accel_mps2,accel_limit_mps2,fallback,stretch,"
                    "oracle_mps,z_left_m,z_right_m,accel_mps2,com_s_m\n");
  for (const DriveSample& sample : result.trace) {
    std::fprintf(out, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,", sample.time_s, sample.s_m, sample.speed_mps, sample.command_mps,
                 sample.limit_mps, sample.peak_accel_mps2, result.accel_limit_mps2, sample.fallback ? 1 : 0);
    if (std::isfinite(sample.s_m) && sample.s_m >= 0.0 && sample.s_m <= layout.length_m()) {
      const std::size_t stretch = layout.StretchIndexAt(sample.s_m);
      const TrackHeights z = layout.HeightsAt(sample.s_m);
      std::fprintf(out, "%zu,", stretch);
      if (oracle != nullptr) std::fprintf(out, "%.4f", oracle->stretches[stretch].speed_mps);
      std::fprintf(out, ",%.6f,%.6f,", z.left_m, z.right_m);
    } else {
      std::fprintf(out, "-1,,,,");
    }
    std::fprintf(out, "%.6f,%.6f\n", sample.accel_mps2, sample.com_s_m);
  }
}

void WriteJson(std::ostream& stream, const std::string& course_file, const CourseLayout& layout, const std::string& mode,
               CourseSensor sensor, const CourseDriveResult& result, const CourseOracle* oracle, double wall_s) {
  const Course& course = layout.course();
  const double length_km = layout.length_m() / 1000.0;
  JsonWriter json(stream);
  json.BeginObject()
      .Field("course", course.name)
      .Field("course_file", course_file)
      .Field("length_m", layout.length_m())
      .Field("mode", mode)
      .Field("sensor", CourseSensorName(sensor))
      .Field("accel_limit_mps2", result.accel_limit_mps2)
      .Field("status", result.status.ok ? std::string("ok") : result.status.reason)
      .Field("distance_m", result.distance_m)
      .Field("time_s", result.status.ok ? result.time_s : kNaN)
      .Field("mean_speed_mps", result.status.ok ? result.mean_speed_mps : kNaN);
  json.Key("exceedances")
      .BeginObject()
      .Field("count", result.exceedances.size())
      .Field("per_km", result.status.ok ? Ratio(static_cast<double>(result.exceedances.size()), length_km) : kNaN)
      .Field("total_duration_s", result.exceedance_time_s)
      .Key("list")
      .BeginArray();
  for (const Exceedance& e : result.exceedances) {
    json.BeginObject()
        .Field("start_s_m", e.start_s_m)
        .Field("end_s_m", e.end_s_m)
        .Field("duration_s", e.duration_s)
        .Field("worst_accel_mps2", e.worst_accel_mps2)
        .Field("worst_ratio", e.worst_ratio)
        .Field("stretch", e.stretch)
        .Field("stretch_name", course.stretches[e.stretch].name)
        .EndObject();
  }
  json.EndArray().EndObject();
  json.Field("worst_ratio", result.worst_ratio)
      .Field("fallback_time_s", result.fallback_time_s)
      .Field("fallback_share", result.status.ok ? Ratio(result.fallback_time_s, result.time_s) : kNaN)
      .Field("decisions", static_cast<long long>(result.decisions));
  json.Key("oracle");
  if (oracle == nullptr) {
    json.Null();
  } else {
    json.BeginObject()
        .Field("time_s", oracle->time_s)
        .Field("ratio", result.status.ok ? Ratio(result.time_s, oracle->time_s) : kNaN)
        .Field("runs", static_cast<long long>(oracle->runs))
        .Key("stretches")
        .BeginArray();
    for (std::size_t k = 0; k < oracle->stretches.size(); ++k) {
      const StretchOracle& s = oracle->stretches[k];
      json.BeginObject()
          .Field("name", course.stretches[k].name)
          .Field("s_begin_m", layout.spans()[k].s_begin_m)
          .Field("s_end_m", layout.spans()[k].s_end_m)
          .Field("speed_mps", s.speed_mps)
          .Field("breaking_speed_mps", s.breaking_speed_mps)
          .Field("at_top_speed", s.at_top_speed)
          .Field("impassable", s.impassable)
          .Field("reason", s.status.reason)
          .Field("binding_criterion", s.binding_criterion)
          .EndObject();
    }
    json.EndArray().EndObject();
  }
  json.Field("wall_s", wall_s).EndObject();
}

// "1.23" or "n/a" for a ratio that has no value.
std::string RatioText(double ratio) {
  if (!std::isfinite(ratio)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", ratio);
  return text;
}

void WriteText(const std::string& course_file, const CourseLayout& layout, const OperationMode& mode,
               const CourseDriveOptions& options, const CourseDriveResult& result, const CourseOracle* oracle,
               bool oracle_skipped, double wall_s) {
  const Course& course = layout.course();
  std::printf("course %s (%s): %.1f m, %zu stretches\n", course.name.c_str(), course_file.c_str(), layout.length_m(),
              course.stretches.size());
  std::printf("mode %s: peak limit %.3f m/s^2 (%.2f g), speed cap %.2f m/s; sensor %s\n", mode.name.c_str(),
              result.accel_limit_mps2, result.accel_limit_mps2 / kG_mps2, mode.speed_cap_mps,
              CourseSensorName(options.sensor));
  if (!result.status.ok) {
    std::printf("run failed: %s\n", result.status.reason.c_str());
  } else {
    std::printf("drove %.1f m in %.2f s, mean speed %.3f m/s, %ld decisions\n", result.distance_m, result.time_s,
                result.mean_speed_mps, result.decisions);
    std::printf("worst |a| / limit on the course: %.3f\n", result.worst_ratio);
    const double per_km = Ratio(static_cast<double>(result.exceedances.size()), layout.length_m() / 1000.0);
    std::printf("exceedances (above %.0f %% of the limit): %zu, %.2f per km, %.3f s in all",
                100.0 * (1.0 + options.exceedance_margin), result.exceedances.size(), per_km, result.exceedance_time_s);
    double worst_exceedance = 0.0;
    for (const Exceedance& e : result.exceedances) worst_exceedance = std::max(worst_exceedance, e.worst_ratio);
    if (!result.exceedances.empty()) std::printf(", worst %.3f x the limit", worst_exceedance);
    std::printf("\n");
    for (const Exceedance& e : result.exceedances) {
      std::printf("  %.1f-%.1f m, %s: %.3f s, worst %.3f m/s^2 (%.3f x the limit)\n", e.start_s_m, e.end_s_m,
                  StretchText(course, e.stretch).c_str(), e.duration_s, e.worst_accel_mps2, e.worst_ratio);
    }
    std::printf("at the fallback: %.2f s, %.1f %% of the time\n", result.fallback_time_s,
                100.0 * Ratio(result.fallback_time_s, result.time_s));
  }
  if (oracle_skipped) {
    std::printf("oracle: not computed (--no-oracle)\n");
  } else if (oracle == nullptr) {
    std::printf("oracle: not computed (the run failed)\n");
  } else {
    bool impassable = false;
    for (std::size_t k = 0; k < oracle->stretches.size(); ++k) {
      const StretchOracle& s = oracle->stretches[k];
      if (!s.impassable) continue;
      impassable = true;
      std::printf("oracle: %s impassable: %s\n", StretchText(course, k).c_str(), s.status.reason.c_str());
    }
    if (!impassable) {
      std::printf("oracle: %.2f s (%ld simulations), ours / oracle %s\n", oracle->time_s, oracle->runs,
                  RatioText(Ratio(result.time_s, oracle->time_s)).c_str());
    }
  }
  std::printf("wall time of the run: %.2f s\n", wall_s);
}

}  // namespace

int RunDriveCourse(const CommandLine& args) {
  args.RejectUnknown({"course", "mode", "sensor", "vehicle", "db", "modes", "json", "trace", "trace-period", "profile-out",
                      "no-oracle", "exceedance-margin"});
  const std::string course_file = args.String("course");
  const std::string mode_name = args.String("mode");
  const std::string sensor_name = args.String("sensor", "ideal");
  CourseDriveOptions options;
  options.exceedance_margin = args.Number("exceedance-margin", options.exceedance_margin);
  options.trace_period_s = args.Number("trace-period", options.trace_period_s);
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("--exceedance-margin or --trace-period: " + why);
  if (!ParseCourseSensor(sensor_name, &options.sensor)) {
    throw std::invalid_argument("--sensor: expected ideal|lidar, got '" + sensor_name + "'");
  }
  // A course the loader or the layout refuses is a usage error; the reason names the stretch.
  const CourseLoadResult loaded = LoadCourse(course_file);
  if (!loaded.status.ok) throw std::invalid_argument("--course: " + loaded.status.reason);
  const CourseLayoutResult built = CourseLayout::Build(loaded.course);
  if (!built.status.ok) throw std::invalid_argument("--course " + course_file + ": " + built.status.reason);
  const CourseLayout& layout = built.layout;

  ArbiterFiles files;
  files.vehicle_file = args.String("vehicle", DefaultConfigFile("vehicle_666.yaml"));
  files.database_file = args.String("db", DefaultConfigFile("accel_db_vehicle_666.yaml"));
  files.modes_file = args.String("modes", DefaultConfigFile("modes.yaml"));
  const ArbiterLoadResult arbiter_loaded = Arbiter::Load(files, ArbiterOptions{});
  if (!arbiter_loaded.status.ok || !arbiter_loaded.database.ok) {
    std::cerr << "tsa drive-course: "
              << (arbiter_loaded.status.ok ? arbiter_loaded.database.reason : arbiter_loaded.status.reason) << "\n";
    return 1;
  }
  const Arbiter& arbiter = *arbiter_loaded.arbiter;

  std::unique_ptr<AtomicTextFile> trace;
  if (args.Has("trace")) {
    trace = std::make_unique<AtomicTextFile>(args.String("trace"));
    if (!trace->ok()) {
      std::cerr << "tsa drive-course: --trace " << args.String("trace") << ": " << trace->error() << "\n";
      return 1;
    }
  }

  if (args.Has("profile-out")) {
    AtomicTextFile profile(args.String("profile-out"));
    if (profile.ok()) {
      std::fprintf(profile.stream(), "s,z_left,z_right\n");
      const double ds = layout.course().ds_m;
      for (long k = 0; k * ds <= layout.length_m() + 1e-9; ++k) {
        const TrackHeights z = layout.HeightsAt(std::min(k * ds, layout.length_m()));
        std::fprintf(profile.stream(), "%.4f,%.6f,%.6f\n", k * ds, z.left_m, z.right_m);
      }
    }
    if (!profile.ok() || !profile.Commit()) {
      std::cerr << "tsa drive-course: --profile-out " << args.String("profile-out") << ": " << profile.error() << "\n";
      return 1;
    }
  }

  // DriveCourse throws std::invalid_argument on an unknown mode or a sensor not yet available: a usage
  // error (tsa_main reports it, exit 2). The run itself is deterministic; its wall time is the only
  // figure that depends on the machine.
  const auto started = std::chrono::steady_clock::now();
  const CourseDriveResult result = DriveCourse(layout, arbiter, mode_name, options);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const OperationMode& mode = *FindMode(arbiter.modes(), mode_name);  // DriveCourse refused an unknown one

  // The oracle only for a completed run: a failed run has no time to compare with.
  const bool oracle_skipped = args.Has("no-oracle");
  std::unique_ptr<CourseOracle> oracle;
  if (!oracle_skipped && result.status.ok) {
    const VehicleModel model(arbiter.vehicle());
    const Simulator simulator(model, CourseSimulatorOptions());
    oracle = std::make_unique<CourseOracle>(ComputeCourseOracle(layout, simulator, mode));
  }

  if (args.Has("json")) {
    WriteJson(std::cout, course_file, layout, mode_name, options.sensor, result, oracle.get(), wall_s);
  } else {
    WriteText(course_file, layout, mode, options, result, oracle.get(), oracle_skipped, wall_s);
  }
  std::cout.flush();
  int exit_code = 0;
  if (!result.status.ok) {
    std::cerr << "tsa drive-course: " << result.status.reason << "\n";
    exit_code = 1;
  }
  if (trace) {
    WriteTrace(trace->stream(), layout, result, oracle.get());
    if (!trace->Commit()) {
      std::cerr << "tsa drive-course: --trace " << args.String("trace") << ": " << trace->error() << "\n";
      exit_code = 1;
    }
  }
  return exit_code;
}

}  // namespace cli
}  // namespace tsa
