# Unit tests of the master's layers (label unit), the fixture FMUs they use, and the CLI tests
# (label e2e) in tests/e2e/master.
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../fixtures ${CMAKE_CURRENT_BINARY_DIR}/fixtures)

add_executable(flm_master_tests
  fmu_archive_test.cpp
  model_description_test.cpp
  fmi2_library_test.cpp
  system_test.cpp
  fixed_step_algorithm_test.cpp
  csv_writer_test.cpp
  safe_output_test.cpp
  slave_lifecycle_test.cpp
  interruption_test.cpp
  ssp_reader_test.cpp
  ssp_build_test.cpp
  units_test.cpp
  input_csv_test.cpp
  input_file_test.cpp
  transfer_transform_test.cpp)
target_link_libraries(flm_master_tests PRIVATE flm_master GTest::gtest_main flm_warnings)
target_compile_definitions(flm_master_tests PRIVATE
  FLM_FIXTURE_DIR="${FLM_FIXTURE_DIR}"
  FLM_FIXTURE_LIB_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixtures/lib")
add_dependencies(flm_master_tests flm_master_fixtures)
gtest_discover_tests(flm_master_tests TEST_PREFIX "master." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../../e2e/master ${CMAKE_CURRENT_BINARY_DIR}/e2e)
add_subdirectory(fmi3)
