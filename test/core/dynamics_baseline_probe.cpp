// Prints dispatch_runs::Summaries for the reference vehicle, from a core built without run-time dispatch
// (the baseline copy of the dynamics' hot functions): cpu_dispatch_test compares it with its own.
#include <iostream>
#include <string>

#include "dispatch_runs.h"
#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"

int main() {
  std::cout << "instruction set " << tsa::DynamicsInstructionSet() << "\n"
            << tsa::dispatch_runs::Summaries(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml");
  return 0;
}
