# Parameter sweeps: `flm-cosim sweep` and `flm-cosim merge`.
# flm_sweep: the definition (grid, samples, shards), the checks against the system, sweep.csv (rows,
# their rules, a row-by-row reader) and the manifest, merge, and the streaming run on the study engine.
# flm_sweep_app: the two subcommands (option handling only).
add_library(flm_sweep STATIC
  src/sweep_definition.cpp
  src/sweep_plan.cpp
  src/sweep_table.cpp
  src/sweep_reader.cpp
  src/manifest.cpp
  src/merge.cpp
  src/sweep_run.cpp)
target_include_directories(flm_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_sweep PUBLIC flm_study flm_master flm_paper_metrics PRIVATE flm_warnings)

add_library(flm_sweep_app STATIC app/cmd_sweep.cpp app/cmd_merge.cpp)
target_include_directories(flm_sweep_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app/include)
target_link_libraries(flm_sweep_app PUBLIC flm_cli PRIVATE flm_sweep flm_warnings)
