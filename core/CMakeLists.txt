# nbv::core — the testbed's robot- and simulator-independent code, as one library per layer
# (each folder core/<layer>/ holds include/nbv/core/*.h and src/, one concept per pair).
# A layer depends only on the layers below it and on Eigen and OpenCV (no Bullet, GL,
# assimp, dc1394 or yaml-cpp anywhere in core):
#
#   base        checks, the emergency stop, pose algebra (Pose6, plus/minus), option field
#               lists, LookAt
#   perception  stereo frames, calibration, camera interface, stereo SIFT front end (D_k)
#   database    model sets, view tables, the model database and its feature identities,
#               descriptor matching
#   estimation  measurement model, pose filters, model belief, evidence weighting, the
#               recognition state (MultiModelTracker: F1)
#   robot       odometry, ring actions, clock / base / backend interfaces, ring follower
#   planning    action spaces, ActionPlanner, the information-gain planner (F2, Alg. 1),
#               the baselines
#   agent       the loop of Algorithm 1 over a Backend, and its records
#   training    the training phase (views, merging, sharing across models, view tables)
#   recording   record / replay any Backend
#   testing     the synthetic world the tests use (nbv::core_testing; not in nbv::core)
#
# nbv::core is the union of the layers up to training, for code that uses all of them.
function(nbv_core_layer name)
  cmake_parse_arguments(L "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/src/*.cc)
  add_library(nbv_${name} ${sources})
  add_library(nbv::${name} ALIAS nbv_${name})
  target_include_directories(nbv_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${name}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${name}/src)
  target_link_libraries(nbv_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE})
  nbv_target_warnings(nbv_${name})
endfunction()

nbv_core_layer(base PUBLIC Eigen3::Eigen)
nbv_core_layer(perception PUBLIC nbv::base opencv_core
                          PRIVATE opencv_imgproc opencv_features2d opencv_calib3d)
nbv_core_layer(database PUBLIC nbv::perception opencv_core
                        PRIVATE opencv_features2d opencv_flann)
nbv_core_layer(estimation PUBLIC nbv::database PRIVATE Threads::Threads)
nbv_core_layer(robot PUBLIC nbv::perception)
nbv_core_layer(planning PUBLIC nbv::estimation nbv::robot PRIVATE Threads::Threads)
nbv_core_layer(agent PUBLIC nbv::planning PRIVATE opencv_calib3d)
nbv_core_layer(training PUBLIC nbv::database nbv::robot)
add_subdirectory(recording)
nbv_core_layer(testing PUBLIC nbv::database)
add_library(nbv::core_testing ALIAS nbv_testing)

add_library(nbv_core INTERFACE)
add_library(nbv::core ALIAS nbv_core)
target_link_libraries(nbv_core INTERFACE nbv::base nbv::perception nbv::database
                                         nbv::estimation nbv::robot nbv::planning
                                         nbv::agent nbv::training)
