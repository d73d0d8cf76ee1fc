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

# Runs gnuplot (posix_spawnp); kept apart so the metrics stay free of processes and files. The master
# library for its safe output files and the interruption registry (gnuplot children, log files).
add_library(flm_paper_figures STATIC src/figures.cpp)
target_include_directories(flm_paper_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_paper_figures PRIVATE flm_paper_metrics flm_master flm_warnings)

# Reference loops for the coupling errors (continuous-time and exact sampled-data closed loops): the only
# part of master/paper that needs the design library and the plant model.
add_library(flm_paper_reference STATIC src/reference_loops.cpp)
target_include_directories(flm_paper_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_paper_reference PUBLIC flm_paper_designs flm_plant_model PRIVATE flm_warnings)

# The paper's study on the study engine (runs, read-back and coupling errors, the files). The core
# flm_master and the engine link neither design nor model code; this library does, through
# flm_paper_reference, and only `flm-cosim paper` links it.
add_library(flm_paper_study STATIC src/study.cpp)
target_include_directories(flm_paper_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_paper_study
  PUBLIC flm_study flm_paper_metrics
  PRIVATE flm_master flm_paper_reference flm_paper_figures flm_warnings)

# `flm-cosim paper`: option handling.
add_library(flm_paper_app STATIC app/cmd_paper.cpp)
target_include_directories(flm_paper_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app/include)
target_link_libraries(flm_paper_app PUBLIC flm_cli PRIVATE flm_paper_study flm_paper_figures flm_warnings)
