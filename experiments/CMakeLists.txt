# experiments/: the `nbv` executable (cli/) on top of nbv::experiments (src/), the library
# that loads YAML configs and model sets into the option structs of core, sim and hw,
# writes run directories and runs experiments. Tests link the library directly.
# The code version recorded in every run directory, refreshed at each build.
set(NBV_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/nbv_version.h)
add_custom_target(nbv_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${NBV_SOURCE_DIR} -DOUT=${NBV_VERSION_HEADER}
          -P ${NBV_SOURCE_DIR}/cmake/NbvVersion.cmake
  BYPRODUCTS ${NBV_VERSION_HEADER}
  COMMENT "Recording the code version")

file(GLOB NBV_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(nbv_experiments ${NBV_EXPERIMENTS_SOURCES})
add_library(nbv::experiments ALIAS nbv_experiments)
target_include_directories(nbv_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                                                   ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(nbv_experiments nbv_version_header)
target_link_libraries(nbv_experiments PUBLIC nbv::core nbv::recording nbv::sim nbv::hw
                      PRIVATE yaml-cpp opencv_imgcodecs nlohmann_json::nlohmann_json)
target_compile_definitions(nbv_experiments PRIVATE NBV_SOURCE_DIR="${NBV_SOURCE_DIR}"
                                                   NBV_PLOTLY_JS="${NBV_PLOTLY_JS}")
nbv_target_warnings(nbv_experiments)

file(GLOB NBV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(nbv ${NBV_CLI_SOURCES})
target_include_directories(nbv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(nbv PRIVATE nbv::experiments CLI11::CLI11 opencv_imgcodecs yaml-cpp)
target_compile_definitions(nbv PRIVATE NBV_SOURCE_DIR="${NBV_SOURCE_DIR}")
nbv_target_warnings(nbv)
