# Replay of the cross-check folders that examples/crosscheck writes (target `crosscheck`, part of
# the default build): rules conformance, byte-identical FMUs, and an independent replay through the
# protocol suite's harness (label crosscheck).
get_property(models GLOBAL PROPERTY FLM_CROSSCHECK_MODELS)
if(NOT TARGET crosscheck OR NOT TARGET flm_test_harness OR NOT TARGET flm_plant_model OR NOT models)
  return()
endif()

string(REPLACE ";" "," model_list "${models}")
add_executable(crosscheck_test crosscheck_test.cpp crosscheck_files.cpp)
target_link_libraries(crosscheck_test PRIVATE flm_test_harness flm_plant_model flm_design GTest::gtest_main flm_warnings)
target_compile_definitions(crosscheck_test PRIVATE
  FLM_CROSSCHECK_DIR="${FLM_CROSSCHECK_DIR}" FLM_FMU_OUTPUT_DIR="${FLM_FMU_OUTPUT_DIR}"
  FLM_VERSION="${PROJECT_VERSION}" FLM_CROSSCHECK_MODELS="${model_list}")
if(NOT FLM_SANITIZE STREQUAL "")
  target_compile_definitions(crosscheck_test PRIVATE FLM_CROSSCHECK_SANITIZED)
endif()
# Building the test builds the folders it reads.
add_dependencies(crosscheck_test crosscheck)
gtest_discover_tests(crosscheck_test TEST_PREFIX "crosscheck." DISCOVERY_MODE PRE_TEST PROPERTIES LABELS crosscheck)
