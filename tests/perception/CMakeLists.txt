# Perception and training tests (issue 5).
nbv_add_test(NAME stereo_feature_extractor_test SOURCES stereo_feature_extractor_test.cc
             LIBS nbv::core nbv_test_common LABELS unit)
nbv_add_test(NAME pose_hypothesis_test SOURCES pose_hypothesis_test.cc
             LIBS nbv::core nbv_test_common LABELS unit)
nbv_add_test(NAME features_command_test SOURCES features_command_test.cc
             LIBS nbv::core nbv_test_common opencv_imgcodecs LABELS integration)
add_dependencies(features_command_test nbv)
nbv_add_test(NAME rendered_stereo_test SOURCES rendered_stereo_test.cc
             LIBS nbv::core nbv::sim nbv_test_common opencv_imgproc LABELS render)
