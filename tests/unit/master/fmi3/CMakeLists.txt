# The master's FMI 3.0 import, unit level (labels unit, fmi3): the reader on FMI 3.0 text.
# Every test of this folder and of e2e/fmi3 below also carries the label fmi3 (a directory label:
# gtest_discover_tests takes one value per property).
set_property(DIRECTORY PROPERTY LABELS fmi3)
add_executable(flm_master_fmi3_tests fmi3_model_description_test.cpp)
target_link_libraries(flm_master_fmi3_tests PRIVATE flm_master GTest::gtest_main flm_warnings)
gtest_discover_tests(flm_master_fmi3_tests TEST_PREFIX "master." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
# The CLI on FMI 3.0 FMUs (labels e2e, fmi3): tests/e2e/fmi3, with the fixtures it compares with.
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../../e2e/fmi3 ${CMAKE_CURRENT_BINARY_DIR}/e2e)
