# cmake -DSCRIPT=<assemble_variables_md.cmake> -DPARTS_FILE=<file> -DWORK=<dir> -P stale_variables_test.cmake
#
# Regression test of the docs.variables check: it must refuse a docs/variables.md that differs from
# the generated one and name the first differing line. The committed file itself may be stale (that is
# docs.variables' job), so the reference here is freshly generated, then damaged in three ways.

cmake_minimum_required(VERSION 3.25)

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(fresh ${WORK}/fresh.md)
execute_process(COMMAND ${CMAKE_COMMAND} -DMODE=write -DPARTS_FILE=${PARTS_FILE} -DOUTPUT=${fresh} -P ${SCRIPT}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "generating ${fresh} failed: ${err}")
endif()
file(READ ${fresh} text)

# check(<name> <content> <expected line> <expected fragment>): the check fails on <content>, names the
# line and says how to regenerate; an unchanged copy passes (so a failure is the damage, not the set-up).
function(check name content line fragment)
  set(ref ${WORK}/${name}.md)
  file(WRITE ${ref} "${content}")
  execute_process(COMMAND ${CMAKE_COMMAND} -DMODE=check -DPARTS_FILE=${PARTS_FILE} -DOUTPUT=${WORK}/out.md
                          -DREFERENCE=${ref} -P ${SCRIPT}
                  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${name}: the check accepted a stale file")
  endif()
  foreach(expected "first difference at line ${line}" "${fragment}"
          "run cmake --build build --target docs_variables")
    string(FIND "${err}" "${expected}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${name}: the message does not say '${expected}':\n${err}")
    endif()
  endforeach()
endfunction()

execute_process(COMMAND ${CMAKE_COMMAND} -DMODE=check -DPARTS_FILE=${PARTS_FILE} -DOUTPUT=${WORK}/out.md
                        -DREFERENCE=${fresh} -P ${SCRIPT}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the check refused a freshly generated file:\n${err}")
endif()

# A changed value in line 3.
string(FIND "${text}" "\n" l1)
math(EXPR after1 "${l1} + 1")
string(SUBSTRING "${text}" ${after1} -1 rest)
string(FIND "${rest}" "\n" l2)
math(EXPR after2 "${after1} + ${l2} + 1")
string(SUBSTRING "${text}" 0 ${after2} head)
string(SUBSTRING "${text}" ${after2} -1 tail)
check(changed_line "${head}a stale line\n${tail}" 3 "- committed: a stale line")
# The last line missing (a section added to the model but not to the docs).
string(REGEX REPLACE "[^\n]*\n$" "" shorter "${text}")
string(REGEX MATCHALL "\n" newlines "${text}")
list(LENGTH newlines count)
math(EXPR one_more "${count} + 1")
check(missing_last_line "${shorter}" ${count} "- committed: (end of file)")
# An extra line at the end (a variable removed from the model but not from the docs).
check(extra_line "${text}| `removed` |\n" ${one_more} "+ generated: (end of file)")
file(REMOVE_RECURSE ${WORK})
