# nbv::sim — Bullet world, ER-1 model, operator policies, the OSMesa renderer and
# SimBackend. Bullet, GL and assimp stay PRIVATE: no sim public header includes them.
file(GLOB NBV_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(nbv_sim ${NBV_SIM_SOURCES})
add_library(nbv::sim ALIAS nbv_sim)
# Their pimpls (Impl) hold types of the file's anonymous namespace: fine in a file of its
# own, but inside a unity source gcc takes the file for a header (-Wsubobject-linkage).
set_source_files_properties(src/sim_backend.cc src/stereo_renderer.cc
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(nbv_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nbv_sim PUBLIC nbv::core
                              PRIVATE PkgConfig::BULLET PkgConfig::OSMESA assimp::assimp
                                      opencv_imgcodecs)
target_compile_definitions(nbv_sim PRIVATE NBV_SOURCE_DIR="${NBV_SOURCE_DIR}")
nbv_target_warnings(nbv_sim)

# The model-set generators (assets/models/box4, varied4, pairs4, many*, prisms4: textures, OBJ/MTL,
# models.yaml): a small library of texture and box-model writers and one thin main per
# set. Their output is committed, so they are only run by hand, e.g.
#   build/sim/nbv_make_varied4_assets assets/models/varied4
add_library(nbv_asset_tools STATIC tools/box_model_set_writer.cc tools/collage_texture.cc
                                   tools/prism_model_writer.cc tools/procedural_texture.cc
                                   tools/model_set_tool_main.cc)
target_include_directories(nbv_asset_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools
                                           PRIVATE ${NBV_SOURCE_DIR}/core/base/include)
target_link_libraries(nbv_asset_tools PUBLIC opencv_core opencv_imgproc opencv_imgcodecs)
nbv_target_warnings(nbv_asset_tools)
foreach(set IN ITEMS box4 varied4 pairs4 many prisms4)
  add_executable(nbv_make_${set}_assets tools/make_${set}_assets.cc)
  target_link_libraries(nbv_make_${set}_assets PRIVATE nbv_asset_tools)
  nbv_target_warnings(nbv_make_${set}_assets)
endforeach()
