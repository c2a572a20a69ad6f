# Test suites mirror the source folders; each folder's CMakeLists registers its tests
# with nbv_add_test (cmake/NbvTargets.cmake) under the labels unit, render, integration, hw,
# browser.
add_library(nbv_test_common INTERFACE)
target_include_directories(nbv_test_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(nbv_test_common INTERFACE GTest::gtest Eigen3::Eigen)

add_subdirectory(core)
add_subdirectory(perception)
add_subdirectory(sim)
add_subdirectory(hw)
add_subdirectory(experiments)
if(NBV_BUILD_BENCHMARKS)  # OFF in the sanitizer tree: benchmarks are not tests
  add_subdirectory(bench)
endif()
add_subdirectory(fuzz)
