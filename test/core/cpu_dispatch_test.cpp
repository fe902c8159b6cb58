// Run-time dispatch of the dynamics (cpu_dispatch.h): every copy of the hot functions that this CPU can run
// gives bitwise the results of the baseline copy. Each copy is built alone into a probe (cmake/core.cmake,
// dynamics_probe.cpp); this process runs the copy the loader picked.
#include <gtest/gtest.h>

#include <cstdio>
#include <iostream>
#include <string>

#include "dispatch_runs.h"
#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"

namespace tsa {
namespace {

const std::string kVehicle = std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml";

#if defined(TSA_PROBE_BASELINE)
// The copy the loader must pick: the widest this CPU runs.
std::string ExpectedCopy() {
  if (__builtin_cpu_supports("x86-64-v4")) return "x86-64-v4";
  if (__builtin_cpu_supports("x86-64-v3")) return "x86-64-v3";
  return "baseline";
}

// Output of a probe, or why there is none.
std::string RunProbe(const char* path) {
  std::FILE* pipe = ::popen(path, "r");
  if (pipe == nullptr) return std::string("cannot run ") + path;
  std::string out;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) out.append(buffer, n);
  const int status = ::pclose(pipe);
  return status == 0 ? out : std::string(path) + " exited with status " + std::to_string(status) + ": " + out;
}

TEST(CpuDispatchTest, PicksTheWidestCopyTheCpuRuns) {
  EXPECT_EQ(std::string(DynamicsInstructionSet()), ExpectedCopy());
  std::cout << "dynamics instruction set: " << DynamicsInstructionSet() << "\n";
}

TEST(CpuDispatchTest, EveryCopyGivesTheSameBits) {
  const std::string ours = dispatch_runs::Summaries(kVehicle);
  // Every run is a real one: on the rough, slow road too the vehicle gets through.
  EXPECT_EQ(ours.find("failed"), std::string::npos) << ours;
  const struct {
    const char* isa;
    const char* probe;
    bool runs_here;
  } copies[] = {{"baseline", TSA_PROBE_BASELINE, true},
                {"x86-64-v3", TSA_PROBE_X86_64_V3, __builtin_cpu_supports("x86-64-v3") != 0},
                {"x86-64-v4", TSA_PROBE_X86_64_V4, __builtin_cpu_supports("x86-64-v4") != 0}};
  for (const auto& copy : copies) {
    if (!copy.runs_here) {
      std::cout << copy.isa << ": this CPU cannot run it, not compared\n";
      continue;
    }
    const std::string probe = RunProbe(copy.probe);
    const std::string head = std::string("instruction set ") + copy.isa + "\n";
    ASSERT_EQ(probe.substr(0, head.size()), head) << probe;
    EXPECT_EQ(probe.substr(head.size()), ours) << copy.isa << " copy:\n"
                                               << probe << "this process (" << DynamicsInstructionSet() << "):\n"
                                               << ours;
  }
}
#else
TEST(CpuDispatchTest, NamesTheInstructionSet) {
  // Without dispatch (an explicit -march, another compiler or architecture) the build says what it is.
  const std::string isa = DynamicsInstructionSet();
  EXPECT_TRUE(isa == "baseline" || isa.rfind("-march=", 0) == 0) << isa;
  std::cout << "dynamics instruction set: " << isa << "\n";
}
#endif

}  // namespace
}  // namespace tsa
