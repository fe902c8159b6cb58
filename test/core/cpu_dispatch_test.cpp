// Run-time dispatch of the dynamics (cpu_dispatch.h): the copy this CPU runs gives bitwise the results of the
// baseline copy, which a core built without dispatch runs (dynamics_baseline_probe, built beside this test).
#include <gtest/gtest.h>

#include <cstdio>
#include <iostream>
#include <string>

#include "dispatch_runs.h"
#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"

namespace tsa {
namespace {

const std::string kVehicle = std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml";

TEST(CpuDispatchTest, NamesTheInstructionSet) {
  const std::string isa = DynamicsInstructionSet();
#if defined(TSA_BASELINE_PROBE)
  EXPECT_TRUE(isa == "x86-64-v3" || isa == "baseline") << isa;
#else
  EXPECT_TRUE(isa == "baseline" || isa.rfind("-march=", 0) == 0) << isa;
#endif
  std::cout << "dynamics instruction set: " << isa << "\n";
}

#if defined(TSA_BASELINE_PROBE)
std::string RunProbe() {
  std::FILE* pipe = ::popen(TSA_BASELINE_PROBE, "r");
  if (pipe == nullptr) return "";
  std::string out;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) out.append(buffer, n);
  const int status = ::pclose(pipe);
  return status == 0 ? out : "probe exited with status " + std::to_string(status) + ": " + out;
}

TEST(CpuDispatchTest, SameBitsAsTheBaselineCopy) {
  const std::string probe = RunProbe();
  const std::string expected_head = "instruction set baseline\n";
  ASSERT_EQ(probe.substr(0, expected_head.size()), expected_head) << probe;
  const std::string theirs = probe.substr(expected_head.size());
  const std::string ours = dispatch_runs::Summaries(kVehicle);
  EXPECT_EQ(ours, theirs) << "ours (" << DynamicsInstructionSet() << "):\n" << ours << "baseline:\n" << theirs;
  // Every run is a real one: on the rough, slow road too the vehicle gets through.
  EXPECT_EQ(ours.find("failed"), std::string::npos) << ours;
}
#endif

}  // namespace
}  // namespace tsa
