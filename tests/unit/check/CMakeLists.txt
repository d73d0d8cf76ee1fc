# Tests of flm_check (`flm-cosim check`): one generated broken fixture per rule (label unit), our
# FMUs and the foreign-style fixtures clean, and the CLI (label e2e); the FMI 3.0 rules in fmi3/.
# Every test of this folder also carries the label check (a directory label: gtest_discover_tests
# takes one value per property).
set_property(DIRECTORY PROPERTY LABELS check)
# 1 in a sanitizer tree (FLM_SANITIZE set), else 0: some expectations differ there.
if(FLM_SANITIZE)
  set(flm_sanitized 1)
else()
  set(flm_sanitized 0)
endif()
set(check_ids check_good check_no_dostep check_bad_version check_null_instance check_fail_init
    check_fail_step check_fail_late check_nan_output check_fail_terminate check_discard check_counter)
set(check_lib_dir ${CMAKE_CURRENT_BINARY_DIR}/lib)
set(check_libs)
foreach(id ${check_ids})
  add_library(fixture_${id} MODULE fixtures/check_fmu.c)
  set_target_properties(fixture_${id} PROPERTIES PREFIX "" OUTPUT_NAME ${id} C_STANDARD 99
    LIBRARY_OUTPUT_DIRECTORY ${check_lib_dir})
  target_include_directories(fixture_${id} PRIVATE ${PROJECT_SOURCE_DIR}/modelDescription/fmi2/include/fmi2)
  string(TOUPPER ${id} define)
  string(REPLACE "CHECK_GOOD" "CHECK_NOTHING_BROKEN" define ${define})
  target_compile_definitions(fixture_${id} PRIVATE ${define})
  target_link_libraries(fixture_${id} PRIVATE flm_warnings m)
  list(APPEND check_libs fixture_${id})
endforeach()

# Our FMUs and the master's foreign-style fixtures (built by unit/master), when configured.
set(check_fmus flm_plant flm_lqr flm_pd flm_hinf_paper flm_pd_hinf flm_hinf_designed flm_step flm_test_lag)
# FLM_CHECK_TEST_FMU_DIR: where the tests find them. By default this tree's, built first; another
# tree's (e.g. the release tree from a sanitizer tree) avoids building the FMUs again.
set(FLM_CHECK_TEST_FMU_DIR "${FLM_FMU_OUTPUT_DIR}" CACHE PATH "FMUs that flm-cosim check must pass clean")
set(check_fmu_targets)
if(FLM_CHECK_TEST_FMU_DIR STREQUAL FLM_FMU_OUTPUT_DIR)
  foreach(id ${check_fmus})
    if(TARGET ${id}_fmu)
      list(APPEND check_fmu_targets ${id}_fmu)
    endif()
  endforeach()
endif()
set(check_master_fixture_dir ${PROJECT_BINARY_DIR}/tests/unit/master/fixtures/out)

string(REPLACE ";" "," check_fmu_list "${check_fmus}")
get_filename_component(check_schema_dir ${FLM_SHARED_DIR}/fmi2-schema ABSOLUTE)
get_filename_component(check_schema3_dir ${FLM_SHARED_DIR}/fmi3-schema ABSOLUTE)
set(check_definitions
  FLM_FIXTURE_DIR="${check_master_fixture_dir}"
  FLM_CHECK_LIB_DIR="${check_lib_dir}"
  FLM_FMU_DIR="${FLM_CHECK_TEST_FMU_DIR}"
  FLM_SCHEMA_DIR="${check_schema_dir}"
  FLM_SCHEMA3_DIR="${check_schema3_dir}"
  FLM_CHECK_FMUS="${check_fmu_list}"
  FLM_MASTER_README="${PROJECT_SOURCE_DIR}/master/README.md"
  FLM_CHECK_README="${PROJECT_SOURCE_DIR}/master/check/README.md")

add_executable(flm_check_tests check_rules_test.cpp platform_test.cpp)
target_include_directories(flm_check_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/master)
target_link_libraries(flm_check_tests PRIVATE flm_check GTest::gtest_main flm_warnings)
target_compile_definitions(flm_check_tests PRIVATE ${check_definitions}
  $<$<TARGET_EXISTS:flm_master_fixtures>:FLM_HAVE_MASTER_FIXTURES>
  FLM_CHECK_SANITIZED=${flm_sanitized})
add_dependencies(flm_check_tests ${check_libs} ${check_fmu_targets})
if(TARGET flm_master_fixtures)
  add_dependencies(flm_check_tests flm_master_fixtures)
endif()
gtest_discover_tests(flm_check_tests TEST_PREFIX "check." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(flm_check_cli_tests check_cli_test.cpp)
target_include_directories(flm_check_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/master)
target_link_libraries(flm_check_cli_tests PRIVATE flm_master GTest::gtest_main flm_warnings)
target_compile_definitions(flm_check_cli_tests PRIVATE ${check_definitions}
  FLM_COSIM="$<TARGET_FILE:flm-cosim>")
add_dependencies(flm_check_cli_tests flm-cosim ${check_libs} ${check_fmu_targets})
if(TARGET flm_plant_fmu3 AND FLM_CHECK_TEST_FMU_DIR STREQUAL FLM_FMU_OUTPUT_DIR)
  add_dependencies(flm_check_cli_tests flm_plant_fmu3) # an_fmi3_fmu_gets_the_fmi3_rules_and_exits_0
endif()
gtest_discover_tests(flm_check_cli_tests TEST_PREFIX "check." PROPERTIES LABELS e2e DISCOVERY_TIMEOUT 60)

# The FMI 3.0 rule family (labels unit, check, fmi3).
add_subdirectory(fmi3)
