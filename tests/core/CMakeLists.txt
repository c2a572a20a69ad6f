nbv_add_test(NAME opencv_yaml_text_test SOURCES opencv_yaml_text_test.cc
             LIBS nbv::core nbv_test_common LABELS unit)
nbv_add_test(NAME stereo_calibration_test SOURCES stereo_calibration_test.cc
             LIBS nbv::core nbv::core_testing nbv_test_common LABELS unit)
nbv_add_test(NAME paper_scenario_test SOURCES paper_scenario_test.cc
             LIBS nbv::core nbv::core_testing nbv_test_common LABELS unit)
foreach(name pose6 pose_algebra laplace_proposal model_belief view_table view_bin_locator model_database name_value stage_times splitmix64
             emergency_stop
             detection_region)
  nbv_add_test(NAME ${name}_test SOURCES ${name}_test.cc LIBS nbv::core nbv::core_testing nbv_test_common LABELS unit)
endforeach()
nbv_add_test(NAME model_matcher_test SOURCES model_matcher_test.cc LIBS nbv::core nbv::core_testing nbv_test_common LABELS unit)
nbv_add_test(NAME log_add_exp_sum_test SOURCES log_add_exp_sum_test.cc LIBS nbv::core LABELS unit)
nbv_add_test(NAME measurement_model_test SOURCES measurement_model_test.cc LIBS nbv::core nbv::core_testing nbv_test_common LABELS unit)
nbv_add_test(NAME pose_filter_test SOURCES pose_filter_test.cc LIBS nbv::core nbv::core_testing nbv_test_common LABELS unit)
nbv_add_test(NAME expected_entropy_test SOURCES expected_entropy_test.cc LIBS nbv::core nbv::core_testing nbv_test_common LABELS unit)
nbv_add_test(NAME next_best_view_planner_test SOURCES next_best_view_planner_test.cc LIBS nbv::core nbv::core_testing nbv_test_common LABELS unit)
nbv_add_test(NAME synthetic_world_test SOURCES synthetic_world_test.cc LIBS nbv::core nbv::core_testing nbv_test_common LABELS unit)
nbv_add_test(NAME multi_model_tracker_test SOURCES multi_model_tracker_test.cc LIBS nbv::core nbv::core_testing nbv_test_common LABELS unit)
nbv_add_test(NAME ring_follower_test SOURCES ring_follower_test.cc LIBS nbv::core nbv::core_testing LABELS unit)
nbv_add_test(NAME progressive_correction_test SOURCES progressive_correction_test.cc LIBS nbv::core LABELS unit)
nbv_add_test(NAME evidence_weight_test SOURCES evidence_weight_test.cc LIBS nbv::core nbv::core_testing LABELS unit)
nbv_add_test(NAME motion_noise_estimator_test SOURCES motion_noise_estimator_test.cc LIBS nbv::core nbv::core_testing LABELS unit)
nbv_add_test(NAME shared_term_likelihoods_test SOURCES shared_term_likelihoods_test.cc LIBS nbv::core nbv::core_testing nbv_test_common LABELS unit)
nbv_add_test(NAME filter_consistency_test SOURCES filter_consistency_test.cc LIBS nbv::core nbv::core_testing nbv_test_common LABELS unit)
