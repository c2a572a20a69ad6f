cmake_minimum_required(VERSION 3.25)
project(nbv VERSION 0.1.0 DESCRIPTION "Next-best-view active object recognition testbed"
        LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(NBV_WERROR "Treat compiler warnings in project targets as errors" OFF)
# ON since 2026-12-21 (it was the sanitizer tree's alone): a test's Release compile parses
# GoogleTest, Eigen and OpenCV core once per tree instead of once per test.
option(NBV_PCH "Tests reuse one precompiled header (GoogleTest, Eigen, OpenCV core)" ON)
# Unity builds (CMake's UNITY_BUILD, batches of 8 sources): a library's sources share one
# parse of Eigen, OpenCV and the standard headers. Measured 2026-12-21 on 2 cores: the core
# libraries' compile 235 -> 81 CPU-s; every build tree CI makes (Release, fuzz, sanitizer)
# pays it. OFF for quick one-file rebuilds while editing (a change recompiles its batch).
# A source that cannot share a unit (a pimpl with anonymous-namespace fields trips gcc's
# -Wsubobject-linkage there) sets SKIP_UNITY_BUILD_INCLUSION, with its reason.
option(NBV_UNITY_BUILD "Compile each target's sources in batches of 8 (CMake UNITY_BUILD)" ON)
set(CMAKE_UNITY_BUILD ${NBV_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
option(NBV_BUILD_BENCHMARKS "Build the Google Benchmarks under tests/bench (make bench)" ON)
# The libFuzzer targets of tests/fuzz/ (`make fuzz`): a clang build tree of its own with
# every library under -fsanitize=fuzzer-no-link,address,undefined and no other tests.
option(NBV_FUZZ "Build only the libFuzzer targets (tests/fuzz/README.md); needs clang" OFF)
if(NBV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "NBV_FUZZ=ON needs clang (-DCMAKE_CXX_COMPILER=clang++), not "
                        "${CMAKE_CXX_COMPILER_ID}")
  endif()
  # -O1 and line tables only: the usual fuzzing build, and quick to compile (CI builds it).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      -O1 -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(NbvTargets)
include(NbvSanitizers)

# Third-party dependencies, all from Debian 12 packages (.ci/debian-packages.txt).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d flann)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet>=3.0)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(DC1394 REQUIRED IMPORTED_TARGET libdc1394-2)
find_package(assimp 5.2 REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# The run viewer's charting library: plotly.js as Debian's python3-plotly ships it.
find_file(NBV_PLOTLY_JS plotly.js PATHS /usr/share/python3-plotly NO_DEFAULT_PATH
          DOC "plotly.js embedded in the pages of `nbv view` (Debian package python3-plotly)")
if(NOT NBV_PLOTLY_JS)
  message(FATAL_ERROR "plotly.js not found in /usr/share/python3-plotly: install the Debian "
                      "package python3-plotly (make deps), or set -DNBV_PLOTLY_JS=<path>")
endif()

# Where the repository's assets live, compiled into the binaries as the default search root.
set(NBV_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(hw)
add_subdirectory(experiments)

if(NBV_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
include(CTest)
if(BUILD_TESTING)
  find_package(GTest 1.12 REQUIRED)
  find_package(benchmark 1.7 REQUIRED)
  add_subdirectory(tests)
endif()
