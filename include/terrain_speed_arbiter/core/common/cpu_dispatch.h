// Run-time choice of the instruction set for the dynamics' hot functions.
//
// In the default build (terrain_speed_arbiter_CORE_MARCH empty, x86-64, GCC or Clang) the build defines
// TSA_CPU_DISPATCH and each function marked TSA_HOT_PATH is compiled twice: for the architecture's baseline
// (runs on any x86-64 CPU) and for x86-64-v3 (AVX2, so the loops over the six wheels and twelve bodies take
// four lanes at a time). The loader picks one per process from the CPU it runs on (an ifunc resolver). The
// core is compiled with -ffp-contract=off, so the x86-64-v3 copy never fuses a multiplication and an addition
// and both copies give bitwise the same results (the database's exact-rebuild test checks it on any CPU that
// runs the x86-64-v3 copy). Elsewhere, or with an explicit -march, TSA_HOT_PATH is empty.
#pragma once

#if defined(TSA_CPU_DISPATCH)
#define TSA_HOT_PATH __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define TSA_HOT_PATH
#endif

/// For helpers of a TSA_HOT_PATH function: inlined into each copy, so they are compiled for its instruction
/// set (a call out of a copy would run the baseline code).
#if defined(__GNUC__)
#define TSA_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define TSA_ALWAYS_INLINE inline
#endif

namespace tsa {

/// The instruction set of the dynamics' hot functions in this process: "x86-64-v3" or "baseline" with
/// run-time dispatch, "-march=<value>" when the core was built for one (terrain_speed_arbiter_CORE_MARCH), else
/// "baseline".
const char* DynamicsInstructionSet();

}  // namespace tsa
