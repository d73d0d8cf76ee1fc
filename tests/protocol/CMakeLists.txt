# One suite over every FMU that flm_add_fmu made: ctest runs it once per FMU (protocol.<id>).
get_property(fmus GLOBAL PROPERTY FLM_FMUS)
set(list_content "")
foreach(id ${fmus})
  get_property(hints GLOBAL PROPERTY FLM_FMU_PROTOCOL_${id})
  string(REPLACE ";" " " hints "${hints}")
  string(APPEND list_content "${id} ${FLM_FMU_OUTPUT_DIR}/${id}.fmu ${hints}\n")
endforeach()
set(list_file ${CMAKE_CURRENT_BINARY_DIR}/protocol_fmus.txt)
file(GENERATE OUTPUT ${list_file} CONTENT "${list_content}")

add_executable(protocol_test protocol_test.cpp fmu_harness.cpp)
target_link_libraries(protocol_test PRIVATE flm_fmi2_headers GTest::gtest_main LibXml2::LibXml2 PkgConfig::LIBZIP
                      Threads::Threads ${CMAKE_DL_LIBS} flm_warnings)
target_compile_definitions(protocol_test PRIVATE FLM_PROTOCOL_FMU_LIST="${list_file}"
                           FLM_SHARED_DIR="${FLM_SHARED_DIR}")
if(NOT FLM_SANITIZE STREQUAL "")
  target_compile_definitions(protocol_test PRIVATE FLM_PROTOCOL_NODELETE)
endif()
foreach(id ${fmus})
  add_dependencies(protocol_test ${id}_fmu)
  add_test(NAME protocol.${id} COMMAND protocol_test --gtest_filter=*/${id})
  set_tests_properties(protocol.${id} PROPERTIES LABELS protocol)
  if(FLM_SANITIZE STREQUAL "")
    add_test(NAME binary.${id} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_binary.sh
             ${PROJECT_BINARY_DIR}/fmu_staging/${id}/binaries/linux64/${id}.so)
    set_tests_properties(binary.${id} PROPERTIES LABELS protocol)
  endif()
endforeach()
