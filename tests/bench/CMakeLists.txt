# Benchmarks. Tests (label bench, light, never timed): the bench's null FMU (master/bench/null_fmu, part of
# the main build) passes `flm-cosim check`, `flm-cosim bench` runs with tiny sizes and prints its table,
# and the peak memory of a null-FMU run is constant in run length. Google Benchmark programs (fmu_step_bench): only in a
# release-like tree without sanitizers (FLM_BUILD_BENCHMARKS=ON, FLM_SANITIZE empty).
# `bash tests/bench/run.sh` builds and runs everything and prints one summary.
set(null_fmu "${PROJECT_BINARY_DIR}/bench/null_fmu.fmu")
if(FLM_SANITIZE STREQUAL "")
  set(sanitized 0)
else()
  set(sanitized 1)
endif()

add_executable(flm_bench_tests bench_test.cpp)
target_link_libraries(flm_bench_tests PRIVATE flm_bench GTest::gtest_main flm_warnings)
target_compile_definitions(flm_bench_tests PRIVATE
  FLM_COSIM="$<TARGET_FILE:flm-cosim>"
  FLM_NULL_FMU="${null_fmu}"
  FLM_BENCH_SANITIZED=${sanitized}
  FLM_BENCH_WORK="${CMAKE_CURRENT_BINARY_DIR}/work")
add_dependencies(flm_bench_tests flm-cosim flm_bench_null)
# The small paper timing needs the generated systems and every FMU; in a sanitizer tree it is left to
# tests/e2e/paper (which runs the paper there anyway), so that these tests stay light to build.
if(TARGET flm_paper_ssp AND FLM_SANITIZE STREQUAL "")
  target_compile_definitions(flm_bench_tests PRIVATE FLM_BENCH_HAVE_PAPER=1)
  add_dependencies(flm_bench_tests flm_paper_ssp)
else()
  target_compile_definitions(flm_bench_tests PRIVATE FLM_BENCH_HAVE_PAPER=0)
endif()
gtest_discover_tests(flm_bench_tests TEST_PREFIX "bench." PROPERTIES LABELS bench TIMEOUT 300 DISCOVERY_TIMEOUT 60)

if(FLM_BUILD_BENCHMARKS AND FLM_SANITIZE STREQUAL "" AND TARGET flm_test_harness)
  add_executable(fmu_step_bench fmu_step_bench.cpp)
  target_link_libraries(fmu_step_bench PRIVATE flm_test_harness benchmark::benchmark flm_warnings)
  foreach(id flm_plant flm_lqr flm_pd flm_hinf_paper flm_pd_hinf flm_hinf_designed flm_step)
    if(TARGET ${id}_fmu)
      add_dependencies(fmu_step_bench ${id}_fmu)
    endif()
  endforeach()
endif()
