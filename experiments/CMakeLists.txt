# The `nbv` executable: CLI, YAML config loading, experiment configs, plotting.
file(GLOB NBV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_executable(nbv ${NBV_CLI_SOURCES})
target_include_directories(nbv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nbv PRIVATE nbv::core nbv::sim nbv::hw yaml-cpp CLI11::CLI11)
target_compile_definitions(nbv PRIVATE NBV_SOURCE_DIR="${NBV_SOURCE_DIR}")
nbv_target_warnings(nbv)
