# flm-cosim on FMI 3.0 FMUs (labels e2e, and fmi3 from the folder that adds this one): info, simulate, run, --isolate, check and paper --fmi 3
# on build/fmus/fmi3, mixed FMI 2.0 / 3.0 systems, and the foreign-style C fixture stair_stop3 (an
# FMI 3.0 model that asks to stop), zipped here like the FMI 2.0 fixtures.
add_library(fixture_stair_stop3 MODULE stair_stop3/stair_stop3.c)
set_target_properties(fixture_stair_stop3 PROPERTIES PREFIX "" OUTPUT_NAME stair_stop3 C_STANDARD 99
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/lib)
target_link_libraries(fixture_stair_stop3 PRIVATE flm_fmi3_headers flm_warnings)
set(stage ${CMAKE_CURRENT_BINARY_DIR}/stage/stair_stop3)
set(stair_fmu ${CMAKE_CURRENT_BINARY_DIR}/out/stair_stop3.fmu)
add_custom_command(OUTPUT ${stair_fmu}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/binaries/x86_64-linux ${CMAKE_CURRENT_BINARY_DIR}/out
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/stair_stop3/modelDescription.xml ${stage}/modelDescription.xml
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:fixture_stair_stop3> ${stage}/binaries/x86_64-linux/stair_stop3.so
  COMMAND ${CMAKE_COMMAND} -E rm -f ${stair_fmu}
  COMMAND ${CMAKE_COMMAND} -E chdir ${stage} ${CMAKE_COMMAND} -E tar cf ${stair_fmu} --format=zip modelDescription.xml binaries
  DEPENDS fixture_stair_stop3 ${CMAKE_CURRENT_SOURCE_DIR}/stair_stop3/modelDescription.xml
  COMMENT "Zipping fixture stair_stop3.fmu (FMI 3.0)"
  VERBATIM)
add_custom_target(flm_fmi3_fixtures DEPENDS ${stair_fmu})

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
