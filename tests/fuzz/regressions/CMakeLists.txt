# Fuzz regressions in the normal trees (listed as fuzz/regressions in tests/CMakeLists.txt): the
# fuzz entries of tests/fuzz compiled without libFuzzer, replaying the saved findings in
# regressions/<target>/ and the committed seeds in ../corpus/<target>/.
set(fuzz ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_executable(fuzz_regression_test
  ${fuzz}/regression_test.cpp ${fuzz}/entries.cpp ${fuzz}/scratch.cpp ${fuzz}/builtin_models.cpp
  ${fuzz}/entry_model_description.cpp ${fuzz}/entry_archive.cpp ${fuzz}/entry_ssp.cpp
  ${fuzz}/entry_input_csv.cpp ${fuzz}/entry_fmu_state.cpp ${fuzz}/fmu_under_test.cpp)
target_include_directories(fuzz_regression_test PRIVATE ${fuzz})
target_link_libraries(fuzz_regression_test PRIVATE flm_master flm_plant_objects flm_fmu_entry
                      GTest::gtest_main flm_warnings)
target_compile_definitions(fuzz_regression_test PRIVATE FLM_FUZZ_DIR="${fuzz}")
gtest_discover_tests(fuzz_regression_test TEST_PREFIX "fuzz." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
