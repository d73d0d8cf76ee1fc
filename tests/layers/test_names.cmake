# Every test of a build tree is named <folder>.<rest>, where <folder> is the prefix of the test folder
# that registers it (tests/README.md lists them), and does not change from one build to the next,
# and carries at least one label: one piece runs with `ctest -R '^<folder>\.'`, every test with its
# `-L` label.
# Usage: cmake -DCTEST=ctest -DBUILD_DIR=<tree> -DPREFIXES=<p1,p2,...> -P test_names.cmake
cmake_minimum_required(VERSION 3.25)
string(REPLACE "," ";" prefixes "${PREFIXES}")
list(JOIN prefixes "|" alternatives)

# -N lists without running; -LE . keeps only the tests that have no label at all.
foreach(what all unlabelled)
  if(what STREQUAL "all")
    set(args -N)
  else()
    set(args -N -LE .)
  endif()
  execute_process(COMMAND ${CTEST} --test-dir ${BUILD_DIR} ${args}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ctest ${args} in ${BUILD_DIR} failed (${rc}):\n${out}${err}")
  endif()
  string(REPLACE ";" "\\;" out "${out}")
  string(REPLACE "\n" ";" lines "${out}")
  set(${what})
  foreach(line IN LISTS lines)
    if(line MATCHES "^ *Test +#[0-9]+: (.*)$")
      list(APPEND ${what} "${CMAKE_MATCH_1}")
    endif()
  endforeach()
endforeach()

list(LENGTH all n)
if(n EQUAL 0)
  message(FATAL_ERROR "ctest -N in ${BUILD_DIR} lists no test")
endif()
set(failures)
set(not_built 0)
foreach(name IN LISTS all)
  if(name MATCHES "_NOT_BUILT$")
    # GoogleTest's stand-in for a test program that is not built yet: its names are unknown.
    math(EXPR not_built "${not_built} + 1")
  elseif(NOT name MATCHES "^(${alternatives})\\.[^ ]")
    list(APPEND failures "no folder prefix: ${name}")
  elseif(name MATCHES "GetParam\\(\\) = [0-9]+-byte object")
    # A parameter GoogleTest can only dump as bytes (addresses, padding): the name changes with
    # every build, so `ctest -R <name>` and --rerun-failed miss it. Give its type a PrintTo.
    list(APPEND failures "name changes with every build (no PrintTo for the parameter): ${name}")
  endif()
endforeach()
foreach(name IN LISTS unlabelled)
  if(NOT name MATCHES "_NOT_BUILT$")
    list(APPEND failures "no label: ${name}")
  endif()
endforeach()
if(failures)
  list(JOIN failures "\n  " text)
  list(JOIN prefixes ", " known)
  message(FATAL_ERROR "test names in ${BUILD_DIR} (known folder prefixes: ${known}):\n  ${text}")
endif()
if(not_built GREATER 0)
  message(STATUS "${not_built} test programs are not built; their tests are not listed")
endif()
message(STATUS "${n} tests, each named <folder>.<test> and labelled")
