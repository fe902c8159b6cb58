// The `tsa` subcommands. Each is declared here and listed in kCommands
// (tsa_main.cpp). A subcommand returns the process exit code: 0 ok, 1 failed result, 2 usage error.
#pragma once

#include <string>

#include "cli.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

namespace tsa {
namespace cli {

/// The vehicle file given on the command line; an unreadable or invalid one is a usage error
/// (std::invalid_argument with the loader's reason).
VehicleParams VehicleFromFile(const std::string& path);

/// One subcommand: its name, a one-line summary, its --help text and its entry point.
struct Command {
  const char* name;
  const char* summary;
  const char* usage;
  int (*run)(const CommandLine& args);
  const char* flags;  ///< space-separated names of the options that take no value (besides --help)
};

/// `tsa profile`: left/right wheel-track profiles of a path over a map file (profile_commands.cpp).
int RunProfile(const CommandLine& args);
// database_commands.cpp
int RunBuildDb(const CommandLine& args);
int RunDbQuery(const CommandLine& args);
int RunDbMerge(const CommandLine& args);
/// `tsa eom --vehicle FILE --state STATE.json`: M(q) and h(q, u) as JSON.
int RunEomCommand(const CommandLine& args);
/// `tsa rest --vehicle FILE [--json]`: the static equilibrium on flat ground; exit 1 when there is none.
int RunRestCommand(const CommandLine& args);
/// `tsa simulate --vehicle FILE --profile FILE.csv --speed V [--dt S] [--tolerance T] [--trace OUT.csv] [--json]`.
int RunSimulateCommand(const CommandLine& args);
/// `tsa roughness --profile FILE.csv [--json]`: S(Omega0), class, ISO 8608 Gd(n0), steps, slopes.
int RunRoughness(const CommandLine& args);
/// `tsa generate-road (--s0 X | --class F [--sub-level N] | --iso8608-gd X) --length L --ds S --seed N --out FILE`.
int RunGenerateRoad(const CommandLine& args);
/// `tsa generate-bump --shape cosine|halfround|step|ramp --height H --length L [--tracks ...] --out FILE`.
int RunGenerateBump(const CommandLine& args);

// decision_commands.cpp
int RunDecide(const CommandLine& args);
int RunPaperTables(const CommandLine& args);
int RunModeSpeeds(const CommandLine& args);

/// `tsa drive-course --course FILE --mode NAME [--sensor ideal|lidar] [--json] [--trace OUT.csv] [--no-oracle]`:
/// the closed loop over a course, with the course oracle's time beside it (course_commands.cpp).
int RunDriveCourse(const CommandLine& args);

}  // namespace cli
}  // namespace tsa
