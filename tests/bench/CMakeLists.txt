# Google Benchmarks: every tests/bench/<name>_bench.cc becomes nbv_bench_<name>, linked with
# all project libraries (so adding a benchmark needs no edit here); `make bench` runs them
# all and writes JSON to build/bench/.
file(GLOB NBV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(source IN LISTS NBV_BENCH_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "_bench$" "" name ${name})
  nbv_add_benchmark(NAME ${name} SOURCES ${source}
                    LIBS nbv::experiments nbv::sim nbv::hw nbv::hw_testing nbv::core nbv::core_testing
                          PkgConfig::OSMESA)
  # Internal headers (the GL context) for benchmarks of implementation pieces; the tests'
  # helpers (tests/common) and the emulated rig (tests/hw/emulated_rig.h).
  target_include_directories(nbv_bench_${name} PRIVATE ${NBV_SOURCE_DIR}/sim/src
                                                       ${NBV_SOURCE_DIR}/hw/src
                                                       ${NBV_SOURCE_DIR}/tests/common
                                                       ${NBV_SOURCE_DIR}/tests/hw)
endforeach()
