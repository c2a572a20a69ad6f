# Helpers shared by every project target.

# nbv_target_warnings(<target>): the project's warning set; errors when NBV_WERROR is ON (CI).
function(nbv_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                         $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
                         -Wno-unused-parameter)
  if(NBV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# nbv_add_test(NAME <name> SOURCES <files...> LIBS <targets...> LABELS <labels...>
#              [TIMEOUT <seconds>] [WORKING_DIRECTORY <dir>])
# One GoogleTest executable registered with ctest under the given labels
# (unit, render, integration, hw, browser). Tests find the repository through NBV_SOURCE_DIR.
function(nbv_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT;WORKING_DIRECTORY" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_NAME OR NOT T_SOURCES OR NOT T_LABELS)
    message(FATAL_ERROR "nbv_add_test needs NAME, SOURCES and LABELS")
  endif()
  foreach(label IN LISTS T_LABELS)
    if(NOT label MATCHES "^(unit|render|integration|hw|browser)$")
      message(FATAL_ERROR "nbv_add_test(${T_NAME}): label '${label}' is not one of unit, render, integration, hw, browser")
    endif()
  endforeach()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(NBV_SANITIZE)  # instrumented code runs a few times slower; the limit is not a measurement
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * 3")
  endif()
  if(NOT T_WORKING_DIRECTORY)
    set(T_WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gmock GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE
    NBV_SOURCE_DIR="${NBV_SOURCE_DIR}"
    NBV_BINARY_DIR="${CMAKE_BINARY_DIR}"
    NBV_EXE="$<TARGET_FILE:nbv>")
  nbv_target_warnings(${T_NAME})
  nbv_test_precompiled_headers(${T_NAME})
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} WORKING_DIRECTORY ${T_WORKING_DIRECTORY})
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT})
  if(NBV_SANITIZE AND "hw" IN_LIST T_LABELS)
    # The ER-1 tests time replies in milliseconds (a 30 ms adaptive timeout); next to an
    # instrumented compute-bound test on 2 cores they missed (er1_driver_test, er1_base_test
    # at load 8-11, 2026-12-20); one at a time they passed.
    set_tests_properties(${T_NAME} PROPERTIES RUN_SERIAL TRUE)
  endif()
endfunction()

# nbv_test_precompiled_headers(<target>): with NBV_PCH ON, the test reuses one precompiled
# header of GoogleTest/GoogleMock, Eigen and OpenCV core (the headers nearly every test parses;
# ~6 s of a sanitized test's ~26 s compile). The PCH target has the tests' warning flags, so
# gcc accepts it for every test (-Winvalid-pch makes a mismatch an error, not a silent miss).
function(nbv_test_precompiled_headers target)
  if(NOT NBV_PCH)
    return()
  endif()
  if(NOT TARGET nbv_test_pch)
    file(WRITE ${CMAKE_BINARY_DIR}/nbv_test_pch.cc "// The translation unit of the tests' PCH.\n")
    add_library(nbv_test_pch OBJECT ${CMAKE_BINARY_DIR}/nbv_test_pch.cc)
    target_link_libraries(nbv_test_pch PRIVATE GTest::gmock GTest::gtest Eigen3::Eigen opencv_core)
    target_precompile_headers(nbv_test_pch PRIVATE <gmock/gmock.h> <gtest/gtest.h> <Eigen/Core>
                              <Eigen/Geometry> <opencv2/core.hpp> <filesystem> <fstream> <random>
                              <sstream> <string> <vector>)
    nbv_target_warnings(nbv_test_pch)
  endif()
  target_precompile_headers(${target} REUSE_FROM nbv_test_pch)
  target_compile_options(${target} PRIVATE -Winvalid-pch)
endfunction()

# nbv_add_benchmark(NAME <name> SOURCES <files...> LIBS <targets...>)
# A Google Benchmark executable named nbv_bench_<name>; `make bench` runs every one.
function(nbv_add_benchmark)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(nbv_bench_${B_NAME} ${B_SOURCES})
  target_link_libraries(nbv_bench_${B_NAME} PRIVATE ${B_LIBS} benchmark::benchmark)
  target_compile_definitions(nbv_bench_${B_NAME} PRIVATE NBV_SOURCE_DIR="${NBV_SOURCE_DIR}")
  nbv_target_warnings(nbv_bench_${B_NAME})
endfunction()
