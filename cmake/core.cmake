# The ROS-free core library and its unit tests, shared by the catkin build (CMakeLists.txt) and the
# plain CMake build used for the sanitizer run (cmake/standalone/CMakeLists.txt).
#
# Expects: TSA_ROOT (the package root), TSA_BUILD_TESTS (ON/OFF), a function tsa_add_test_executable(NAME SOURCE) that creates a
# gtest executable registered as a test, and Eigen3 / yaml-cpp found.
# Sources are taken from src/core/**.cpp and tests from test/core/*_test.cpp, one executable per file,
# so adding a header, its source and its test needs no edit here.

file(STRINGS ${TSA_ROOT}/package.xml TSA_VERSION_LINE REGEX "<version>")
string(REGEX REPLACE ".*<version>([^<]+)</version>.*" "\\1" TSA_VERSION "${TSA_VERSION_LINE}")

file(GLOB_RECURSE TSA_CORE_SOURCES CONFIGURE_DEPENDS ${TSA_ROOT}/src/core/*.cpp)
add_library(${PROJECT_NAME}_core ${TSA_CORE_SOURCES})
target_include_directories(${PROJECT_NAME}_core PUBLIC ${TSA_ROOT}/include)
target_link_libraries(${PROJECT_NAME}_core PUBLIC Eigen3::Eigen yaml-cpp)
target_compile_definitions(${PROJECT_NAME}_core PUBLIC TSA_VERSION="${TSA_VERSION}")
set_target_properties(${PROJECT_NAME}_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# -fno-math-errno and -fno-trapping-math: the core never reads errno nor enables floating-point traps; without
# them GCC may not evaluate sqrt or a select between two divisions for several lanes at once, and the
# dynamics' loops over the six wheels and twelve bodies stay scalar. Results are unchanged (IEEE arithmetic).
# -funroll-loops: those loops have fixed trip counts (6, 12, the contact window); 3-6 % faster (README).
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra -fno-math-errno -fno-trapping-math -funroll-loops -fno-semantic-interposition)
# terrain_speed_arbiter_CORE_MARCH (${PROJECT_NAME}_CORE_MARCH): the instruction set the core is compiled for (-march), e.g. native on the vehicle's own
# computer (AVX2/AVX-512 widen those loops: README, Vehicle dynamics). Empty: the compiler's default, which
# runs on any CPU of the architecture. Eigen's alignment is fixed at 16 bytes for every target that uses the
# core, so its structures have one layout whatever instruction set each side was compiled for (the node's
# other libraries, PCL among them, are built for 16).
set(${PROJECT_NAME}_CORE_MARCH "" CACHE STRING "-march of the core library (empty: the compiler's default)")
if(${PROJECT_NAME}_CORE_MARCH)
  target_compile_options(${PROJECT_NAME}_core PRIVATE -march=${${PROJECT_NAME}_CORE_MARCH})
endif()
target_compile_definitions(${PROJECT_NAME}_core PUBLIC EIGEN_MAX_ALIGN_BYTES=16 TSA_CORE_MARCH="${${PROJECT_NAME}_CORE_MARCH}")

# Core tests: plain gtest, no roscore. A test whose name ends in _mujoco_test also links MuJoCo
# (the independent engine of the dynamics cross-check).
if(NOT TSA_BUILD_TESTS)
  return()
endif()
file(GLOB TSA_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${TSA_ROOT}/test/core/*_test.cpp)
find_library(TSA_MUJOCO_LIBRARY NAMES mujoco)
foreach(test_source ${TSA_CORE_TEST_SOURCES})
  get_filename_component(test_name ${test_source} NAME_WE)
  tsa_add_test_executable(core_${test_name} ${test_source})
  target_link_libraries(core_${test_name} ${PROJECT_NAME}_core)
  target_compile_definitions(core_${test_name} PRIVATE TSA_SOURCE_DIR="${TSA_ROOT}")
  if(test_name MATCHES "_mujoco_test$")
    if(NOT TSA_MUJOCO_LIBRARY)
      message(FATAL_ERROR "${test_name} needs MuJoCo (Debian package libmujoco-dev)")
    endif()
    target_link_libraries(core_${test_name} ${TSA_MUJOCO_LIBRARY})
  endif()
endforeach()
