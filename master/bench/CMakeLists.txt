# `flm-cosim bench`: the master's overhead on the null FMU (memory and CSV recording),
# peak memory of a long run, the load time of a large modelDescription.xml, and the wall time of
# `flm-cosim paper`. flm_bench holds the
# measurements (also used by tests/bench); flm_bench_app is the subcommand.
# Neither needs Google Benchmark: the FMU-step benchmarks are the programs of tests/bench.
add_library(flm_bench STATIC
  src/null_loop.cpp
  src/csv_rows.cpp
  src/dahlquist_yardstick.cpp
  src/long_run.cpp
  src/machine.cpp
  src/paper_timing.cpp
  src/model_load.cpp
  src/system_build.cpp)
target_include_directories(flm_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_bench PUBLIC flm_master PRIVATE flm_warnings)
target_compile_features(flm_bench PUBLIC cxx_std_20)

add_library(flm_bench_app STATIC app/cmd_bench.cpp)
target_include_directories(flm_bench_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app/include)
target_link_libraries(flm_bench_app PUBLIC flm_cli PRIVATE flm_bench flm_warnings)

# The yardstick's plain C importer (dahlquist_yardstick.hpp): flm-dahlquist-loop next to flm-cosim.
add_executable(flm-dahlquist-loop c_loop/dahlquist_loop.c)
set_target_properties(flm-dahlquist-loop PROPERTIES C_STANDARD 99 RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(flm-dahlquist-loop PRIVATE flm_fmi2_headers ${CMAKE_DL_LIBS} flm_warnings)
