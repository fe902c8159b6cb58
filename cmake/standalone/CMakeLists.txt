# Plain CMake build of the core library and its unit tests, without catkin or ROS.
# Used by `make test-asan` (AddressSanitizer + UndefinedBehaviorSanitizer); tests run with ctest.
cmake_minimum_required(VERSION 3.16)
project(terrain_speed_arbiter LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
get_filename_component(TSA_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

option(TSA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(TSA_SANITIZE)
  # float-cast-overflow is not part of GCC's `undefined` group: a float-to-int conversion of NaN or of a value
  # beyond the integer type (a window index from a non-finite position, say) is undefined behaviour too.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(GTest REQUIRED)
enable_testing()

function(tsa_add_test_executable name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} GTest::gtest_main GTest::gtest)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

set(TSA_BUILD_TESTS ON)
include(${TSA_ROOT}/cmake/core.cmake)
