nbv_add_test(NAME stereo_calibration_test SOURCES stereo_calibration_test.cc
             LIBS nbv::core nbv_test_common LABELS unit)
nbv_add_test(NAME ring_follower_test SOURCES ring_follower_test.cc LIBS nbv::core LABELS unit)
