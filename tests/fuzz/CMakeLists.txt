# The fuzz targets (tests/fuzz/README.md). nbv_fuzz_inputs feeds byte strings to the
# loaders; with NBV_FUZZ=ON (a clang tree of its own, `make fuzz`) it links into one
# libFuzzer executable per target, in the normal build into the test that replays the
# corpus (tests/fuzz/corpus/<target>/) so that every input ever found stays checked.
set(NBV_FUZZ_TARGETS config models database calibration replay er1)

add_library(nbv_fuzz_inputs STATIC fuzz_inputs.cc)
target_link_libraries(nbv_fuzz_inputs PUBLIC nbv::experiments nbv::recording nbv::hw
                                      PRIVATE yaml-cpp opencv_core)
target_compile_definitions(nbv_fuzz_inputs PRIVATE NBV_SOURCE_DIR="${NBV_SOURCE_DIR}")
nbv_target_warnings(nbv_fuzz_inputs)

if(NBV_FUZZ)
  foreach(target IN LISTS NBV_FUZZ_TARGETS)
    add_executable(nbv_fuzz_${target} fuzz_target_main.cc)
    target_compile_definitions(nbv_fuzz_${target} PRIVATE NBV_FUZZ_TARGET="${target}")
    target_link_libraries(nbv_fuzz_${target} PRIVATE nbv_fuzz_inputs)
    target_link_options(nbv_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    nbv_target_warnings(nbv_fuzz_${target})
    list(APPEND fuzz_executables nbv_fuzz_${target})
  endforeach()
  add_custom_target(nbv_fuzz_all DEPENDS ${fuzz_executables})
else()
  nbv_add_test(NAME fuzz_corpus_regression_test SOURCES corpus_regression_test.cc
               LIBS nbv_fuzz_inputs nbv_test_common LABELS unit)
  string(REPLACE ";" "," targets "${NBV_FUZZ_TARGETS}")
  target_compile_definitions(fuzz_corpus_regression_test PRIVATE NBV_FUZZ_TARGETS="${targets}")
  # Writes the database seed (corpus/database/): run by hand when the format changes.
  add_executable(nbv_fuzz_make_database_seed make_database_seed.cc)
  target_link_libraries(nbv_fuzz_make_database_seed PRIVATE nbv::database)
  nbv_target_warnings(nbv_fuzz_make_database_seed)
endif()
