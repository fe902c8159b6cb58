#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"

// Builds other than cmake/core.cmake's (the fuzz targets) may not say.
#ifndef TSA_CORE_MARCH
#define TSA_CORE_MARCH ""
#endif

namespace tsa {
namespace {

#if defined(TSA_CPU_DISPATCH)
// Versions chosen by the same resolver rules as the TSA_HOT_PATH copies, so the answer is theirs.
__attribute__((target("default"))) const char* SelectedCopy() { return "baseline"; }
__attribute__((target("arch=x86-64-v3"))) const char* SelectedCopy() { return "x86-64-v3"; }
__attribute__((target("arch=x86-64-v4"))) const char* SelectedCopy() { return "x86-64-v4"; }
#endif

}  // namespace

const char* DynamicsInstructionSet() {
#if defined(TSA_CPU_DISPATCH)
  return SelectedCopy();
#elif defined(TSA_FORCE_INSTRUCTION_SET)
  return TSA_FORCE_INSTRUCTION_SET;
#else
  // TSA_CORE_MARCH: the string literal of terrain_speed_arbiter_CORE_MARCH ("" when not set).
  return sizeof(TSA_CORE_MARCH) > 1 ? "-march=" TSA_CORE_MARCH : "baseline";
#endif
}

}  // namespace tsa
