# Isolation (--isolate): the pipe protocol, the parent side against fake children, and
# flm-cosim run/simulate --isolate on the fault-injection FMU (tests/fixtures/fault_fmu), all with
# label isolation. The fixtures are built by unit/master (tests/fixtures).
set(isolation_fixture_dir ${PROJECT_BINARY_DIR}/tests/unit/master/fixtures/out)

add_executable(flm_isolation_tests
  slave_protocol_test.cpp
  isolated_slave_test.cpp
  isolation_cli_test.cpp)
target_link_libraries(flm_isolation_tests PRIVATE flm_master GTest::gtest_main flm_warnings)

# The paper's plant + LQR + step system, when this tree builds those FMUs (bit-identical and timing test).
set(isolation_paper_fmus 0)
if(TARGET flm_plant_fmu AND TARGET flm_lqr_fmu AND TARGET flm_step_fmu)
  set(isolation_paper_fmus 1)
  add_dependencies(flm_isolation_tests flm_plant_fmu flm_lqr_fmu flm_step_fmu)
endif()
target_compile_definitions(flm_isolation_tests PRIVATE
  FLM_COSIM="$<TARGET_FILE:flm-cosim>"
  FLM_FIXTURE_DIR="${isolation_fixture_dir}"
  FLM_FMU_DIR="${FLM_FMU_OUTPUT_DIR}"
  FLM_PAPER_SSD="${PROJECT_SOURCE_DIR}/examples/paper/LQR_L050_nodist.ssd"
  FLM_HAVE_PAPER_FMUS=${isolation_paper_fmus})
add_dependencies(flm_isolation_tests flm-cosim flm_master_fixtures)
gtest_discover_tests(flm_isolation_tests TEST_PREFIX "isolation." PROPERTIES LABELS isolation DISCOVERY_TIMEOUT 60)
