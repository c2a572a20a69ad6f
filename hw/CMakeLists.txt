# nbv::hw — ER-1 driver over serial, BumbleBee2 capture via libdc1394, calibration and
# HwBackend. The device emulators the tests use are nbv::hw_testing (testing/); record and
# replay are nbv::recording (core/recording/).
file(GLOB NBV_HW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(nbv_hw ${NBV_HW_SOURCES})
add_library(nbv::hw ALIAS nbv_hw)
target_include_directories(nbv_hw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nbv_hw PUBLIC nbv::core PRIVATE PkgConfig::DC1394 opencv_imgcodecs Threads::Threads)
add_subdirectory(testing)
nbv_target_warnings(nbv_hw)
