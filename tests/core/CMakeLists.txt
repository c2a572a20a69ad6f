nbv_add_test(NAME stereo_calibration_test SOURCES stereo_calibration_test.cc
             LIBS nbv::core nbv_test_common LABELS unit)
nbv_add_test(NAME paper_scenario_test SOURCES paper_scenario_test.cc
             LIBS nbv::core nbv_test_common LABELS unit)
foreach(name pose6 model_belief view_table model_database)
  nbv_add_test(NAME ${name}_test SOURCES ${name}_test.cc LIBS nbv::core nbv_test_common LABELS unit)
endforeach()
nbv_add_test(NAME model_matcher_test SOURCES model_matcher_test.cc LIBS nbv::core nbv_test_common LABELS unit)
nbv_add_test(NAME measurement_model_test SOURCES measurement_model_test.cc LIBS nbv::core nbv_test_common LABELS unit)
nbv_add_test(NAME pose_filter_test SOURCES pose_filter_test.cc LIBS nbv::core nbv_test_common LABELS unit)
nbv_add_test(NAME ring_follower_test SOURCES ring_follower_test.cc LIBS nbv::core LABELS unit)
