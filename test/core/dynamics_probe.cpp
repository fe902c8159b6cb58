// Prints dispatch_runs::Summaries for the reference vehicle from a core whose hot dynamics functions were
// compiled for one instruction set (the baseline, x86-64-v3 or x86-64-v4: cmake/core.cmake), after a first
// line naming it: cpu_dispatch_test compares the output with its own.
#include <iostream>
#include <string>

#include "dispatch_runs.h"
#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"

int main() {
  std::cout << "instruction set " << tsa::DynamicsInstructionSet() << "\n"
            << tsa::dispatch_runs::Summaries(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml");
  return 0;
}
