// `tsa`: the package's command-line tool (rosrun terrain_speed_arbiter tsa <command> ...).
#include <exception>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"

namespace tsa {
namespace cli {
namespace {

// Every subcommand, in the order `tsa --help` lists them.
const Command kCommands[] = {
    {"version", "print the package version and where the package's config files are read from",
     "tsa version   (first line: the version; second: \"config: DIR\", the directory of the default vehicle,\n"
     "              database and modes)",
     [](const CommandLine& args) {
       args.RejectUnknown({});
       std::cout << TSA_VERSION << "\n"
                 << "config: " << std::filesystem::path(DefaultConfigFile("modes.yaml")).parent_path().string() << "\n";
       return 0;
     },
     ""},
    {"profile", "left/right wheel-track height profiles of a path over a map file",
     "tsa profile --map FILE (.pcd | .bt | .ot) --path FILE.csv --out FILE.csv [--track-width 1.6]\n"
     "       [--resolution 0.1] [--ds S] [--preview 30] [--max-gap 0.5] [--statistic mean|max|min]\n"
     "       [--z-min Z] [--z-max Z] [--fill-holes N]\n\n"
     "  --map         point cloud (.pcd) or OctoMap (.bt binary, .ot full), heights in its frame\n"
     "  --path        CSV with header x,y: the path in the map's frame [m], any spacing\n"
     "  --out         output CSV s,z_left,z_right [m], s from 0 at the path start, nan = unknown\n"
     "  --track-width distance between the wheel tracks [m] (1.6, the reference vehicle)\n"
     "  --resolution  grid cell [m] (0.1); for an octree at least its voxel, 0 = the voxel size\n"
     "  --ds          sample spacing [m] (default max(resolution / 2, 0.02))\n"
     "  --preview     length of path sampled [m] (30)\n"
     "  --max-gap     unknown stretches up to this length are filled linearly [m] (0.5)\n"
     "  --statistic   cell height from its points or voxel columns: mean (default), max or min\n"
     "  --z-min/--z-max  octree only: voxels whose centre lies outside [z-min, z-max] are ignored [m]\n"
     "  --fill-holes  unknown runs of up to N cells along a row or column of the grid, between known\n"
     "                cells, are filled linearly (2; 0 = off, at most 32)\n\n"
     "Prints a JSON summary (grid with its filled cells and stated variance, samples, valid fraction,\n"
     "samples that used filled cells, unknown stretches); exit 1 when the map,\n"
     "the path or the extraction fails, with the reason on stderr.",
     RunProfile, ""},
    {"build-db", "build the acceleration database by simulating random roads over roughness and speed",
     "tsa build-db --vehicle FILE (--out FILE | --plan) [--jobs N] [--shard i/N] [--classes ABCDEFGH | --levels S0,S0,...]\n"
     "       [--speeds 1,2,...,9] [--roads 10] [--length 100] [--ds 0.05] [--seed 20090101] [--dt 0.001]\n"
     "       [--coherence ammon|isotropic] [--fade 5]\n\n"
     "  --classes   paper classes whose six detail levels form the grid (default all, A..H)\n"
     "  --levels    explicit S(Omega0) levels [1e-6 m^3] instead of --classes\n"
     "  --speeds    speeds [m/s] (default 1..9 in 1 m/s steps)\n"
     "  --roads     random road pairs per level, the same at every speed (default 10)\n"
     "  --length    road length after the simulator's run-in [m] (default 100)\n"
     "  --seed      base seed; every road's seed derives from it, the level and the road index\n"
     "  --fade      both tracks start level: their first heights fade out over this length [m]\n"
     "  --jobs      worker threads (default: all cores); the result does not depend on it\n"
     "  --shard     build slice i of N (levels l with l % N == i, so N <= the number of levels); join the slices\n"
     "              with tsa db-merge. The file is written whole or not at all (a killed build leaves none)\n"
     "  --plan      print what the build would do as JSON (levels, cells, runs, max_shards, simulated_s, and for\n"
     "              --shard the slice's shard_levels and shard_simulated_s) and build nothing\n\n"
     "Prints the failed runs, the vehicle time simulated and the CPU it took (ms per simulated second). The\n"
     "file's build date is now, or SOURCE_DATE_EPOCH when set (then two builds of one recipe are identical).",
     RunBuildDb, "plan"},
    {"decide", "maximum safe speed of one operation mode over a profile (database, or simulation with --verify)",
     "tsa decide --profile FILE.csv --mode NAME [--vehicle FILE] [--db FILE] [--modes FILE] [--verify] [--budget S]\n"
     "       [--threads N] [--confidence P] [--fuzzy] [--allow-other-vehicle] [--json]\n"
     "  --vehicle, --db, --modes  default: the package's config/vehicle_666.yaml, accel_db_vehicle_666.yaml, modes.yaml\n"
     "  --confidence probability with which the limit keeps the mode's limits on random road, in (0.5, 0.999)\n"
     "              (default 0.9); the speed at the point estimate is printed beside it\n"
     "  --budget    time for the simulations of the decision [s] (default 0.06), counted on a modelled clock at 2 ms per\n"
     "              simulated second: the same answer on a busy machine as on an idle one\n"
     "  --threads   simulation threads besides the main one (default 1); the modelled clock counts the runs on\n"
     "              threads + 1 lanes, so the answer depends on it and not on the machine",
     RunDecide, "verify json fuzzy allow-other-vehicle"},
    {"mode-speeds", "each mode's database speed at every roughness level, at the confidence and at the point estimate (JSON)",
     "tsa mode-speeds [--vehicle FILE] [--db FILE] [--modes FILE] [--confidence P] [--dof NU] [--allow-other-vehicle]\n"
     "  --dof  degrees of freedom of the roughness estimate the confidence bounds (default 55: a 10 m window of the\n"
     "         default estimate); 0 m/s where the database has no answer",
     RunModeSpeeds, "allow-other-vehicle"},
    {"drive-course", "drive a course in closed loop with one mode: time, exceedances, fallback, against the oracle",
     "tsa drive-course --course FILE --mode NAME [--sensor ideal|lidar] [--vehicle FILE] [--db FILE]\n"
     "       [--modes FILE] [--json] [--trace OUT.csv [--trace-period S]] [--profile-out OUT.csv] [--no-oracle]\n\n"
     "  --course    course file (format terrain_speed_arbiter/course, doc/course.md); a refused one is exit 2\n"
     "  --mode      operation mode of --modes that drives it\n"
     "  --sensor    what the arbiter's preview is made from: ideal (the course's height field, default) or lidar\n"
     "  --vehicle   vehicle file (default the package's config/vehicle_666.yaml)\n"
     "  --db        acceleration database (default the package's config/accel_db_vehicle_666.yaml)\n"
     "  --modes     operation modes (default the package's config/modes.yaml)\n"
     "  --json      one JSON object on stdout instead of the text summary (non-finite numbers as null)\n"
     "  --trace     CSV of the run every --trace-period (default 0.1 s): time_s,s_m (front wheels),speed_mps,\n"
     "              command_mps,limit_mps,peak_accel_mps2 (since the previous row),accel_limit_mps2,fallback,stretch,\n"
     "              oracle_mps,z_left_m,z_right_m,accel_mps2 (the ride point's, at the row),com_s_m (the centre of\n"
     "              mass's arc length) (written whole or not at all)\n"
     "  --profile-out  CSV s,z_left,z_right of the course's wheel tracks every ds_m of the course file\n"
     "  --no-oracle skip the course oracle (the highest constant speed per stretch that keeps the mode's limits)\n"
     "  --exceedance-margin M  count |a| above (1 + M) x the mode's peak limit (default 0.1; > -1, negative for near misses)\n\n"
     "Prints the distance, time, mean speed, the exceedances of the mode's peak limit by more than 10 % (where,\n"
     "which stretch, how long, how far), the time at the fallback, the decisions, the oracle's time and ours over\n"
     "it, and the run's wall time. The run is deterministic. Exit 1 when the run fails (the reason on stderr) or\n"
     "the trace cannot be written.",
     RunDriveCourse, "json no-oracle"},
    {"paper-tables", "the paper's Tables 2 and 4 on the reference vehicle, beside the paper's values",
     "tsa paper-tables [--vehicle FILE] [--modes FILE] [--length 60] [--seed 2009]", RunPaperTables, ""},
    {"db-query", "look up a_max in an acceleration database (and the highest speed within a limit)",
     "tsa db-query --db FILE --s0 X [--speed V] [--limit L] [--criterion KEY] [--stat mean|mean+ksigma|p90|max|quantile]\n"
     "       [--k-sigma K] [--quantile Q]\n"
     "  --criterion a_max_mps2 (default), a_rms_mps2, a_wk_rms_mps2, vdv_mps175, absorbed_power_w or crest_factor;\n"
     "              --limit is in its unit",
     RunDbQuery, ""},
    {"db-merge", "join the shards of a sharded database build into one file",
     "tsa db-merge --out FILE SHARD.yaml...\n\n"
     "The result equals the build done in one piece. Refused, with the reason and exit 1: a file that is not a\n"
     "slice, slices of another recipe (vehicle, levels, speeds, roads, seed, generator, simulator, tool), a slice\n"
     "given twice, and missing slices (named with their levels: build them with --shard i/N and merge again).",
     RunDbMerge, ""},
    {"eom", "mass matrix M(q) and bias h(q, u) of the 18-DOF vehicle as JSON",
     "tsa eom --vehicle FILE.yaml --state STATE.json   (STATE.json: {\"q\": [18], \"u\": [18]}; h = velocity "
     "terms and gravity, M du/dt + h = Q_applied)",
     RunEomCommand, ""},
    {"rest", "static equilibrium of the vehicle on flat ground: CoM height, attitude, arms, springs, tyre loads",
     "tsa rest --vehicle FILE.yaml [--json]\n\n"
     "Exit 1 with the reason when the vehicle file is invalid or has no stable equilibrium with every wheel on\n"
     "the ground. JSON keys: com_height_m, pitch_deg, roll_deg, arm_angles_deg (6), spring_forces_n (6, positive\n"
     "in compression), tyre_loads_n (6), residual_n (largest force or moment residual), wheels in the order\n"
     "front_left, middle_left, rear_left, front_right, middle_right, rear_right.",
     RunRestCommand, "json"},
    {"simulate", "drive the vehicle over a profile pair at a speed; a_max, a_rms, timing",
     "tsa simulate --vehicle FILE.yaml --profile FILE.csv --speed V [--dt S (default 0.001)] [--tolerance T (default\n"
     "       0.001, the Newton iterations' relative tolerance)] [--trace OUT.csv] [--json]",
     RunSimulateCommand, "json"},
    {"roughness", "road roughness of a profile CSV: S(Omega0), class, ISO 8608 Gd(n0), steps, slopes",
     "tsa roughness --profile FILE.csv [--json] [--segment-length M] [--max-frequency CPM] [--wheel-diameter M] "
     "[--track-width M]",
     RunRoughness, "json"},
    {"generate-road", "random left/right road pair from a PSD, written as s,z_left,z_right",
     "tsa generate-road (--s0 X | --class A..H [--sub-level 1..6] | --iso8608-gd X) --length L --ds S --seed N "
     "--out FILE.csv [--coherence ammon|isotropic|independent|identical] [--track-width M] [--min-frequency CPM]\n"
     "       [--max-frequency CPM]\n\n"
     "  --min-frequency  no content below this spatial frequency [cycle/m] (0.01: wavelengths up to 100 m)\n"
     "  --max-frequency  no content above it [cycle/m]; 0 (default) = up to the Nyquist frequency 1 / (2 ds)",
     RunGenerateRoad, ""},
    {"generate-bump", "single-obstacle road (flat run-in, obstacle, run-out), written as s,z_left,z_right",
     "tsa generate-bump --shape cosine|halfround|step|ramp --height H --length L [--tracks both|left|right] "
     "--out FILE.csv [--ds S] [--run-in M] [--run-out M]",
     RunGenerateBump, ""},
};

void PrintOverview(std::ostream& out) {
  out << "usage: tsa <command> [options]   (tsa <command> --help for its options)\n"
         "The package's config files (the default vehicle, database and modes) are read from $TSA_CONFIG_DIR when\n"
         "set, else from the install space's share/terrain_speed_arbiter/config, else from the source tree.\n\ncommands:\n";
  for (const Command& command : kCommands) {
    out << "  " << command.name << std::string(16 - std::string(command.name).size(), ' ') << command.summary
        << "\n";
  }
}

std::set<std::string> SplitFlags(const char* flags) {
  std::set<std::string> names;
  std::istringstream in(flags);
  std::string name;
  while (in >> name) names.insert(name);
  names.insert("help");
  return names;
}

}  // namespace
}  // namespace cli
}  // namespace tsa

int main(int argc, char** argv) {
  using tsa::cli::kCommands;
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" ||
      std::string(argv[1]) == "help") {
    tsa::cli::PrintOverview(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  for (const tsa::cli::Command& command : kCommands) {
    if (name != command.name) continue;
    const std::vector<std::string> words(argv + 2, argv + argc);
    try {
      const tsa::cli::CommandLine args(name, words, tsa::cli::SplitFlags(command.flags));
      if (args.Has("help")) {
        std::cout << "usage: " << command.usage << "\n\n" << command.summary << "\n";
        return 0;
      }
      return command.run(args);
    } catch (const std::invalid_argument& error) {
      std::cerr << "tsa " << name << ": " << error.what() << "\n(usage: " << command.usage << ")\n";
      return 2;
    } catch (const std::exception& error) {
      std::cerr << "tsa " << name << ": error: " << error.what() << "\n";
      return 1;
    }
  }
  std::cerr << "tsa: unknown command '" << name << "'\n";
  tsa::cli::PrintOverview(std::cerr);
  return 2;
}
