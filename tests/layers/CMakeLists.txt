# Checks of the project's structure (label layers).
# The target graph is one-way (check_layers.cmake says which edges are forbidden): one test reads the
# graph of this source tree (a scratch configure with --graphviz, with this tree's compilers and
# shared folder); one feeds a known-bad graph to the same rules, which must name each forbidden edge
# and nothing else.
add_test(NAME layers.target_graph
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DSCRATCH_DIR=${CMAKE_CURRENT_BINARY_DIR}/graph
                 -DC_COMPILER=${CMAKE_C_COMPILER} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DSHARED_DIR=${FLM_SHARED_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
add_test(NAME layers.rules_catch_a_bad_graph
         COMMAND ${CMAKE_COMMAND} -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake
                 -DDOT_FILE=${CMAKE_CURRENT_SOURCE_DIR}/bad_graph.dot
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/self_test.cmake)

# Every test of this tree is named after its folder (<prefix>.<test>) and labelled. The prefix of a
# folder of tests/CMakeLists.txt's list is its last component (unit/plant: plant.), but fuzz. for
# the fuzz regressions; the folders they add (e2e/paper, ...) share their prefix.
set(prefixes)
foreach(dir ${flm_all_test_dirs})
  if(dir STREQUAL "fuzz/regressions")
    list(APPEND prefixes fuzz)
  else()
    cmake_path(GET dir FILENAME prefix)
    list(APPEND prefixes ${prefix})
  endif()
endforeach()
string(REPLACE ";" "," prefixes "${prefixes}")
add_test(NAME layers.test_names
         COMMAND ${CMAKE_COMMAND} -DCTEST=${CMAKE_CTEST_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DPREFIXES=${prefixes} -P ${CMAKE_CURRENT_SOURCE_DIR}/test_names.cmake)

# Scripts with pipefail never end a pipeline with a reader that stops early (check_pipefail.sh says
# why); the second test feeds the rule a known-bad script, whose three bad lines it must name.
add_test(NAME layers.scripts_pipefail
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_pipefail.sh --tree ${PROJECT_SOURCE_DIR})
add_test(NAME layers.pipefail_rule_catches_early_readers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipefail_self_test.sh)
set_tests_properties(layers.target_graph layers.rules_catch_a_bad_graph layers.test_names
                     layers.scripts_pipefail layers.pipefail_rule_catches_early_readers
                     PROPERTIES LABELS layers TIMEOUT 300)
