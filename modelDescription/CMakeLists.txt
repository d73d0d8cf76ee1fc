# The FMU framework: FMI 2.0 and 3.0 headers, the variable table, the fmi2 and fmi3 entry points
# (one binary serves both), and the build-time generator of both modelDescription.xml files. It
# knows nothing of Eigen or SUNDIALS.

# The FMI 2.0 headers alone (ours, written from the standard): what an importer such as the master
# needs, without the framework's own headers.
add_library(flm_fmi2_headers INTERFACE)
target_include_directories(flm_fmi2_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/fmi2/include)
# The FMI 3.0 headers alone, likewise (ours, written from the standard).
add_library(flm_fmi3_headers INTERFACE)
target_include_directories(flm_fmi3_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/fmi3/include)

add_library(flm_fmu_core STATIC
  src/variable.cpp src/rules.cpp src/variable_table.cpp src/model.cpp src/state_io.cpp
  src/number_format.cpp src/units.cpp src/guid.cpp src/instance.cpp src/file_uri.cpp)
target_include_directories(flm_fmu_core PUBLIC include PRIVATE src)
target_link_libraries(flm_fmu_core PUBLIC flm_fmi2_headers PRIVATE flm_warnings)

add_library(flm_fmu_entry OBJECT src/fmi2_entry_points.cpp src/fmi3_entry_points.cpp)
target_include_directories(flm_fmu_entry PRIVATE src)
target_link_libraries(flm_fmu_entry PRIVATE flm_fmu_core flm_fmi2_headers flm_fmi3_headers flm_warnings)

set_target_properties(flm_fmu_core flm_fmu_entry PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# The host side: the XML writers, the describe tool's main (compiled once, linked with each model by
# flm_add_fmu) and the XSD check. The distribution trees build only the binaries (FLM_FMU_BINARIES_ONLY).
if(NOT FLM_FMU_BINARIES_ONLY)
  add_library(flm_fmu_xml STATIC xml/xml_out.cpp xml/common_elements.cpp xml/model_description_writer.cpp
              xml/fmi3_model_description_writer.cpp xml/documentation_writer.cpp)
  target_include_directories(flm_fmu_xml PUBLIC xml)
  target_link_libraries(flm_fmu_xml PUBLIC flm_fmu_core LibXml2::LibXml2 PRIVATE flm_warnings)

  add_library(flm_describe_main OBJECT tools/flm_describe.cpp)
  target_link_libraries(flm_describe_main PRIVATE flm_fmu_xml flm_warnings)

  add_executable(flm_xsd_validate tools/flm_xsd_validate.cpp)
  target_link_libraries(flm_xsd_validate PRIVATE LibXml2::LibXml2 flm_warnings)
endif()

include(cmake/flm_fmi3_package.cmake)
include(cmake/flm_add_fmu.cmake)
include(cmake/flm_docs_variables.cmake)
add_subdirectory(test_lag)
