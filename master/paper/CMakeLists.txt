# Paper comparison: metrics of Sec. 6 (Eq. 17-19, docs/paper-notes.md), the paper's printed values of
# Tables 3-19, and gnuplot figures.
add_library(flm_paper_metrics STATIC
  src/csv.cpp
  src/metrics.cpp
  src/metrics_csv.cpp
  src/paper_values.cpp
  src/run_metrics.cpp
  src/scenarios.cpp
  src/report.cpp)
target_include_directories(flm_paper_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_paper_metrics PRIVATE flm_warnings)

# Runs gnuplot (posix_spawnp); kept apart so the metrics stay free of processes and files.
add_library(flm_paper_figures STATIC src/figures.cpp)
target_include_directories(flm_paper_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_paper_figures PRIVATE flm_paper_metrics flm_warnings)

# Reference loops for the coupling errors (continuous-time and exact sampled-data closed loops): the only
# part of master/paper that needs the design library and the plant model.
add_library(flm_paper_reference STATIC src/reference_loops.cpp)
target_include_directories(flm_paper_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_paper_reference PUBLIC flm_paper_designs flm_plant_model PRIVATE flm_warnings)

# `flm-cosim paper`. The core flm_master links neither design nor model code; this library does,
# through flm_paper_reference.
add_library(flm_paper_app STATIC app/cmd_paper.cpp)
target_include_directories(flm_paper_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app/include)
target_link_libraries(flm_paper_app
  PUBLIC flm_cli
  PRIVATE flm_master flm_paper_reference flm_paper_metrics flm_paper_figures flm_warnings)
