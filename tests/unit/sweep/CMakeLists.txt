# Parameter sweeps (label sweep): the library's pure parts (grid, samples, shards, table,
# manifest, merge) and `flm-cosim sweep` / `merge` end to end on flm_step + flm_test_lag.
# 1 in a sanitizer tree (FLM_SANITIZE set), else 0: some expectations differ there.
if(FLM_SANITIZE)
  set(flm_sanitized 1)
else()
  set(flm_sanitized 0)
endif()
if(NOT TARGET flm_sweep)
  message(STATUS "tests/unit/sweep: skipped (needs master/sweep)")
  return()
endif()

add_executable(flm_sweep_tests sweep_definition_test.cpp merge_test.cpp)
target_link_libraries(flm_sweep_tests PRIVATE flm_sweep GTest::gtest_main flm_warnings)
target_compile_definitions(flm_sweep_tests PRIVATE FLM_FIXTURE_DIR="${FLM_FMU_OUTPUT_DIR}")
gtest_discover_tests(flm_sweep_tests TEST_PREFIX "sweep." PROPERTIES LABELS sweep DISCOVERY_TIMEOUT 60)

add_executable(flm_sweep_cli_tests sweep_cli_test.cpp)
target_link_libraries(flm_sweep_cli_tests PRIVATE flm_master flm_paper_metrics GTest::gtest_main flm_warnings)
target_include_directories(flm_sweep_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/master/sweep/include)
target_compile_definitions(flm_sweep_cli_tests PRIVATE
  FLM_COSIM="$<TARGET_FILE:flm-cosim>"
  FLM_FMU_DIR="${FLM_FMU_OUTPUT_DIR}"
  FLM_FIXTURE_DIR="${FLM_FMU_OUTPUT_DIR}"
  FLM_SWEEP_SANITIZED=${flm_sanitized})
add_dependencies(flm_sweep_cli_tests flm-cosim flm_step_fmu flm_test_lag_fmu)
# Release tree only (the sanitizer tree's budget): the paper's LQR system swept over 3 lengths against
# the golden metrics.csv.
if(FLM_SANITIZE STREQUAL "" AND TARGET flm_paper_ssp)
  cmake_path(SET golden_csv NORMALIZE "${PROJECT_SOURCE_DIR}/examples/paper/golden/metrics.csv")
  target_compile_definitions(flm_sweep_cli_tests PRIVATE FLM_SWEEP_PAPER_CHECK=1
    FLM_PAPER_SSP_DIR="${FLM_PAPER_SSP_DIR}" FLM_PAPER_GOLDEN_CSV="${golden_csv}")
  add_dependencies(flm_sweep_cli_tests flm_paper_ssp)
endif()
gtest_discover_tests(flm_sweep_cli_tests TEST_PREFIX "sweep." PROPERTIES LABELS sweep TIMEOUT 120 DISCOVERY_TIMEOUT 60)
