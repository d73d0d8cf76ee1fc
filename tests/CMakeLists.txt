# Tests mirror the layout: unit/<module>, protocol/ (every FMU), e2e/ (the master CLI).
include(GoogleTest)
set(FLM_TEST_DIRS "unit/modelDescription;unit/plant;unit/design;unit/master;unit/check;unit/paper;protocol;e2e"
    CACHE STRING "Test folders to build (all by default)")
foreach(dir ${FLM_TEST_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
