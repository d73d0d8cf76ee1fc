# Tests mirror the layout: unit/<module>, protocol/ (every FMU), e2e/ (the master CLI).
include(GoogleTest)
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
