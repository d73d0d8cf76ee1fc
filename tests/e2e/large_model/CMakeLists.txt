# A generated modelDescription.xml of 200,000 variables around a raw-C FMU that accepts any value
# reference (tests/fixtures/any_vr): `info`, `simulate` and `check` load and run it (label e2e).
# The load must be O(n log n): a quadratic search over the variables takes minutes here, beyond
# the TIMEOUT; the times themselves are measured by `flm-cosim bench`, not asserted.
add_library(fixture_any_vr MODULE ${PROJECT_SOURCE_DIR}/tests/fixtures/any_vr/any_vr.c)
set_target_properties(fixture_any_vr PROPERTIES PREFIX "" OUTPUT_NAME any_vr C_STANDARD 99
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/lib)
target_include_directories(fixture_any_vr PRIVATE ${PROJECT_SOURCE_DIR}/modelDescription/fmi2/include/fmi2)
target_link_libraries(fixture_any_vr PRIVATE flm_warnings)

add_executable(flm_large_model_tests large_model_test.cpp)
target_include_directories(flm_large_model_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/master)
target_link_libraries(flm_large_model_tests PRIVATE flm_bench GTest::gtest_main flm_warnings)
target_compile_definitions(flm_large_model_tests PRIVATE
  FLM_COSIM="$<TARGET_FILE:flm-cosim>"
  FLM_ANY_VR_SO="$<TARGET_FILE:fixture_any_vr>"
  FLM_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(flm_large_model_tests flm-cosim fixture_any_vr)
gtest_discover_tests(flm_large_model_tests TEST_PREFIX "e2e." PROPERTIES LABELS e2e TIMEOUT 240 DISCOVERY_TIMEOUT 60)
