# `flm-cosim bench`: a table of measurements (cmd_bench.cpp): the master's overhead on the null FMU
# (memory and CSV recording), peak memory of a long run, the load time of a large modelDescription.xml,
# the build time of a large system, the CSV writer alone, simulate against a plain C loop, sweep
# throughput and memory, and the wall time of `flm-cosim paper`. flm_bench holds the measurements (also
# used by tests/bench); flm_bench_app is the subcommand. Neither needs Google Benchmark: the FMU-step
# benchmarks are the programs of tests/bench.
add_library(flm_bench STATIC
  src/null_loop.cpp
  src/csv_rows.cpp
  src/dahlquist_yardstick.cpp
  src/long_run.cpp
  src/machine.cpp
  src/model_load.cpp
  src/system_build.cpp
  src/child_process.cpp
  src/sweep_bench.cpp)
target_include_directories(flm_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_bench PUBLIC flm_master PRIVATE flm_warnings)
target_compile_features(flm_bench PUBLIC cxx_std_20)

add_library(flm_bench_app STATIC app/cmd_bench.cpp)
target_include_directories(flm_bench_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app/include)
target_link_libraries(flm_bench_app PUBLIC flm_cli PRIVATE flm_bench flm_study flm_warnings)

# The bench's own null FMU (null_fmu/: raw C and a hand-written modelDescription.xml, outside the flm-fmu
# framework like other people's FMUs), part of the main build so that `flm-cosim bench` needs no test
# fixture: ${PROJECT_BINARY_DIR}/bench/null_fmu.fmu, installed as share/flm-fmu/bench/null_fmu.fmu.
add_library(flm_bench_null_fmu MODULE null_fmu/null_fmu.c null_fmu/refused_optional.c)
set_target_properties(flm_bench_null_fmu PROPERTIES PREFIX "" OUTPUT_NAME null_fmu C_STANDARD 99
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/null_fmu_lib)
target_include_directories(flm_bench_null_fmu PRIVATE ${PROJECT_SOURCE_DIR}/modelDescription/fmi2/include/fmi2)
target_link_libraries(flm_bench_null_fmu PRIVATE flm_warnings)
include(GNUInstallDirs)
set(FLM_BENCH_NULL_FMU ${PROJECT_BINARY_DIR}/bench/null_fmu.fmu)
set(stage ${CMAKE_CURRENT_BINARY_DIR}/null_fmu_stage)
add_custom_command(OUTPUT ${FLM_BENCH_NULL_FMU}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/binaries/linux64 ${PROJECT_BINARY_DIR}/bench
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/null_fmu/modelDescription.xml ${stage}/
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:flm_bench_null_fmu> ${stage}/binaries/linux64/null_fmu.so
  COMMAND ${CMAKE_COMMAND} -E rm -f ${FLM_BENCH_NULL_FMU}
  COMMAND ${CMAKE_COMMAND} -E chdir ${stage} ${CMAKE_COMMAND} -E tar cf ${FLM_BENCH_NULL_FMU} --format=zip
          modelDescription.xml binaries
  DEPENDS flm_bench_null_fmu ${CMAKE_CURRENT_SOURCE_DIR}/null_fmu/modelDescription.xml
  COMMENT "Zipping the bench's null_fmu.fmu"
  VERBATIM)
add_custom_target(flm_bench_null ALL DEPENDS ${FLM_BENCH_NULL_FMU})
add_dependencies(flm_bench_app flm_bench_null)
install(FILES ${FLM_BENCH_NULL_FMU} DESTINATION ${CMAKE_INSTALL_DATADIR}/flm-fmu/bench)

# The yardstick's plain C importer (dahlquist_yardstick.hpp): flm-dahlquist-loop next to flm-cosim.
add_executable(flm-dahlquist-loop c_loop/dahlquist_loop.c)
set_target_properties(flm-dahlquist-loop PROPERTIES C_STANDARD 99 RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(flm-dahlquist-loop PRIVATE flm_fmi2_headers ${CMAKE_DL_LIBS} flm_warnings)
