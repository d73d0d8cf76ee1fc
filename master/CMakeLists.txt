# The master: library flm_master (layers) and the flm-cosim CLI. Links neither the design library
# nor any model code: it only reads FMUs, so it can run anyone's.
add_library(flm_master STATIC
  src/errors.cpp
  src/number_format.cpp
  src/xml_document.cpp
  src/fmu_archive.cpp
  src/model_description.cpp
  src/fmi2_library.cpp
  src/slave.cpp
  src/slave_protocol.cpp
  src/slave_server.cpp
  src/isolated_slave.cpp
  src/system.cpp
  src/ssp_reader.cpp
  src/fixed_step_algorithm.cpp
  src/input_csv.cpp
  src/observers/csv_writer.cpp
  src/observers/progress_bar.cpp)
target_include_directories(flm_master PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/modelDescription/include)
target_link_libraries(flm_master
  PUBLIC LibXml2::LibXml2 PkgConfig::LIBZIP ${CMAKE_DL_LIBS} Threads::Threads
  PRIVATE flm_warnings)
target_compile_features(flm_master PUBLIC cxx_std_20)

add_executable(flm-cosim
  app/main.cpp
  app/subcommands.cpp
  app/arguments.cpp
  app/common.cpp
  app/cmd_info.cpp
  app/cmd_simulate.cpp
  app/cmd_run.cpp
  app/cmd_slave.cpp)
target_link_libraries(flm-cosim PRIVATE flm_master flm_warnings)
set_target_properties(flm-cosim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_definitions(flm-cosim PRIVATE FLM_HAVE_SLAVE) # --isolate's child (app/cmd_slave.cpp)

# Subcommands in their own libraries; each links itself into flm-cosim and defines FLM_HAVE_<NAME>.
foreach(sub check paper sweep bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
