# Hardware backend tests against emulated devices (issue 7), label hw.
