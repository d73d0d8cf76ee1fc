# Paper comparison: metrics of Sec. 6 (Eq. 17-19, shared/paper/NOTES.md), the paper's printed values of
# Tables 3-19, and gnuplot figures. Added by master/CMakeLists.txt (add_subdirectory(paper)).
add_library(flm_paper_metrics STATIC
  src/csv.cpp
  src/metrics.cpp
  src/metrics_csv.cpp
  src/paper_values.cpp
  src/run_metrics.cpp)
target_include_directories(flm_paper_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_paper_metrics PRIVATE flm_warnings)

# Runs gnuplot (posix_spawnp); kept apart so the metrics stay free of processes and files.
add_library(flm_paper_figures STATIC src/figures.cpp)
target_include_directories(flm_paper_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_paper_figures PRIVATE flm_paper_metrics flm_warnings)
