nbv_add_test(NAME gl_context_test SOURCES gl_context_test.cc
             LIBS nbv::sim PkgConfig::OSMESA LABELS render)
target_include_directories(gl_context_test PRIVATE ${NBV_SOURCE_DIR}/sim/src)
nbv_add_test(NAME stereo_renderer_test SOURCES stereo_renderer_test.cc
             LIBS nbv::sim opencv_imgproc LABELS render)
nbv_add_test(NAME sim_backend_test SOURCES sim_backend_test.cc
             LIBS nbv::sim nbv::experiments LABELS render)
nbv_add_test(NAME model_set_assets_test SOURCES model_set_assets_test.cc
             LIBS nbv::sim nbv::experiments opencv_imgproc LABELS render)
nbv_add_test(NAME model_set_generators_test SOURCES model_set_generators_test.cc
             LIBS opencv_core opencv_imgcodecs LABELS unit)
target_compile_definitions(model_set_generators_test PRIVATE
                           NBV_MAKE_BOX4_ASSETS="$<TARGET_FILE:nbv_make_box4_assets>"
                           NBV_MAKE_VARIED4_ASSETS="$<TARGET_FILE:nbv_make_varied4_assets>"
                           NBV_MAKE_PAIRS4_ASSETS="$<TARGET_FILE:nbv_make_pairs4_assets>"
                           NBV_MAKE_MANY_ASSETS="$<TARGET_FILE:nbv_make_many_assets>"
                           NBV_MAKE_PRISMS4_ASSETS="$<TARGET_FILE:nbv_make_prisms4_assets>")
add_dependencies(model_set_generators_test nbv_make_box4_assets nbv_make_varied4_assets
                 nbv_make_pairs4_assets nbv_make_many_assets nbv_make_prisms4_assets)
nbv_add_test(NAME model_set_structure_test SOURCES model_set_structure_test.cc
             LIBS nbv::sim nbv::experiments LABELS unit)
target_include_directories(model_set_structure_test PRIVATE ${NBV_SOURCE_DIR}/sim/src)
nbv_add_test(NAME mesh_data_test SOURCES mesh_data_test.cc LIBS nbv::sim LABELS unit)
target_include_directories(mesh_data_test PRIVATE ${NBV_SOURCE_DIR}/sim/src)
nbv_add_test(NAME pixel_noise_test SOURCES pixel_noise_test.cc LIBS nbv::sim LABELS unit)
target_include_directories(pixel_noise_test PRIVATE ${NBV_SOURCE_DIR}/sim/src)
