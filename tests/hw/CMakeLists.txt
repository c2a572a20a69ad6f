# Hardware backend tests against emulated devices (issue 7), label hw.
nbv_add_test(NAME er1_protocol_test SOURCES er1_protocol_test.cc LIBS nbv::hw LABELS hw TIMEOUT 60)
nbv_add_test(NAME er1_driver_test SOURCES er1_driver_test.cc LIBS nbv::hw LABELS hw TIMEOUT 60)

# nbv::RingFollower is implemented in core/src/ring_follower.cc (sim helper, issue 4). Until
# that lands, the hw tests link a temporary stand-in kept only here.
set(NBV_HW_RING_FOLLOWER_STUB "")
if(NOT EXISTS ${NBV_SOURCE_DIR}/core/src/ring_follower.cc)
  set(NBV_HW_RING_FOLLOWER_STUB ring_follower_stub.cc)
endif()
nbv_add_test(NAME er1_base_test SOURCES er1_base_test.cc ${NBV_HW_RING_FOLLOWER_STUB}
             LIBS nbv::hw LABELS hw TIMEOUT 60)
nbv_add_test(NAME bumblebee2_frame_test SOURCES bumblebee2_frame_test.cc LIBS nbv::hw LABELS hw
             TIMEOUT 60)
nbv_add_test(NAME stereo_calibrate_test SOURCES stereo_calibrate_test.cc
             LIBS nbv::hw nbv_test_common LABELS hw TIMEOUT 120)
