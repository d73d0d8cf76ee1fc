# Tests mirror the layout: unit/<module>, protocol/ (every FMU), e2e/ (the master CLI).
include(GoogleTest)
foreach(dir unit/modelDescription unit/plant unit/design unit/master unit/paper protocol e2e)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
