# The ROS-free core library and its unit tests, shared by the catkin build (CMakeLists.txt) and the
# plain CMake build used for the sanitizer run (cmake/standalone/CMakeLists.txt).
#
# Expects: TSA_ROOT (the package root), TSA_BUILD_TESTS (ON/OFF), a function tsa_add_test_executable(NAME SOURCE) that creates a
# gtest executable registered as a test, and Eigen3 / yaml-cpp found. Sets TSA_MUJOCO_FOUND (MuJoCo, optional).
# Sources are taken from src/core/**.cpp and tests from test/core/*_test.cpp, one executable per file,
# so adding a header, its source and its test needs no edit here.

file(STRINGS ${TSA_ROOT}/package.xml TSA_VERSION_LINE REGEX "<version>")
string(REGEX REPLACE ".*<version>([^<]+)</version>.*" "\\1" TSA_VERSION "${TSA_VERSION_LINE}")

file(GLOB_RECURSE TSA_CORE_SOURCES CONFIGURE_DEPENDS ${TSA_ROOT}/src/core/*.cpp)

# terrain_speed_arbiter_CORE_MARCH (${PROJECT_NAME}_CORE_MARCH): the instruction set the core is compiled for (-march), e.g. native on the vehicle's own
# computer (AVX2/AVX-512 widen those loops: doc/performance.md, Build options). Empty: the compiler's default, which
# runs on any CPU of the architecture. Eigen's alignment is fixed at 16 bytes for every target that uses the
# core, so its structures have one layout whatever instruction set each side was compiled for (the node's
# other libraries, PCL among them, are built for 16).
set(${PROJECT_NAME}_CORE_MARCH "" CACHE STRING "-march of the core library (empty: the compiler's default)")
# terrain_speed_arbiter_CORE_DISPATCH (${PROJECT_NAME}_CORE_DISPATCH): without an explicit -march, on x86-64
# with GCC, the dynamics' hot functions are compiled for the baseline, x86-64-v3 (AVX2) and x86-64-v4
# (AVX-512), and the loader picks the widest copy the CPU runs
# (include/terrain_speed_arbiter/core/common/cpu_dispatch.h). The copies give bitwise the same results
# (test/core/cpu_dispatch_test.cpp); the library still runs on any x86-64 CPU.
option(${PROJECT_NAME}_CORE_DISPATCH "run-time choice of the dynamics' instruction set (x86-64, GCC, no -march)" ON)
set(TSA_CORE_DISPATCH OFF)
if(${PROJECT_NAME}_CORE_DISPATCH AND NOT ${PROJECT_NAME}_CORE_MARCH AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(TSA_CORE_DISPATCH ON)
endif()

# The core's compile settings, for the library and for the one-copy cores of cpu_dispatch_test's probes.
# -fno-math-errno and -fno-trapping-math: the core never reads errno nor enables floating-point traps; without
# them GCC may not evaluate sqrt or a select between two divisions for several lanes at once, and the
# dynamics' loops over the six wheels and twelve bodies stay scalar. Results are unchanged (IEEE arithmetic).
# -funroll-loops: those loops have fixed trip counts (6, 12, the contact window); 3-6 % faster (doc/performance.md).
# -fno-semantic-interposition: calls within the shared library inline as in a static one.
function(tsa_configure_core target)
  target_include_directories(${target} PUBLIC ${TSA_ROOT}/include)
  find_package(Threads REQUIRED)
  target_link_libraries(${target} PUBLIC Eigen3::Eigen yaml-cpp Threads::Threads)
  target_compile_definitions(${target} PUBLIC TSA_VERSION="${TSA_VERSION}" EIGEN_MAX_ALIGN_BYTES=16
                             TSA_CORE_MARCH="${${PROJECT_NAME}_CORE_MARCH}")
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE -Wall -Wextra -fno-math-errno -fno-trapping-math -funroll-loops
                         -fno-semantic-interposition)
  if(${PROJECT_NAME}_CORE_MARCH)
    target_compile_options(${target} PRIVATE -march=${${PROJECT_NAME}_CORE_MARCH})
  endif()
  # -ffp-contract=off with dispatch: a multiplication and an addition are never fused into one rounding, so
  # the x86-64-v3 and -v4 copies (which have FMA) give the baseline copy's results. An explicit -march fuses.
  if(TSA_CORE_DISPATCH)
    target_compile_options(${target} PRIVATE -ffp-contract=off)
  endif()
endfunction()

add_library(${PROJECT_NAME}_core ${TSA_CORE_SOURCES})
tsa_configure_core(${PROJECT_NAME}_core)
if(TSA_CORE_DISPATCH)
  target_compile_definitions(${PROJECT_NAME}_core PRIVATE TSA_CPU_DISPATCH=1)
endif()

# MuJoCo (Debian's libmujoco-dev), the independent engine of the dynamics cross-checks
# (test/core/*_mujoco_test.cpp) and of bench/dynamics_bench.cpp's comparison. Optional: without it (or with
# -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON) the cross-checks report themselves skipped and the including
# project leaves out what else needs it (TSA_MUJOCO_FOUND). scripts/install_deps.sh installs it.
find_package(mujoco CONFIG QUIET)
set(TSA_MUJOCO_FOUND ${mujoco_FOUND})

# Core tests: plain gtest, no roscore. A test whose name ends in _mujoco_test also links MuJoCo. Without
# MuJoCo each of its tests is built as a test that reports itself skipped (same names), so the results
# count them as skipped rather than leave them out.
if(NOT TSA_BUILD_TESTS)
  return()
endif()
file(GLOB TSA_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${TSA_ROOT}/test/core/*_test.cpp)
set(TSA_SKIPPED_MUJOCO_TESTS)
foreach(test_source ${TSA_CORE_TEST_SOURCES})
  get_filename_component(test_name ${test_source} NAME_WE)
  if(test_name MATCHES "_mujoco_test$" AND NOT TSA_MUJOCO_FOUND)
    set(reason "MuJoCo not found when configured: install libmujoco-dev (scripts/install_deps.sh) and reconfigure")
    file(STRINGS ${test_source} test_lines REGEX "^TEST(_F)?\\(")
    set(skipped_source "#include <gtest/gtest.h>\n// ${test_name}.cpp without MuJoCo: every test skipped.\n")
    foreach(line IN LISTS test_lines)
      string(REGEX REPLACE "^TEST(_F)?\\(([A-Za-z0-9_]+), *([A-Za-z0-9_]+)\\).*" "TEST(\\2, \\3) { GTEST_SKIP() << \"${reason}\"; }"
             line "${line}")
      string(APPEND skipped_source "${line}\n")
    endforeach()
    file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/skipped_tests/${test_name}.cpp CONTENT "${skipped_source}")
    tsa_add_test_executable(core_${test_name} ${CMAKE_CURRENT_BINARY_DIR}/skipped_tests/${test_name}.cpp)
    if(TEST core_${test_name})  # ctest (the standalone build): report it as skipped, not passed
      set_tests_properties(core_${test_name} PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
    endif()
    list(LENGTH test_lines test_count)
    list(APPEND TSA_SKIPPED_MUJOCO_TESTS "core_${test_name} (${test_count} tests)")
    continue()
  endif()
  tsa_add_test_executable(core_${test_name} ${test_source})
  target_link_libraries(core_${test_name} ${PROJECT_NAME}_core)
  target_compile_definitions(core_${test_name} PRIVATE TSA_SOURCE_DIR="${TSA_ROOT}")
  # The reference evaluations of the vehicle model (test/core/vehicle_model_reference.h), for the tests that
  # check its fast paths against them.
  if(test_name MATCHES "^vehicle_(model|mujoco)_test$")
    target_sources(core_${test_name} PRIVATE ${TSA_ROOT}/test/core/vehicle_model_reference.cpp)
  endif()
  if(test_name MATCHES "_mujoco_test$")
    target_link_libraries(core_${test_name} mujoco::mujoco)
  endif()
endforeach()
if(TSA_SKIPPED_MUJOCO_TESTS)
  string(REPLACE ";" ", " skipped "${TSA_SKIPPED_MUJOCO_TESTS}")
  message("${PROJECT_NAME}: MuJoCo (libmujoco-dev) not found: the MuJoCo cross-checks ${skipped} are built as skipped "
          "tests. Install it with scripts/install_deps.sh (or apt-get install libmujoco-dev) and reconfigure to run them.")
endif()

# With dispatch: the same sources built with the hot functions for one instruction set each (the baseline
# copy, the x86-64-v3 one, the x86-64-v4 one), in probes that print their results; cpu_dispatch_test
# compares them bit for bit with those of the copy the loader picked (running the probes this CPU can run).
# Built for that test only.
if(TSA_CORE_DISPATCH)
  # Test helpers, not among the package's installed files: catkin_lint skips this block.
  #catkin_lint: skip
  file(GLOB TSA_CORE_PROBE_SOURCES CONFIGURE_DEPENDS ${TSA_ROOT}/src/core/common/*.cpp
       ${TSA_ROOT}/src/core/dynamics/*.cpp ${TSA_ROOT}/src/core/terrain/*.cpp)
  foreach(isa baseline x86-64-v3 x86-64-v4)
    string(REPLACE "-" "_" isa_name ${isa})
    add_library(${PROJECT_NAME}_core_${isa_name} STATIC EXCLUDE_FROM_ALL ${TSA_CORE_PROBE_SOURCES})
    tsa_configure_core(${PROJECT_NAME}_core_${isa_name})
    if(NOT isa STREQUAL "baseline")
      target_compile_definitions(${PROJECT_NAME}_core_${isa_name} PRIVATE TSA_FORCE_INSTRUCTION_SET="${isa}")
    endif()
    set(probe ${PROJECT_NAME}_dynamics_probe_${isa_name})
    add_executable(${probe} EXCLUDE_FROM_ALL ${TSA_ROOT}/test/core/dynamics_probe.cpp)
    target_link_libraries(${probe} ${PROJECT_NAME}_core_${isa_name})
    target_compile_definitions(${probe} PRIVATE TSA_SOURCE_DIR="${TSA_ROOT}")
    add_dependencies(core_cpu_dispatch_test ${probe})
    string(TOUPPER ${isa_name} isa_upper)
    target_compile_definitions(core_cpu_dispatch_test PRIVATE TSA_PROBE_${isa_upper}="$<TARGET_FILE:${probe}>")
  endforeach()
endif()
