# Google Benchmarks: one executable per *_bench.cc, named nbv_bench_<name>; `make bench`
# runs them all and writes JSON to build/bench/. Each folder's benchmarks link what they need.
nbv_add_benchmark(NAME gl_readback SOURCES gl_readback_bench.cc LIBS nbv::sim PkgConfig::OSMESA)
target_include_directories(nbv_bench_gl_readback PRIVATE ${NBV_SOURCE_DIR}/sim/src)
nbv_add_benchmark(NAME hw_bumblebee2 SOURCES hw_bumblebee2_bench.cc LIBS nbv::hw opencv_calib3d)
nbv_add_benchmark(NAME hw_er1 SOURCES hw_er1_bench.cc LIBS nbv::hw)
