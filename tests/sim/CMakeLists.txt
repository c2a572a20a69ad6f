nbv_add_test(NAME gl_context_test SOURCES gl_context_test.cc
             LIBS nbv::sim PkgConfig::OSMESA LABELS render)
target_include_directories(gl_context_test PRIVATE ${NBV_SOURCE_DIR}/sim/src)
nbv_add_test(NAME stereo_renderer_test SOURCES stereo_renderer_test.cc
             LIBS nbv::sim opencv_imgproc LABELS render)
nbv_add_test(NAME sim_backend_test SOURCES sim_backend_test.cc
             LIBS nbv::sim nbv::experiments LABELS render)
nbv_add_test(NAME model_set_assets_test SOURCES model_set_assets_test.cc
             LIBS nbv::sim nbv::experiments opencv_imgproc LABELS render)
