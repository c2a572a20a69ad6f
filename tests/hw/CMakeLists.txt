# Hardware backend tests against emulated devices (issue 7), label hw.
nbv_add_test(NAME er1_protocol_test SOURCES er1_protocol_test.cc LIBS nbv::hw LABELS hw TIMEOUT 60)
nbv_add_test(NAME er1_driver_test SOURCES er1_driver_test.cc LIBS nbv::hw nbv::hw_testing nbv_test_common
             LABELS hw TIMEOUT 60)
nbv_add_test(NAME er1_base_test SOURCES er1_base_test.cc LIBS nbv::hw nbv::hw_testing nbv_test_common
             LABELS hw TIMEOUT 60)
nbv_add_test(NAME bumblebee2_frame_test SOURCES bumblebee2_frame_test.cc LIBS nbv::hw LABELS hw
             TIMEOUT 60)
nbv_add_test(NAME stereo_calibrate_test SOURCES stereo_calibrate_test.cc
             LIBS nbv::hw nbv_test_common LABELS hw TIMEOUT 120)
# `nbv calibrate` end to end on views the simulator renders (needs the nbv executable).
nbv_add_test(NAME calibrate_command_test SOURCES calibrate_command_test.cc
             LIBS nbv::sim nbv::hw nbv_test_common LABELS hw render TIMEOUT 120)
add_dependencies(calibrate_command_test nbv)
nbv_add_test(NAME hw_backend_test SOURCES hw_backend_test.cc LIBS nbv::hw nbv::hw_testing nbv_test_common
             LABELS hw TIMEOUT 60)
nbv_add_test(NAME emulated_rig_test SOURCES emulated_rig_test.cc LIBS nbv::sim nbv::hw nbv::hw_testing
             LABELS hw render TIMEOUT 60)
# End to end on the hardware code path: nbv's experiment runner on paper_box4.yaml with the
# ER-1 emulator and a simulator-fed BumbleBee2 (tests/hw/emulated_rig.h).
nbv_add_test(NAME hw_paper_box4_test SOURCES hw_paper_box4_test.cc
             LIBS nbv::experiments nbv::sim nbv::hw nbv::hw_testing nbv_test_common LABELS hw integration
             TIMEOUT 600)
set_tests_properties(hw_paper_box4_test PROPERTIES FIXTURES_REQUIRED box4_database)
# A robot fault mid-run on the same rig: the ER-1 unplugged 6 s in; the motors stop, the run
# ends with ended_by "fault" and its run directory is valid up to the fault
# (tests/common/run_directory_check.h; the soak benchmark hw_run_soak repeats it at random).
nbv_add_test(NAME hw_fault_run_test SOURCES hw_fault_run_test.cc
             LIBS nbv::experiments nbv::sim nbv::hw nbv::hw_testing nbv_test_common LABELS hw integration
             TIMEOUT 300)
set_tests_properties(hw_fault_run_test PROPERTIES FIXTURES_REQUIRED box4_database)
# `nbv train` on the hardware code path: the robot drives round the ring to the training
# views (operator callback places each model on the emulated turntable).
nbv_add_test(NAME ring_training_test SOURCES ring_training_test.cc
             LIBS nbv::experiments nbv::sim nbv::hw nbv::hw_testing nbv_test_common LABELS hw integration
             TIMEOUT 600)
# Every way of dying stops the motors: er1_die_helper drives an Er1Base against the emulator
# in a child process and dies (NBV_DEMAND, std::terminate, SIGHUP, SIGABRT, SIGQUIT, SIGTERM,
# a second SIGINT, SIGKILL); the test asserts the emulator saw the stop within 100 ms.
add_executable(er1_die_helper er1_die_helper.cc)
target_link_libraries(er1_die_helper PRIVATE nbv::hw)
target_include_directories(er1_die_helper PRIVATE ${NBV_SOURCE_DIR}/experiments/cli)
nbv_target_warnings(er1_die_helper)
nbv_add_test(NAME er1_fatal_stop_test SOURCES er1_fatal_stop_test.cc
             LIBS nbv::hw nbv::hw_testing nbv_test_common
             LABELS hw TIMEOUT 120)
target_compile_definitions(er1_fatal_stop_test PRIVATE NBV_ER1_DIE_HELPER="$<TARGET_FILE:er1_die_helper>")
add_dependencies(er1_fatal_stop_test er1_die_helper)
