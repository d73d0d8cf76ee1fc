# cmake -DMODE=write|check -DPARTS_FILE=<file> -DOUTPUT=<file> [-DREFERENCE=<file>] -P assemble_variables_md.cmake
#
# Assembles docs/variables.md: a fixed header, then each FMU's section (the <id>.md its describe tool
# wrote), in the order PARTS_FILE lists them. MODE=write writes OUTPUT. MODE=check writes OUTPUT too
# (in the build tree) and fails, naming the first differing line, when REFERENCE (the committed
# docs/variables.md) is not the same text.

cmake_minimum_required(VERSION 3.25)

foreach(var MODE PARTS_FILE OUTPUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "assemble_variables_md.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT MODE STREQUAL "write" AND NOT MODE STREQUAL "check")
  message(FATAL_ERROR "assemble_variables_md.cmake: MODE must be write or check, not '${MODE}'")
endif()

set(text [=[
# Variables of every FMU

Generated, do not edit: each section is written by the FMU's describe tool (`flm_describe
--markdown`) from the model's compiled variable table, the same source as its modelDescription.xml
and its documentation/index.html. After changing a model, run
`cmake --build build --target docs_variables`; the `docs.variables` test (label `docs`) fails while
this file is out of date.

Columns as in modelDescription.xml: `start` is given where the XML has one; `min` and `max` where the
variable declares them. Indexed families (`A_k[i,j]`, `B_k[i]`, ...) are 1-based.
]=])

file(STRINGS ${PARTS_FILE} parts)
if(NOT parts)
  message(FATAL_ERROR "${PARTS_FILE}: no FMU sections listed")
endif()
foreach(part IN LISTS parts)
  if(NOT EXISTS ${part})
    message(FATAL_ERROR "${part} is missing: build the FMUs first (cmake --build build)")
  endif()
  file(READ ${part} section)
  string(APPEND text "\n${section}")
endforeach()
file(WRITE ${OUTPUT} "${text}")

if(MODE STREQUAL "write")
  return()
endif()

if(NOT DEFINED REFERENCE)
  message(FATAL_ERROR "assemble_variables_md.cmake: MODE=check needs -DREFERENCE=...")
endif()
if(NOT EXISTS ${REFERENCE})
  message(FATAL_ERROR "${REFERENCE} is missing; run cmake --build build --target docs_variables")
endif()
file(READ ${REFERENCE} committed)
if(committed STREQUAL text)
  return()
endif()

# The first line that differs (the texts are walked as strings: a list of lines would split at the
# semicolons the descriptions contain).
set(eof "(end of file)")
# next_line(<text variable> <line variable>): takes the first line off the text; (end of file) when
# nothing is left.
function(next_line text_var line_var)
  set(t "${${text_var}}")
  if(t STREQUAL "")
    set(${line_var} "${eof}" PARENT_SCOPE)
    return()
  endif()
  string(FIND "${t}" "\n" i)
  if(i EQUAL -1)
    set(${line_var} "${t}" PARENT_SCOPE)
    set(${text_var} "" PARENT_SCOPE)
    return()
  endif()
  string(SUBSTRING "${t}" 0 ${i} l)
  math(EXPR i "${i} + 1")
  string(SUBSTRING "${t}" ${i} -1 t)
  set(${line_var} "${l}" PARENT_SCOPE)
  set(${text_var} "${t}" PARENT_SCOPE)
endfunction()

set(line 1)
set(a "${committed}")
set(b "${text}")
while(TRUE)
  next_line(a la)
  next_line(b lb)
  if(NOT la STREQUAL lb)
    break()
  endif()
  if(la STREQUAL eof)
    set(la "(the texts differ only in a final newline)")
    break()
  endif()
  math(EXPR line "${line} + 1")
endwhile()
# NOTICE prints the report as it is (FATAL_ERROR would re-wrap its lines).
message(NOTICE "${REFERENCE} is out of date: first difference at line ${line}\n"
               "- committed: ${la}\n"
               "+ generated: ${lb}\n"
               "(the generated file is ${OUTPUT})\n"
               "run cmake --build build --target docs_variables")
message(FATAL_ERROR "docs/variables.md is out of date")
