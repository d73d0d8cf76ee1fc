# Plant unit tests (STYLE 6.7): Eq. (3) numbers, the exact held-input solver, the CVODE wrapper, and
# both solvers at the ends of every admitted range against an independent long-double solution.
foreach(name state_space exact_hold cvode_integrator plant_accuracy)
  add_executable(plant_${name}_test ${name}_test.cpp)
  target_link_libraries(plant_${name}_test PRIVATE flm_cvode flm_design GTest::gtest_main flm_warnings)
  gtest_discover_tests(plant_${name}_test TEST_PREFIX "plant." PROPERTIES LABELS unit)
endforeach()

# Benchmarks stay out of ctest and of the sanitizer tree (STYLE 6.8).
if(FLM_BUILD_BENCHMARKS AND FLM_SANITIZE STREQUAL "")
  add_executable(bench_cvode bench_cvode.cpp)
  target_link_libraries(bench_cvode PRIVATE flm_cvode benchmark::benchmark_main flm_warnings)
  target_include_directories(bench_cvode PRIVATE ${PROJECT_SOURCE_DIR}/tests/bench) # paper_loops.hpp
  # One deterministic 5 s run for callgrind (fmu_plant/README.md, "CVODE's cost").
  add_executable(cvode_profile cvode_profile.cpp)
  target_link_libraries(cvode_profile PRIVATE flm_cvode flm_warnings)
  target_include_directories(cvode_profile PRIVATE ${PROJECT_SOURCE_DIR}/tests/bench)
endif()
