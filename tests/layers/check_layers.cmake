# The layers of flm-fmu depend one way. This script configures the project in a scratch folder with
# `cmake --graphviz`, reads the target graph and fails on a forbidden edge, direct or transitive:
#   - the master (every flm_master*, flm_cli*, flm_check*, flm_sweep*, flm_bench*, flm_study*,
#     flm_paper* target and the flm-cosim executable) reaches no model or design code, except
#     through flm_paper_reference, the paper subcommand's exact reference loops;
#   - the design library has no FMI and no plant model; the plant model has no FMI and no SUNDIALS;
#     the FMU framework knows nothing of Eigen, SUNDIALS or the master;
#   - no library links an executable.
# Usage: cmake -DSOURCE_DIR=... -DSCRATCH_DIR=... [-DDOT_FILE=existing.dot] -P check_layers.cmake
cmake_minimum_required(VERSION 3.25)

if(NOT DOT_FILE)
  file(REMOVE_RECURSE ${SCRATCH_DIR})
  file(MAKE_DIRECTORY ${SCRATCH_DIR})
  # One graph file, no per-target files.
  file(WRITE ${SCRATCH_DIR}/CMakeGraphVizOptions.cmake
       "set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)\nset(GRAPHVIZ_GENERATE_DEPENDERS FALSE)\n")
  set(DOT_FILE ${SCRATCH_DIR}/targets.dot)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${SCRATCH_DIR} -G Ninja -DFLM_BUILD_TESTS=ON
            --graphviz=${DOT_FILE}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configuring ${SOURCE_DIR} for the target graph failed:\n${out}")
  endif()
endif()

file(STRINGS ${DOT_FILE} lines)
set(targets)
foreach(line IN LISTS lines)
  if(line MATCHES "^ *\"(node[0-9]+)\" \\[ label = \"([^\"]+)\", shape = ([a-z]+)")
    set(name_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
    set(shape_${CMAKE_MATCH_2} "${CMAKE_MATCH_3}")
    list(APPEND targets "${CMAKE_MATCH_2}")
  endif()
endforeach()
foreach(line IN LISTS lines)
  if(line MATCHES "^ *\"(node[0-9]+)\" -> \"(node[0-9]+)\"")
    set(from "${name_${CMAKE_MATCH_1}}")
    set(to "${name_${CMAKE_MATCH_2}}")
    list(APPEND edges_${from} "${to}")
  endif()
endforeach()
list(LENGTH targets n)
if(n LESS 20)
  message(FATAL_ERROR "${DOT_FILE}: only ${n} targets read; the graph format changed?")
endif()

# Everything `start` reaches, not passing through the targets in `cut`: reach_<start>.
function(reach start cut result)
  set(seen)
  set(todo ${start})
  while(todo)
    list(POP_FRONT todo t)
    foreach(next IN LISTS edges_${t})
      if(NOT next IN_LIST seen AND NOT next IN_LIST cut)
        list(APPEND seen ${next})
        list(APPEND todo ${next})
      endif()
    endforeach()
  endwhile()
  set(${result} ${seen} PARENT_SCOPE)
endfunction()

set(failures)
# forbid(<targets matching regex> <reached targets matching regex> <why> [CUT targets...])
function(forbid from_regex to_regex why)
  set(cut ${ARGN})
  foreach(t IN LISTS targets)
    if(t MATCHES "${from_regex}" AND NOT t IN_LIST cut)
      reach(${t} "${cut}" reached)
      foreach(r IN LISTS reached)
        if(r MATCHES "${to_regex}")
          list(APPEND failures "${t} reaches ${r}: ${why}")
        endif()
      endforeach()
    endif()
  endforeach()
  set(failures ${failures} PARENT_SCOPE)
endfunction()

set(model_code "^(flm_plant_model|flm_cvode|flm_controller_common|flm_fmu_core|flm_fmu_entry|flm_fmu_xml|flm_design|flm_paper_designs|.*_objects)$")
set(master "^(flm-cosim|flm_(master|cli|check|sweep|bench|study|paper)[a-z_0-9]*)$")
forbid("${master}" "${model_code}"
       "the master links no model or design code (only flm_paper_reference may)" flm_paper_reference)
forbid("^flm_design$" "^(flm_plant_model|flm_fmu_core|flm_fmu_entry|flm_master|SUNDIALS::.*)$"
       "the design library has no FMI, no plant model and no solver")
forbid("^flm_plant_model$" "^(flm_fmu_core|flm_fmu_entry|flm_master|SUNDIALS::.*)$"
       "the plant model has no FMI and no SUNDIALS")
forbid("^flm_fmu_(core|entry)$" "^(Eigen3::Eigen|SUNDIALS::.*|LibXml2::LibXml2|flm_master|flm_plant_model|flm_design)$"
       "the FMU framework knows nothing of Eigen, SUNDIALS, libxml2 or the master")
# (An executable's edges to executables are build-order dependencies, e.g. a test that runs
# flm-cosim; a library must never need one.)
foreach(t IN LISTS targets)
  if(NOT "${shape_${t}}" STREQUAL "egg")
    foreach(next IN LISTS edges_${t})
      if("${shape_${next}}" STREQUAL "egg")
        list(APPEND failures "library ${t} links the executable ${next}")
      endif()
    endforeach()
  endif()
endforeach()

if(failures)
  list(JOIN failures "\n  " text)
  message(FATAL_ERROR "forbidden dependencies in the target graph (${DOT_FILE}):\n  ${text}")
endif()
message(STATUS "target graph: ${n} targets, every layer rule holds")
