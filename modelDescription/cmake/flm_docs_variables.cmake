# docs/variables.md: the variable table of every FMU of the tree, assembled from the <id>.md that each
# FMU's describe tool writes (flm_add_fmu) -- the same source as its modelDescription.xml.
#
#   cmake --build build --target docs_variables   rewrites docs/variables.md in the source tree;
#   the docs.variables test (tests/docs) assembles into the build tree and fails while they differ.
#
# Call flm_add_docs_variables() once every flm_add_fmu() has run.

set(FLM_DOCS_VARIABLES_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/assemble_variables_md.cmake CACHE INTERNAL
    "The script that assembles docs/variables.md")

function(flm_add_docs_variables)
  get_property(fmus GLOBAL PROPERTY FLM_FMUS)
  get_property(parts GLOBAL PROPERTY FLM_FMU_MARKDOWN)
  # The part files, one path a line, in the order the FMUs were added (a list argument on a command
  # line would be split at its semicolons).
  set(parts_file ${PROJECT_BINARY_DIR}/docs/variables.parts)
  string(REPLACE ";" "\n" lines "${parts}")
  file(WRITE ${parts_file} "${lines}\n")
  set_property(GLOBAL PROPERTY FLM_DOCS_VARIABLES_PARTS ${parts_file})

  set(fmu_targets "")
  foreach(id IN LISTS fmus)
    list(APPEND fmu_targets ${id}_fmu)
  endforeach()
  add_custom_target(docs_variables
    COMMAND ${CMAKE_COMMAND} -DMODE=write -DPARTS_FILE=${parts_file}
            -DOUTPUT=${PROJECT_SOURCE_DIR}/docs/variables.md -P ${FLM_DOCS_VARIABLES_SCRIPT}
    COMMENT "Writing docs/variables.md from the FMUs' variable tables"
    VERBATIM)
  add_dependencies(docs_variables ${fmu_targets})
endfunction()
