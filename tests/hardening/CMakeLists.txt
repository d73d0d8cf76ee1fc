# Hardening: hostile files against the flm-cosim command line, and concurrency of the FMUs.
# The ThreadSanitizer tree (run-tsan.sh, FLM_TEST_DIRS=hardening) builds only the concurrency test.

# The hostile-file cases need flm-cosim and the guid_checker fixture; not in the TSan tree.
if(TARGET flm-cosim AND TARGET fixture_guid_checker AND NOT FLM_SANITIZE STREQUAL "thread")
  add_executable(hostile_files_test hostile_files_test.cpp zip_building.cpp)
  target_link_libraries(hostile_files_test PRIVATE flm_master PkgConfig::LIBZIP GTest::gtest_main flm_warnings)
  target_compile_definitions(hostile_files_test PRIVATE
    FLM_COSIM="$<TARGET_FILE:flm-cosim>"
    FLM_FIXTURE_DIR="${FLM_FIXTURE_DIR}"
    FLM_GUID_CHECKER_SO="$<TARGET_FILE:fixture_guid_checker>"
    FLM_GUID_CHECKER_XML="${PROJECT_SOURCE_DIR}/tests/fixtures/guid_checker/modelDescription.xml")
  add_dependencies(hostile_files_test flm-cosim fixture_guid_checker)
  gtest_discover_tests(hostile_files_test TEST_PREFIX "hardening." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hardening)
endif()

# What flm-cosim does to its output files (devices in a private mount namespace, FIFOs, links,
# inputs, full file systems) and to signals (SIGINT/SIGTERM/SIGHUP, in-process and --isolate).
if(TARGET flm-cosim AND NOT FLM_SANITIZE STREQUAL "thread")
  foreach(t output_files_test interruption_cli_test)
    add_executable(${t} ${t}.cpp)
    target_link_libraries(${t} PRIVATE flm_master GTest::gtest_main flm_warnings)
    target_compile_definitions(${t} PRIVATE FLM_COSIM="$<TARGET_FILE:flm-cosim>"
      FLM_FIXTURE_DIR="${PROJECT_BINARY_DIR}/tests/unit/master/fixtures/out")
    add_dependencies(${t} flm-cosim flm_master_fixtures)
    gtest_discover_tests(${t} TEST_PREFIX "hardening." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hardening)
  endforeach()
endif()

# Concurrency: the protocol suite's loader (built here too when the protocol folder is not).
if(NOT TARGET flm_test_harness)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/protocol ${CMAKE_CURRENT_BINARY_DIR}/protocol)
endif()
add_executable(concurrency_test concurrency_test.cpp)
target_link_libraries(concurrency_test PRIVATE flm_test_harness GTest::gtest_main flm_warnings)
get_property(flm_hardening_fmus GLOBAL PROPERTY FLM_FMUS)
foreach(id ${flm_hardening_fmus})
  add_dependencies(concurrency_test ${id}_fmu)
endforeach()
gtest_discover_tests(concurrency_test TEST_PREFIX "hardening." DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES LABELS concurrency)
