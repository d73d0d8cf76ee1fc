# examples/sweep/run-length-sweep.sh end to end on three lengths (label e2e).
if(NOT TARGET flm_paper_ssp)
  message(FATAL_ERROR "tests/e2e/sweep_example needs examples/paper (flm_paper_ssp)")
endif()
add_test(NAME e2e.length_sweep_script
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/length_sweep_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(e2e.length_sweep_script PROPERTIES LABELS e2e TIMEOUT 300)
