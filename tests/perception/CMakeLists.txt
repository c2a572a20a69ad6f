# Perception and training tests (issue 5).
nbv_add_test(NAME stereo_feature_extractor_test SOURCES stereo_feature_extractor_test.cc
             LIBS nbv::core nbv_test_common LABELS unit)
nbv_add_test(NAME features_command_test SOURCES features_command_test.cc
             LIBS nbv::core nbv_test_common opencv_imgcodecs LABELS integration)
add_dependencies(features_command_test nbv)
nbv_add_test(NAME rendered_stereo_test SOURCES rendered_stereo_test.cc
             LIBS nbv::core nbv::sim nbv_test_common opencv_imgproc LABELS render)
nbv_add_test(NAME training_views_test SOURCES training_views_test.cc
             LIBS nbv::core nbv_test_common LABELS unit)
nbv_add_test(NAME training_test SOURCES training_test.cc
             LIBS nbv::core nbv::sim nbv::experiments nbv_test_common LABELS render)
nbv_add_test(NAME rendered_perception_test SOURCES rendered_perception_test.cc
             LIBS nbv::core nbv::sim nbv::experiments nbv_test_common opencv_imgproc LABELS render)
nbv_add_test(NAME train_command_test SOURCES train_command_test.cc
             LIBS nbv::core nbv::experiments nbv_test_common LABELS integration)
add_dependencies(train_command_test nbv)
nbv_add_test(NAME stereo_accuracy_test SOURCES stereo_accuracy_test.cc
             LIBS nbv::core nbv::sim nbv_test_common opencv_imgproc opencv_imgcodecs LABELS render)
# The fast detector against the reference in a short trial; trains its own database for
# the fast detector (build/databases/box4_fast.nbvdb).
nbv_add_test(NAME detector_trial_test SOURCES detector_trial_test.cc LIBS nbv_test_common
             LABELS integration TIMEOUT 900)
add_dependencies(detector_trial_test nbv)
set_tests_properties(detector_trial_test PROPERTIES FIXTURES_REQUIRED box4_database)
