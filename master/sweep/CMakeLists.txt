# Parameter sweeps: `flm-cosim sweep` and `flm-cosim merge`.
# flm_sweep: the definition (grid, samples, shards), sweep.csv and manifest, merge, and one run on the
# master's layers with the paper's metrics. flm_sweep_app: the two subcommands.
add_library(flm_sweep STATIC
  src/sweep_definition.cpp
  src/sweep_table.cpp
  src/manifest.cpp
  src/merge.cpp
  src/runner.cpp)
target_include_directories(flm_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_sweep PUBLIC flm_master flm_paper_metrics PRIVATE flm_warnings)

add_library(flm_sweep_app STATIC app/cmd_sweep.cpp app/cmd_merge.cpp)
target_include_directories(flm_sweep_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app/include)
target_link_libraries(flm_sweep_app PUBLIC flm_cli PRIVATE flm_sweep flm_warnings)
