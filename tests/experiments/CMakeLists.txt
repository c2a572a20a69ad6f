nbv_add_test(NAME cli_test SOURCES cli_test.cc LIBS nbv_test_common opencv_imgcodecs LABELS integration)
add_dependencies(cli_test nbv)
