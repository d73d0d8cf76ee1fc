# Parameter sweeps (issue 10): `flm-cosim sweep` and `flm-cosim merge`. Added by master/CMakeLists.txt.
# flm_sweep: the definition (grid, samples, shards), sweep.csv and manifest, merge, and one run on the
# master's layers with the paper's metrics. flm_sweep_app: the two subcommands, linked into flm-cosim.
add_library(flm_sweep STATIC
  src/sweep_definition.cpp
  src/sweep_table.cpp
  src/manifest.cpp
  src/merge.cpp
  src/runner.cpp)
target_include_directories(flm_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_sweep PUBLIC flm_master flm_paper_metrics PRIVATE flm_warnings)

# Uses the CLI's own helpers (master/app: arguments, common), whose objects flm-cosim already contains.
add_library(flm_sweep_app STATIC app/cmd_sweep.cpp app/cmd_merge.cpp)
target_include_directories(flm_sweep_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../app)
target_link_libraries(flm_sweep_app PUBLIC flm_sweep PRIVATE flm_warnings)
target_link_libraries(flm-cosim PRIVATE flm_sweep_app)
target_compile_definitions(flm-cosim PRIVATE FLM_HAVE_SWEEP)
