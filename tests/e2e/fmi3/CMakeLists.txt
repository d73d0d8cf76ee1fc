# flm-cosim on FMI 3.0 FMUs (labels e2e, and fmi3 from the folder that adds this one): info, simulate, run, --isolate, check and paper --fmi 3
# on build/fmus/fmi3, mixed FMI 2.0 / 3.0 systems, the foreign-style C fixture stair_stop3 (an
# FMI 3.0 model that asks to stop) and those of tests/fixtures/fmi3, all zipped into out/ by
# flm_fmi3_fixture_fmu.
set(FLM_FMI3_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/out)
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/fixtures/fmi3 ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
flm_fmi3_fixture_fmu(stair_stop3 SOURCE stair_stop3/stair_stop3.c XML ${CMAKE_CURRENT_SOURCE_DIR}/stair_stop3/modelDescription.xml)
add_custom_target(flm_fmi3_fixtures)
add_dependencies(flm_fmi3_fixtures flm_fmi3_fixture_stair_stop3 flm_fmi3_fixture_clocked3 flm_fmi3_fixture_scheduled3
  flm_fmi3_fixture_types3 flm_fmi3_fixture_binary3 flm_fmi3_fixture_arrays3)

add_executable(flm_fmi3_e2e_tests fmi3_cli_test.cpp)
target_link_libraries(flm_fmi3_e2e_tests PRIVATE flm_master GTest::gtest_main flm_warnings)
target_compile_definitions(flm_fmi3_e2e_tests PRIVATE
  FLM_COSIM="$<TARGET_FILE:flm-cosim>"
  FLM_FMU_DIR="${FLM_FMU_OUTPUT_DIR}"
  FLM_FIXTURE_DIR="${FLM_FIXTURE_DIR}"
  FLM_FMI3_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/out"
  FLM_PAPER_SSP_DIR="${FLM_PAPER_SSP_DIR}"
  FLM_PAPER_EXAMPLE_SSD="${PROJECT_SOURCE_DIR}/examples/paper/LQR_L050_nodist.ssd")
add_dependencies(flm_fmi3_e2e_tests flm-cosim flm_master_fixtures flm_fmi3_fixtures flm_paper_ssp
  flm_plant_fmu3 flm_lqr_fmu3 flm_pd_fmu3 flm_pd_hinf_fmu3 flm_hinf_designed_fmu3 flm_step_fmu3)
gtest_discover_tests(flm_fmi3_e2e_tests TEST_PREFIX "e2e." PROPERTIES LABELS e2e TIMEOUT 600 DISCOVERY_TIMEOUT 60)

# The foreign-style FMI 3.0 fixtures of tests/fixtures/fmi3 (labels e2e, fmi3): refusals, types and arrays.
add_executable(flm_fmi3_import_e2e_tests fmi3_import_test.cpp)
target_link_libraries(flm_fmi3_import_e2e_tests PRIVATE flm_master GTest::gtest_main flm_warnings)
target_compile_definitions(flm_fmi3_import_e2e_tests PRIVATE
  FLM_COSIM="$<TARGET_FILE:flm-cosim>"
  FLM_FIXTURE_DIR="${FLM_FIXTURE_DIR}"
  FLM_FMI3_FIXTURE_DIR="${FLM_FMI3_FIXTURE_DIR}"
  FLM_FMI3_FIXTURE_SOURCE_DIR="${PROJECT_SOURCE_DIR}/tests/fixtures/fmi3")
add_dependencies(flm_fmi3_import_e2e_tests flm-cosim flm_fmi3_fixtures flm_master_fixtures) # passthrough.fmu
gtest_discover_tests(flm_fmi3_import_e2e_tests TEST_PREFIX "e2e." PROPERTIES LABELS e2e TIMEOUT 300 DISCOVERY_TIMEOUT 60)
