# The master: library flm_master (layers) and the flm-cosim CLI. Links neither the design library
# nor any model code: it only reads FMUs, so it can run anyone's.
add_library(flm_master STATIC
  src/errors.cpp
  src/interruption.cpp
  src/safe_output.cpp
  src/number_format.cpp
  src/xml_document.cpp
  src/fmu_archive.cpp
  src/model_description.cpp
  src/model_description_reader.cpp
  src/model_description_rules.cpp
  src/platform_binaries.cpp
  src/shared_library.cpp
  src/fmi2_library.cpp
  src/fmi3_library.cpp
  src/slave.cpp
  src/fmi3_slave.cpp
  src/slave_protocol.cpp
  src/slave_server.cpp
  src/isolated_slave.cpp
  src/input_file.cpp
  src/units.cpp
  src/value_transform.cpp
  src/system.cpp
  src/ssp_xml.cpp
  src/ssp_reader.cpp
  src/ssp_build.cpp
  src/fixed_step_algorithm.cpp
  src/input_csv.cpp
  src/observers/csv_writer.cpp
  src/observers/progress_bar.cpp)
target_include_directories(flm_master PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_master
  PUBLIC flm_fmi2_headers flm_fmi3_headers LibXml2::LibXml2 PkgConfig::LIBZIP ${CMAKE_DL_LIBS} Threads::Threads
  PRIVATE flm_warnings)
target_compile_features(flm_master PUBLIC cxx_std_20)

# flm_cli: the command-line layer (argument parsing, what run and simulate share) and the core
# subcommands run, simulate, info and slave. Every subcommand library links it.
add_library(flm_cli STATIC
  app/arguments.cpp
  app/common.cpp
  app/core_subcommands.cpp
  app/cmd_info.cpp
  app/cmd_simulate.cpp
  app/cmd_run.cpp
  app/cmd_slave.cpp
  app/system_info.cpp)
target_include_directories(flm_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app/include)
target_link_libraries(flm_cli PUBLIC flm_master PRIVATE flm_warnings)

# The subcommand libraries, each linking flm_cli and what it uses.
add_subdirectory(check)
add_subdirectory(study)
add_subdirectory(paper)
add_subdirectory(sweep)
add_subdirectory(bench)

# The executable: main.cpp only, listing the subcommands the libraries export.
add_executable(flm-cosim app/main.cpp)
target_link_libraries(flm-cosim PRIVATE
  flm_cli flm_check_app flm_paper_app flm_sweep_app flm_bench_app flm_version flm_warnings)
set_target_properties(flm-cosim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
