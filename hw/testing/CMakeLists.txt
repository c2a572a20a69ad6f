# nbv::hw_testing — the device emulators the tests and benchmarks drive the hardware code
# with (an ER-1 on a pseudo-terminal). Not part of nbv::hw: a robot build does not ship them.
add_library(nbv_hw_testing src/er1_emulator.cc)
add_library(nbv::hw_testing ALIAS nbv_hw_testing)
target_include_directories(nbv_hw_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nbv_hw_testing PUBLIC nbv::hw PRIVATE Threads::Threads)
nbv_target_warnings(nbv_hw_testing)
