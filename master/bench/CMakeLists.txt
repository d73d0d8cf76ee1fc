# `flm-cosim bench` (issue 10): the master's overhead on the null FMU (memory and CSV recording),
# peak memory of a long run, and the wall time of `flm-cosim paper`. flm_bench holds the
# measurements (also used by tests/bench); flm_bench_app is the subcommand, linked into flm-cosim.
# Neither needs Google Benchmark: the FMU-step benchmarks are the programs of tests/bench.
add_library(flm_bench STATIC
  src/null_loop.cpp
  src/long_run.cpp
  src/machine.cpp
  src/paper_timing.cpp)
target_include_directories(flm_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_bench PUBLIC flm_master PRIVATE flm_warnings)
target_compile_features(flm_bench PUBLIC cxx_std_20)

# Uses the CLI's own helpers (master/app: arguments), whose objects flm-cosim already contains.
add_library(flm_bench_app STATIC app/cmd_bench.cpp)
target_include_directories(flm_bench_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../app)
target_link_libraries(flm_bench_app PUBLIC flm_bench PRIVATE flm_warnings)
target_link_libraries(flm-cosim PRIVATE flm_bench_app)
target_compile_definitions(flm-cosim PRIVATE FLM_HAVE_BENCH)
