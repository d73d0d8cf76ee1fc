# Unit tests of the FMU framework (STYLE 6.2, 6.7): the FMI 2.0 rule table, the XML writers (FMI 2.0
# and 3.0), the GUID, the FMU-state byte format, the real flm_test_lag artifacts, and the C ABI of
# the FMI 2.0 and FMI 3.0 headers.
set(md_schema "${FLM_SHARED_DIR}/fmi2-schema/fmi2ModelDescription.xsd")
set(md_schema3 "${FLM_SHARED_DIR}/fmi3-schema/fmi3ModelDescription.xsd")
set(md_test_lag_so "${PROJECT_BINARY_DIR}/fmu_staging/flm_test_lag/binaries/linux64/flm_test_lag.so")

foreach(name rules guid state_io number_format file_uri indexed_variables)
  add_executable(md_${name}_test ${name}_test.cpp)
  target_link_libraries(md_${name}_test PRIVATE flm_fmu_core GTest::gtest_main flm_warnings)
  gtest_discover_tests(md_${name}_test TEST_PREFIX "modelDescription." PROPERTIES LABELS unit)
endforeach()

add_executable(md_xml_writer_test xml_writer_test.cpp)
target_compile_definitions(md_xml_writer_test PRIVATE FLM_FMI2_SCHEMA="${md_schema}")
target_link_libraries(md_xml_writer_test PRIVATE flm_fmu_xml LibXml2::LibXml2 GTest::gtest_main flm_warnings)
gtest_discover_tests(md_xml_writer_test TEST_PREFIX "modelDescription." PROPERTIES LABELS unit)
add_executable(md_fmi3_xml_writer_test fmi3_xml_writer_test.cpp)
target_compile_definitions(md_fmi3_xml_writer_test PRIVATE FLM_FMI3_SCHEMA="${md_schema3}")
target_link_libraries(md_fmi3_xml_writer_test PRIVATE flm_fmu_xml LibXml2::LibXml2 GTest::gtest_main flm_warnings)
gtest_discover_tests(md_fmi3_xml_writer_test TEST_PREFIX "modelDescription." PROPERTIES LABELS unit)

add_executable(md_documentation_writer_test documentation_writer_test.cpp)
target_link_libraries(md_documentation_writer_test PRIVATE flm_fmu_xml GTest::gtest_main flm_warnings)
gtest_discover_tests(md_documentation_writer_test TEST_PREFIX "modelDescription." PROPERTIES LABELS unit)
add_executable(md_variables_markdown_test variables_markdown_test.cpp)
target_link_libraries(md_variables_markdown_test PRIVATE flm_fmu_xml GTest::gtest_main flm_warnings)
gtest_discover_tests(md_variables_markdown_test TEST_PREFIX "modelDescription." PROPERTIES LABELS unit)

# The artifact test links the model's object code, so it compares the zip with the very table
# that produced it, and needs the packaged FMU and the describe tool to exist.
# flm_add_fmu names the model's OBJECT library <id>_objects (formerly <id>_model).
if(TARGET flm_test_lag_objects)
  set(md_test_lag_objects flm_test_lag_objects)
elseif(TARGET flm_test_lag_model)
  set(md_test_lag_objects flm_test_lag_model)
else()
  message(FATAL_ERROR "tests/unit/modelDescription: no object library of flm_test_lag "
                      "(flm_test_lag_objects or flm_test_lag_model) from flm_add_fmu")
endif()
add_executable(md_artifact_test artifact_test.cpp)
target_compile_definitions(md_artifact_test PRIVATE
  FLM_TEST_LAG_FMU="${FLM_FMU_OUTPUT_DIR}/flm_test_lag.fmu"
  FLM_TEST_LAG_FMU3="${FLM_FMU_OUTPUT_DIR}/fmi3/flm_test_lag.fmu"
  FLM_FMI3_SCHEMA="${md_schema3}"
  FLM_TEST_LAG_SO="${md_test_lag_so}"
  FLM_TEST_LAG_DESCRIBE="$<TARGET_FILE:flm_test_lag_describe>"
  FLM_FMI2_SCHEMA="${md_schema}"
  FLM_PROJECT_VERSION="${PROJECT_VERSION}")
target_link_libraries(md_artifact_test PRIVATE ${md_test_lag_objects} flm_fmu_core PkgConfig::LIBZIP LibXml2::LibXml2
                      GTest::gtest_main flm_warnings)
add_dependencies(md_artifact_test flm_test_lag_fmu flm_test_lag_fmu3 flm_test_lag_describe)
gtest_discover_tests(md_artifact_test TEST_PREFIX "modelDescription." PROPERTIES LABELS unit)

# abi_test.c is C99 on purpose (what a C importer compiles); flm_warnings supplies
# -Wall -Wextra -Wpedantic (and -Werror outside the sanitizer tree, as for every target).
add_executable(md_abi_test abi_test.c)
set_target_properties(md_abi_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_definitions(md_abi_test PRIVATE FLM_TEST_LAG_SO="${md_test_lag_so}")
target_link_libraries(md_abi_test PRIVATE flm_fmi2_headers flm_warnings ${CMAKE_DL_LIBS})
add_dependencies(md_abi_test flm_test_lag)
add_test(NAME modelDescription.md_abi_test COMMAND md_abi_test)
set_tests_properties(modelDescription.md_abi_test PROPERTIES LABELS unit)
add_executable(md_abi3_test abi3_test.c)
set_target_properties(md_abi3_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_definitions(md_abi3_test PRIVATE FLM_TEST_LAG_SO="${md_test_lag_so}")
target_link_libraries(md_abi3_test PRIVATE flm_fmi3_headers flm_warnings ${CMAKE_DL_LIBS})
add_dependencies(md_abi3_test flm_test_lag)
add_test(NAME modelDescription.md_abi3_test COMMAND md_abi3_test)
set_tests_properties(modelDescription.md_abi3_test PROPERTIES LABELS unit)
