# experiments/: the `nbv` executable (cli/) on top of nbv::experiments (src/), the library
# that loads YAML configs and model sets into the option structs of core, sim and hw,
# writes run directories and runs experiments. Tests link the library directly.
file(GLOB NBV_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(nbv_experiments ${NBV_EXPERIMENTS_SOURCES})
add_library(nbv::experiments ALIAS nbv_experiments)
target_include_directories(nbv_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nbv_experiments PUBLIC nbv::core nbv::sim nbv::hw PRIVATE yaml-cpp)
target_compile_definitions(nbv_experiments PRIVATE NBV_SOURCE_DIR="${NBV_SOURCE_DIR}")
nbv_target_warnings(nbv_experiments)

file(GLOB NBV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(nbv ${NBV_CLI_SOURCES})
target_include_directories(nbv PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(nbv PRIVATE nbv::experiments CLI11::CLI11 opencv_imgcodecs yaml-cpp)
target_compile_definitions(nbv PRIVATE NBV_SOURCE_DIR="${NBV_SOURCE_DIR}")
nbv_target_warnings(nbv)
