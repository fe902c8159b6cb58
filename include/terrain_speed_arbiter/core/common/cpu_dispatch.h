// Run-time choice of the instruction set for the dynamics' hot functions.
//
// In the default build (terrain_speed_arbiter_CORE_MARCH empty, x86-64, GCC; build option
// terrain_speed_arbiter_CORE_DISPATCH, on by default) the build defines TSA_CPU_DISPATCH and each function
// marked TSA_HOT_PATH is compiled three times: for the architecture's baseline (runs on any x86-64 CPU), for
// x86-64-v3 (AVX2: the loops over the six wheels and twelve bodies take four lanes at a time) and for
// x86-64-v4 (AVX-512: more registers, masked tails). The loader picks one per process from the CPU it runs on
// (an ifunc resolver). The core is then compiled with -ffp-contract=off, so no copy fuses a multiplication and
// an addition and all give bitwise the same results (test/core/cpu_dispatch_test.cpp checks every copy the
// CPU can run). TSA_FORCE_INSTRUCTION_SET (a target string) compiles the hot functions for that set only: the
// test's probes. Elsewhere, or with an explicit -march, TSA_HOT_PATH is empty.
#pragma once

#if defined(TSA_CPU_DISPATCH)
#define TSA_HOT_PATH __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#elif defined(TSA_FORCE_INSTRUCTION_SET)
#define TSA_HOT_PATH __attribute__((target("arch=" TSA_FORCE_INSTRUCTION_SET)))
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

/// The instruction set of the dynamics' hot functions in this process: "x86-64-v4", "x86-64-v3" or
/// "baseline" with run-time dispatch (or the forced one), "-march=<value>" when the core was built for one
/// (terrain_speed_arbiter_CORE_MARCH), else "baseline".
const char* DynamicsInstructionSet();

}  // namespace tsa
