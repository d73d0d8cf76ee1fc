# Docs kept in sync with the code: docs/variables.md against the FMUs' describe tools
# (modelDescription/cmake/flm_docs_variables.cmake).
get_property(parts_file GLOBAL PROPERTY FLM_DOCS_VARIABLES_PARTS)
if(NOT parts_file)
  message(FATAL_ERROR "tests/docs: flm_add_docs_variables() has not run (top-level CMakeLists.txt)")
endif()

# The committed file equals what the describe tools write now.
add_test(NAME docs.variables
  COMMAND ${CMAKE_COMMAND} -DMODE=check -DPARTS_FILE=${parts_file}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/variables.md -DREFERENCE=${PROJECT_SOURCE_DIR}/docs/variables.md
          -P ${FLM_DOCS_VARIABLES_SCRIPT})

# The check can fail: a stale copy (one line changed, a line removed, a line added) is refused with
# the first differing line named.
add_test(NAME docs.variables_stale_copy_is_refused
  COMMAND ${CMAKE_COMMAND} -DSCRIPT=${FLM_DOCS_VARIABLES_SCRIPT} -DPARTS_FILE=${parts_file}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/stale -P ${CMAKE_CURRENT_SOURCE_DIR}/stale_variables_test.cmake)

set_tests_properties(docs.variables docs.variables_stale_copy_is_refused PROPERTIES LABELS docs)
