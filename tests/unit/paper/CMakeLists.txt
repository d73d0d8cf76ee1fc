# Unit tests of master/paper (metrics Eq. 17-19, paper_values.csv loader, gnuplot figures).
if(NOT TARGET flm_paper_metrics OR NOT TARGET flm_paper_figures)
  message(STATUS "tests/unit/paper: skipped until master/CMakeLists.txt adds master/paper")
  return()
endif()

add_executable(flm_paper_unit_tests
  test_figures.cpp
  test_metrics_csv.cpp
  test_paper_values.cpp
  test_run_metrics.cpp
  test_sample_source_metrics.cpp
  test_step_metrics.cpp
  test_vibration_metrics.cpp
  test_scenarios.cpp
  test_report.cpp)
cmake_path(SET paper_values_csv NORMALIZE "${CMAKE_CURRENT_SOURCE_DIR}/../../../examples/paper/paper_values.csv")
target_compile_definitions(flm_paper_unit_tests PRIVATE FLM_PAPER_VALUES_CSV="${paper_values_csv}")
target_link_libraries(flm_paper_unit_tests PRIVATE flm_paper_metrics flm_paper_figures GTest::gtest_main flm_warnings)
gtest_discover_tests(flm_paper_unit_tests TEST_PREFIX "paper." PROPERTIES LABELS unit)

# The reference loops of the coupling error (they need the design library and the plant model).
if(TARGET flm_paper_reference)
  add_executable(flm_paper_reference_tests test_reference_loops.cpp)
  target_link_libraries(flm_paper_reference_tests PRIVATE flm_paper_reference GTest::gtest_main flm_warnings)
  gtest_discover_tests(flm_paper_reference_tests TEST_PREFIX "paper." PROPERTIES LABELS unit)
endif()
