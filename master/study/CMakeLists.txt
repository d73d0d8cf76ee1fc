# The study engine shared by `flm-cosim paper` and `flm-cosim sweep`: one run of a system with its
# metrics (run_scenario, bounded memory through sample_store), the batch runner (thread pool, results in
# order through a bounded reorder buffer, interruption), system loading with FMUs shared by content, and
# the files a study writes. On the master's layers and the paper's metrics library; no design or model
# code (the paper's reference loops stay in flm_paper_reference, linked by the paper subcommand only).
add_library(flm_study STATIC
  src/files.cpp
  src/sample_store.cpp
  src/scenario.cpp
  src/system_loader.cpp)
target_include_directories(flm_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_study PUBLIC flm_master flm_paper_metrics Threads::Threads PRIVATE flm_warnings)
