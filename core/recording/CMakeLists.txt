# nbv::recording — record what the agent reads from any Backend, and replay it: plain
# Backend wrappers, so replaying a run needs no device library.
add_library(nbv_recording src/recording_backend.cc src/replay_backend.cc)
add_library(nbv::recording ALIAS nbv_recording)
target_include_directories(nbv_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nbv_recording PUBLIC nbv::robot PRIVATE opencv_imgcodecs)
nbv_target_warnings(nbv_recording)
