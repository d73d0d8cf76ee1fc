# `flm-cosim paper` end to end (label e2e). One CTest test runs the study into a results folder
# (fixture setup); the GoogleTest cases check what it wrote. Release tree: all 24 runs. Sanitizer tree:
# one length (0.75 m: Tables 5, 6 (75 cm row), 7, 14-16), to stay inside the CI budget.
if(NOT TARGET flm_paper_app OR NOT TARGET flm_paper_ssp)
  message(STATUS "tests/e2e/paper: skipped (needs master/paper and examples/paper)")
  return()
endif()

set(results ${CMAKE_CURRENT_BINARY_DIR}/results)
set(paper_args paper --out ${results} --jobs 2)
if(NOT FLM_SANITIZE STREQUAL "")
  set(subset 1)
  list(APPEND paper_args --lengths 0.75)
else()
  set(subset 0)
endif()
add_test(NAME e2e.flm_paper_e2e_run COMMAND flm-cosim ${paper_args})
set_tests_properties(e2e.flm_paper_e2e_run PROPERTIES LABELS e2e FIXTURES_SETUP flm_paper_results TIMEOUT 900)
# The same runs with the plant's other solver, CVODE (the shipped default is exact_hold), figures aside.
set(cvode_results ${CMAKE_CURRENT_BINARY_DIR}/results_cvode)
list(TRANSFORM paper_args REPLACE "^${results}$" "${cvode_results}")
add_test(NAME e2e.flm_paper_e2e_run_cvode
  COMMAND flm-cosim ${paper_args} --no-figures --set plant.solver=cvode)
set_tests_properties(e2e.flm_paper_e2e_run_cvode PROPERTIES
  LABELS e2e FIXTURES_SETUP flm_paper_results RESOURCE_LOCK flm_paper_cpu TIMEOUT 900)
set_tests_properties(e2e.flm_paper_e2e_run PROPERTIES RESOURCE_LOCK flm_paper_cpu)

add_executable(flm_paper_e2e_tests paper_e2e_test.cpp)
cmake_path(SET values_csv NORMALIZE "${CMAKE_CURRENT_SOURCE_DIR}/../../../examples/paper/paper_values.csv")
cmake_path(SET golden_csv NORMALIZE "${CMAKE_CURRENT_SOURCE_DIR}/../../../examples/paper/golden/metrics.csv")
target_compile_definitions(flm_paper_e2e_tests PRIVATE
  FLM_COSIM="$<TARGET_FILE:flm-cosim>"
  FLM_PAPER_RESULTS="${results}"
  FLM_PAPER_CVODE_RESULTS="${cvode_results}"
  FLM_PAPER_SUBSET=${subset}
  FLM_PAPER_SSP_DIR="${FLM_PAPER_SSP_DIR}"
  FLM_PAPER_VALUES_CSV="${values_csv}"
  FLM_PAPER_GOLDEN_CSV="${golden_csv}"
  FLM_CMAKE_COMMAND="${CMAKE_COMMAND}"
  FLM_E2E_WORK="${CMAKE_CURRENT_BINARY_DIR}/work")
target_link_libraries(flm_paper_e2e_tests PRIVATE flm_paper_metrics GTest::gtest_main flm_warnings)
add_dependencies(flm_paper_e2e_tests flm-cosim flm_paper_ssp)
gtest_discover_tests(flm_paper_e2e_tests TEST_PREFIX "e2e."
  PROPERTIES LABELS e2e FIXTURES_REQUIRED flm_paper_results TIMEOUT 600
  DISCOVERY_TIMEOUT 60)

# The two plant solvers on every scenario of the study (its own file, so that it uses only the
# command line's results and none of the study engine's internals).
add_executable(flm_paper_solvers_tests solver_agreement_test.cpp)
target_compile_definitions(flm_paper_solvers_tests PRIVATE
  FLM_PAPER_RESULTS="${results}" FLM_PAPER_CVODE_RESULTS="${cvode_results}" FLM_PAPER_SUBSET=${subset})
target_link_libraries(flm_paper_solvers_tests PRIVATE flm_paper_metrics GTest::gtest_main flm_warnings)
add_dependencies(flm_paper_solvers_tests flm-cosim flm_paper_ssp)
gtest_discover_tests(flm_paper_solvers_tests TEST_PREFIX "e2e."
  PROPERTIES LABELS e2e FIXTURES_REQUIRED flm_paper_results TIMEOUT 600 DISCOVERY_TIMEOUT 60)
