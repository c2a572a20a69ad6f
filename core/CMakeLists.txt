# nbv::core — math, filters, planner, perception, model database, view tables, the backend
# interfaces and the agent loop. May depend on Eigen and OpenCV only (no Bullet, GL,
# assimp, dc1394 or yaml-cpp). Sources: every src/*.cc (one concept per file pair).
file(GLOB NBV_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(nbv_core ${NBV_CORE_SOURCES})
add_library(nbv::core ALIAS nbv_core)
target_include_directories(nbv_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nbv_core PUBLIC Eigen3::Eigen opencv_core opencv_imgproc
                                      opencv_features2d opencv_calib3d opencv_flann
                               PRIVATE Threads::Threads)
nbv_target_warnings(nbv_core)
add_subdirectory(recording)
