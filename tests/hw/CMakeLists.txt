# Hardware backend tests against emulated devices (issue 7), label hw.
nbv_add_test(NAME er1_protocol_test SOURCES er1_protocol_test.cc LIBS nbv::hw LABELS hw TIMEOUT 60)
nbv_add_test(NAME er1_driver_test SOURCES er1_driver_test.cc LIBS nbv::hw LABELS hw TIMEOUT 60)
