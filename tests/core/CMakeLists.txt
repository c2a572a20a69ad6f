nbv_add_test(NAME stereo_calibration_test SOURCES stereo_calibration_test.cc
             LIBS nbv::core nbv_test_common LABELS unit)
nbv_add_test(NAME paper_scenario_test SOURCES paper_scenario_test.cc
             LIBS nbv::core nbv_test_common LABELS unit)
