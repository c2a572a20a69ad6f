# nbv::sim — Bullet world, ER-1 model, operator policies, the OSMesa renderer and
# SimBackend. Bullet, GL and assimp stay PRIVATE: no sim public header includes them.
file(GLOB NBV_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(nbv_sim ${NBV_SIM_SOURCES})
add_library(nbv::sim ALIAS nbv_sim)
target_include_directories(nbv_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(nbv_sim PUBLIC nbv::core
                              PRIVATE PkgConfig::BULLET PkgConfig::OSMESA assimp::assimp
                                      opencv_imgcodecs)
target_compile_definitions(nbv_sim PRIVATE NBV_SOURCE_DIR="${NBV_SOURCE_DIR}")
nbv_target_warnings(nbv_sim)

# The generator of assets/models/box4 (textures, OBJ/MTL, models.yaml); its output is
# committed, so it is only rebuilt and run by hand: build/sim/nbv_make_box4_assets DIR.
add_executable(nbv_make_box4_assets tools/make_box4_assets.cc)
target_link_libraries(nbv_make_box4_assets PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
nbv_target_warnings(nbv_make_box4_assets)
