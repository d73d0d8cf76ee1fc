# Tests mirror the layout: unit/<module>, protocol/ (every FMU), e2e/ (the master CLI).
include(GoogleTest)
# Test programs are compiled in unity batches: most of their compile time is GoogleTest's and the
# master's headers, parsed once per batch instead of once per file (the sanitizer tree's largest cost).
set(CMAKE_UNITY_BUILD ON)
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
# In a unity batch a test file is an included file, so GCC would warn about test fixtures in anonymous
# namespaces as if they were in a header.
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU>:-Wno-subobject-linkage>)
set(FLM_TEST_DIRS "" CACHE STRING "Test folders to build (empty: all of them)")
set(flm_all_test_dirs
  unit/modelDescription unit/plant unit/design unit/master unit/check unit/paper unit/study unit/sweep unit/isolation
  protocol hardening crosscheck e2e bench fuzz/regressions docs layers)
set(flm_test_dirs ${FLM_TEST_DIRS})
if(NOT flm_test_dirs)
  set(flm_test_dirs ${flm_all_test_dirs})
endif()
foreach(dir ${flm_test_dirs})
  if(NOT dir IN_LIST flm_all_test_dirs)
    message(FATAL_ERROR "FLM_TEST_DIRS: unknown test folder '${dir}' (known: ${flm_all_test_dirs})")
  endif()
  add_subdirectory(${dir})
endforeach()
