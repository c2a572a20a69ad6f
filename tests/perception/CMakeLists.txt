# Perception and training tests (issue 5).
nbv_add_test(NAME stereo_feature_extractor_test SOURCES stereo_feature_extractor_test.cc
             LIBS nbv::core nbv_test_common LABELS unit)
nbv_add_test(NAME pose_hypothesis_test SOURCES pose_hypothesis_test.cc
             LIBS nbv::core nbv_test_common LABELS unit)
