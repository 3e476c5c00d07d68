# tests/evolver — GoogleTest suites for mien::evolver_core and the mien-evolver CLI: one
# executable compiled as three unity files, and the experiment's own (below).
# (docs/reliability.md, "CI time": each of the 20 files instantiates GoogleTest and
# nlohmann::json, and each linked the static tool libraries on its own.) ctest still runs
# every test in its own process (gtest_discover_tests), so a test that sets a process limit
# or an environment variable (export_livelink_test.cpp's RLIMIT_FSIZE, cli_test.cpp's kill
# switch) affects only itself.
mien_add_test(mien_test_evolver
  SOURCES
    ga_test.cpp surrogate_test.cpp session_test.cpp store_test.cpp command_rater_test.cpp
    cli_test.cpp bank_edit_test.cpp sim_rater_test.cpp discerning_rater_test.cpp
    rater_options_test.cpp plausibility_test.cpp mien_strategy_test.cpp designer_model_test.cpp visible_test.cpp
    evaluation_test.cpp evaluation_jspsych_test.cpp study_test.cpp
    export_gltf_test.cpp   # the CLI, the Khronos validator and three.js in Chromium (browser/export_gltf.test.mjs, fed by the test)
    export_livelink_test.cpp
    project_lock_test.cpp  # one writer per project: the lock, a SIGKILLed holder, the CLI's refusals
  LIBS mien::evolver_core mien::rig mien::bank_writer nlohmann_json::nlohmann_json PkgConfig::SQLITE3)
# Three unity files; a group holds files whose file-local helpers do not share names.
if(MIEN_UNITY_BUILD)
  set_target_properties(mien_test_evolver PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set_source_files_properties(ga_test.cpp surrogate_test.cpp session_test.cpp store_test.cpp command_rater_test.cpp
    cli_test.cpp export_livelink_test.cpp PROPERTIES UNITY_GROUP evolver_a)
  set_source_files_properties(bank_edit_test.cpp sim_rater_test.cpp discerning_rater_test.cpp rater_options_test.cpp
    plausibility_test.cpp mien_strategy_test.cpp designer_model_test.cpp visible_test.cpp export_gltf_test.cpp PROPERTIES UNITY_GROUP evolver_b)
  set_source_files_properties(evaluation_test.cpp evaluation_jspsych_test.cpp study_test.cpp project_lock_test.cpp
    PROPERTIES UNITY_GROUP evolver_c)
endif()
target_compile_definitions(mien_test_evolver PRIVATE MIEN_EVOLVER_EXE="$<TARGET_FILE:mien-evolver>")
add_dependencies(mien_test_evolver mien-evolver)
# The experiment's threads, in a program of their own: the TSan tree builds it alone
# (CMakePresets.json, "tsan"), not every evolver test.
mien_add_test(mien_test_evolver_experiment SOURCES experiment_test.cpp LIBS mien::evolver_core)
