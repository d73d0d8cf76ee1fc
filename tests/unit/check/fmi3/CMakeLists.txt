# flm_check's FMI 3.0 rules (labels unit, and check and fmi3 as directory labels): a broken fixture
# per rule from a good FMI 3.0 description and fixtures/check3_fmu.c (one library per -D), our FMI 3.0
# FMUs and the foreign-style FMI 3.0 fixtures of tests/fixtures/fmi3 and tests/e2e/fmi3 clean.
set_property(DIRECTORY PROPERTY LABELS check fmi3)
set(check3_ids check3_good check3_no_dostep check3_bad_version check3_minimal check3_no_state
    check3_float64_only check3_null_instance check3_fail_init check3_fail_step check3_nan_output check3_fail_terminate check3_stop)
set(check3_lib_dir ${CMAKE_CURRENT_BINARY_DIR}/lib)
set(check3_libs)
foreach(id ${check3_ids})
  add_library(fixture_${id} MODULE ../fixtures/check3_fmu.c)
  set_target_properties(fixture_${id} PROPERTIES PREFIX "" OUTPUT_NAME ${id} C_STANDARD 99
    LIBRARY_OUTPUT_DIRECTORY ${check3_lib_dir})
  string(TOUPPER ${id} define)
  string(REPLACE "CHECK3_GOOD" "CHECK3_NOTHING_BROKEN" define ${define})
  target_compile_definitions(fixture_${id} PRIVATE ${define})
  target_link_libraries(fixture_${id} PRIVATE flm_fmi3_headers flm_warnings m)
  list(APPEND check3_libs fixture_${id})
endforeach()

# Our FMI 3.0 FMUs in FLM_CHECK_TEST_FMU_DIR/fmi3 (../CMakeLists.txt: this tree's, built first, or
# another tree's), and the foreign-style FMI 3.0 fixtures, zipped by tests/e2e/fmi3 (added by
# unit/master/fmi3) into its out/ folder.
set(check3_fmus flm_plant flm_lqr flm_pd flm_pd_hinf flm_hinf_designed flm_step)
set(check3_fmu_targets)
if(FLM_CHECK_TEST_FMU_DIR STREQUAL FLM_FMU_OUTPUT_DIR)
  foreach(id ${check3_fmus})
    if(TARGET ${id}_fmu3)
      list(APPEND check3_fmu_targets ${id}_fmu3)
    endif()
  endforeach()
endif()
string(REPLACE ";" "," check3_fmu_list "${check3_fmus}")
set(check3_fixture_list "")
if(TARGET flm_fmi3_fixtures)
  set(check3_fixture_list "types3,binary3,arrays3,clocked3,scheduled3,stair_stop3")
endif()
get_filename_component(check3_schema_dir ${FLM_SHARED_DIR}/fmi3-schema ABSOLUTE)
get_filename_component(check2_schema_dir ${FLM_SHARED_DIR}/fmi2-schema ABSOLUTE)

add_executable(flm_check3_tests check3_rules_test.cpp)
target_include_directories(flm_check3_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/master
  ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(flm_check3_tests PRIVATE flm_check GTest::gtest_main flm_warnings)
target_compile_definitions(flm_check3_tests PRIVATE
  FLM_CHECK_LIB_DIR="${check3_lib_dir}"
  FLM_FIXTURE_DIR="${PROJECT_BINARY_DIR}/tests/unit/master/fixtures/out"
  FLM_SCHEMA3_DIR="${check3_schema_dir}"
  FLM_SCHEMA_DIR="${check2_schema_dir}"
  FLM_FMU3_DIR="${FLM_CHECK_TEST_FMU_DIR}/fmi3"
  FLM_CHECK_FMUS3="${check3_fmu_list}"
  FLM_FMI3_FIXTURE_DIR="${PROJECT_BINARY_DIR}/tests/unit/master/fmi3/e2e/out"
  FLM_FMI3_FIXTURES="${check3_fixture_list}")
add_dependencies(flm_check3_tests ${check3_libs} ${check3_fmu_targets})
if(TARGET flm_fmi3_fixtures)
  add_dependencies(flm_check3_tests flm_fmi3_fixtures)
endif()
gtest_discover_tests(flm_check3_tests TEST_PREFIX "check." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
