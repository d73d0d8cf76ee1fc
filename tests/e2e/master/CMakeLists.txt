# CLI tests: run the built flm-cosim on the fixture FMUs and systems (label e2e).
add_executable(flm_cosim_e2e_tests cli_test.cpp run_core_test.cpp systems_cli_test.cpp)
target_link_libraries(flm_cosim_e2e_tests PRIVATE flm_master GTest::gtest_main flm_warnings)
target_compile_definitions(flm_cosim_e2e_tests PRIVATE
  FLM_COSIM="$<TARGET_FILE:flm-cosim>"
  FLM_FIXTURE_DIR="${FLM_FIXTURE_DIR}"
  FLM_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
add_dependencies(flm_cosim_e2e_tests flm-cosim flm_master_fixtures)
gtest_discover_tests(flm_cosim_e2e_tests TEST_PREFIX "e2e." PROPERTIES LABELS e2e DISCOVERY_TIMEOUT 60)
