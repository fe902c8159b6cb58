// `tsa`: the package's command-line tool (rosrun terrain_speed_arbiter tsa <command> ...).
#include <exception>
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
    {"version", "print the package version", "tsa version",
     [](const CommandLine& args) {
       args.RejectUnknown({});
       std::cout << TSA_VERSION << "\n";
       return 0;
     },
     ""},
    {"roughness", "road roughness of a profile CSV: S(Omega0), class, ISO 8608 Gd(n0), steps, slopes",
     "tsa roughness --profile FILE.csv [--json] [--segment-length M] [--max-frequency CPM] [--wheel-diameter M] "
     "[--track-width M]",
     RunRoughness, "json"},
    {"generate-road", "random left/right road pair from a PSD, written as s,z_left,z_right",
     "tsa generate-road (--s0 X | --class A..H [--sub-level 1..6] | --iso8608-gd X) --length L --ds S --seed N "
     "--out FILE.csv [--coherence ammon|isotropic|independent|identical] [--track-width M] [--min-frequency CPM]",
     RunGenerateRoad, ""},
    {"generate-bump", "single-obstacle road (flat run-in, obstacle, run-out), written as s,z_left,z_right",
     "tsa generate-bump --shape cosine|halfround|step|ramp --height H --length L [--tracks both|left|right] "
     "--out FILE.csv [--ds S] [--run-in M] [--run-out M]",
     RunGenerateBump, ""},
};

void PrintOverview(std::ostream& out) {
  out << "usage: tsa <command> [options]   (tsa <command> --help for its options)\n\ncommands:\n";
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
