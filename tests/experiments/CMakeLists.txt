nbv_add_test(NAME cli_test SOURCES cli_test.cc LIBS nbv_test_common opencv_imgcodecs LABELS integration)
add_dependencies(cli_test nbv)
nbv_add_test(NAME config_reader_test SOURCES config_reader_test.cc
             LIBS nbv::experiments yaml-cpp LABELS unit)
target_include_directories(config_reader_test PRIVATE ${NBV_SOURCE_DIR}/experiments/src)
nbv_add_test(NAME model_set_yaml_test SOURCES model_set_yaml_test.cc
             LIBS nbv::experiments nbv_test_common LABELS unit)
nbv_add_test(NAME run_summary_test SOURCES run_summary_test.cc
             LIBS nbv::experiments nbv_test_common LABELS unit)
nbv_add_test(NAME experiment_config_test SOURCES experiment_config_test.cc
             LIBS nbv::experiments nbv_test_common LABELS unit)
nbv_add_test(NAME model_set_configs_test SOURCES model_set_configs_test.cc
             LIBS nbv::experiments yaml-cpp LABELS unit)
nbv_add_test(NAME sweep_test SOURCES sweep_test.cc LIBS nbv::experiments LABELS unit)
nbv_add_test(NAME chi_square_test SOURCES chi_square_test.cc LIBS nbv::experiments LABELS unit)
nbv_add_test(NAME nees_test SOURCES nees_test.cc LIBS nbv::experiments LABELS unit)
nbv_add_test(NAME stop_rule_test SOURCES stop_rule_test.cc LIBS nbv::experiments LABELS unit)
nbv_add_test(NAME run_profile_test SOURCES run_profile_test.cc
             LIBS nbv::experiments nlohmann_json::nlohmann_json LABELS unit)
nbv_add_test(NAME paper_box4_run_test SOURCES paper_box4_run_test.cc LIBS nbv_test_common nlohmann_json::nlohmann_json
             LABELS integration TIMEOUT 900)
add_dependencies(paper_box4_run_test nbv)
# The box4 database is trained once, by this fixture, for every test that runs the paper's
# experiment (so that parallel tests never train the same file at once).
add_test(NAME train_box4_database
         COMMAND nbv train ${NBV_SOURCE_DIR}/experiments/configs/paper_box4.yaml --quiet
                 --out ${CMAKE_BINARY_DIR}/databases/box4.nbvdb)
# Instrumented (NBV_SANITIZE), training runs a few times slower, as nbv_add_test's tests do
# (the sanitized suite's fixture timed out at 600 s on a loaded 2-core machine).
set(NBV_TRAIN_BOX4_TIMEOUT 600)
if(NBV_SANITIZE)
  math(EXPR NBV_TRAIN_BOX4_TIMEOUT "${NBV_TRAIN_BOX4_TIMEOUT} * 3")
endif()
set_tests_properties(train_box4_database PROPERTIES LABELS integration
                     TIMEOUT ${NBV_TRAIN_BOX4_TIMEOUT} FIXTURES_SETUP box4_database)
set_tests_properties(paper_box4_run_test PROPERTIES FIXTURES_REQUIRED box4_database)
nbv_add_test(NAME box4_database_test SOURCES box4_database_test.cc LIBS nbv::experiments
             LABELS integration)
set_tests_properties(box4_database_test PROPERTIES FIXTURES_REQUIRED box4_database)
# Short paper_box4 runs in-process: timing changes no record, the stopping rule ends a run
# as a prefix of the unstopped one.
nbv_add_test(NAME stop_rule_run_test SOURCES stop_rule_run_test.cc LIBS nbv::experiments
             LABELS integration TIMEOUT 900)
set_tests_properties(stop_rule_run_test PROPERTIES FIXTURES_REQUIRED box4_database)
# The random-walk operator's first seconds: the motion estimator's prior keeps the belief
# from being over-confident before the motion is learned (six 12 s runs).
nbv_add_test(NAME motion_prior_run_test SOURCES motion_prior_run_test.cc LIBS nbv::experiments
             LABELS integration TIMEOUT 900)
set_tests_properties(motion_prior_run_test PROPERTIES FIXTURES_REQUIRED box4_database)
# The run viewer: its page writer (unit) and the page of a short real run opened in headless
# Chromium (label browser; Debian's chromium, installed by make deps).
nbv_add_test(NAME run_viewer_test SOURCES run_viewer_test.cc LIBS nbv::experiments LABELS unit)
nbv_add_test(NAME run_viewer_browser_test SOURCES run_viewer_browser_test.cc
             LIBS nbv::experiments nbv_test_common opencv_imgcodecs LABELS browser TIMEOUT 600)
add_dependencies(run_viewer_browser_test nbv)
set_tests_properties(run_viewer_browser_test PROPERTIES FIXTURES_REQUIRED box4_database)
# Sweeps on Slurm (slurm_sweep.h): the scripts, quoting and submission against stand-in
# sbatch and squeue (unit), and a small sweep through `nbv sweep --slurm` on a real one-node
# Slurm cluster on localhost (integration), which the slurm_cluster fixture starts and stops:
# its own munged, slurmctld and slurmd (Debian's slurm-wlm and munge, installed by make
# deps), config and ports under /tmp. Needs root (slurmd); skips otherwise. PROCESSORS 2:
# the cluster's node has this machine's CPUs and the sweep uses them.
nbv_add_test(NAME slurm_sweep_test SOURCES slurm_sweep_test.cc LIBS nbv::experiments nbv_test_common
             LABELS unit)
add_dependencies(slurm_sweep_test nbv)
add_test(NAME slurm_cluster_start
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/start_slurm.sh ${CMAKE_BINARY_DIR}/test_runs/slurm_cluster)
set_tests_properties(slurm_cluster_start PROPERTIES LABELS integration TIMEOUT 180
                     SKIP_RETURN_CODE 77 FIXTURES_SETUP slurm_cluster)
add_test(NAME slurm_cluster_stop
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/stop_slurm.sh ${CMAKE_BINARY_DIR}/test_runs/slurm_cluster)
set_tests_properties(slurm_cluster_stop PROPERTIES LABELS integration TIMEOUT 60
                     FIXTURES_CLEANUP slurm_cluster)
nbv_add_test(NAME slurm_sweep_cluster_test SOURCES slurm_sweep_cluster_test.cc LIBS nbv_test_common
             LABELS integration TIMEOUT 900)
add_dependencies(slurm_sweep_cluster_test nbv)
set_tests_properties(slurm_sweep_cluster_test PROPERTIES
                     FIXTURES_REQUIRED "slurm_cluster;box4_database" PROCESSORS 2
                     SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
# Bad input that must fail at once with the file, line and key (config loader), and the
# same through the `nbv` binary (signals, output paths, corrupt files, limits).
nbv_add_test(NAME bad_input_test SOURCES bad_input_test.cc LIBS nbv::experiments nbv_test_common
             LABELS unit)
nbv_add_test(NAME cli_bad_input_test SOURCES cli_bad_input_test.cc LIBS nbv_test_common
             nbv::core LABELS integration)
add_dependencies(cli_bad_input_test nbv)
# The agent's detection region (planner.roi) on paper_box4: the region holds the true
# object's projection; a kidnapped object is found again.
nbv_add_test(NAME detection_region_run_test SOURCES detection_region_run_test.cc
             LIBS nbv::experiments nbv::sim LABELS integration TIMEOUT 900)
set_tests_properties(detection_region_run_test PROPERTIES FIXTURES_REQUIRED box4_database)
