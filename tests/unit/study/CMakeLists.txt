# The study engine (label study): sample_store and its spill file, the ordered batch runner, and
# run_scenario on the project's flm_step and flm_test_lag FMUs.
add_executable(flm_study_tests sample_store_test.cpp batch_test.cpp scenario_test.cpp)
target_link_libraries(flm_study_tests PRIVATE flm_study GTest::gtest_main flm_warnings)
target_compile_definitions(flm_study_tests PRIVATE FLM_FMU_DIR="${FLM_FMU_OUTPUT_DIR}")
add_dependencies(flm_study_tests flm_step_fmu flm_test_lag_fmu)
gtest_discover_tests(flm_study_tests TEST_PREFIX "study." PROPERTIES LABELS study DISCOVERY_TIMEOUT 60)
