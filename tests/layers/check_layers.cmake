# The layers of flm-fmu depend one way. This script configures the project in a scratch folder with
# `cmake --graphviz`, reads the target graph and fails on a forbidden edge, direct or transitive:
#   - the master (every flm_master*, flm_cli*, flm_check*, flm_sweep*, flm_bench*, flm_study*,
#     flm_paper* target but the paper's designs and reference loops, and the flm-cosim executable)
#     reaches no model or design code, except through flm_paper_reference, the paper subcommand's
#     exact reference loops; no master library but the paper subcommand's reaches those loops
#     (the study engine flm_study in particular);
#   - the design library has no FMI, no solver and no plant model; the paper's designs (which
#     use the plant model) and the plant model have no FMI and no SUNDIALS;
#   - the FMU framework knows nothing of Eigen, SUNDIALS, libxml2 or the master;
#   - no library links an executable.
# Usage: cmake -DSOURCE_DIR=... -DSCRATCH_DIR=... [-DC_COMPILER=... -DCXX_COMPILER=... -DSHARED_DIR=...]
#              -P check_layers.cmake
#        cmake -DDOT_FILE=existing.dot -P check_layers.cmake
cmake_minimum_required(VERSION 3.25)

if(NOT DOT_FILE)
  file(REMOVE_RECURSE ${SCRATCH_DIR})
  file(MAKE_DIRECTORY ${SCRATCH_DIR})
  # One graph file, no per-target files.
  file(WRITE ${SCRATCH_DIR}/CMakeGraphVizOptions.cmake
       "set(GRAPHVIZ_GENERATE_PER_TARGET FALSE)\nset(GRAPHVIZ_GENERATE_DEPENDERS FALSE)\n")
  set(DOT_FILE ${SCRATCH_DIR}/targets.dot)
  # The calling tree's compilers and shared folder, so that the scratch configure finds what it did.
  set(args)
  if(C_COMPILER)
    list(APPEND args -DCMAKE_C_COMPILER=${C_COMPILER})
  endif()
  if(CXX_COMPILER)
    list(APPEND args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
  endif()
  if(SHARED_DIR)
    list(APPEND args -DFLM_SHARED_DIR=${SHARED_DIR})
  endif()
  execute_process(
    COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${SCRATCH_DIR} -G Ninja -DFLM_BUILD_TESTS=ON ${args}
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
# forbid(<from regex> <reached regex> <why> [CUT targets...]): every target matching <from regex>
# (test programs aside: the rules are about the product's layers) must not reach a target matching
# <reached regex>, directly or through others, except through the CUT targets.
function(forbid from_regex to_regex why)
  set(cut ${ARGN})
  foreach(t IN LISTS targets)
    if(t MATCHES "${from_regex}" AND NOT t MATCHES "_tests?$" AND NOT t IN_LIST cut)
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

# Model and design code: the plant model and its solver, the design libraries, the Table 1
# variables, the FMU framework and every FMU's object library.
set(model_code "^(flm_plant_model|flm_cvode|flm_table1_variables|flm_controller_common|flm_fmu_core|flm_fmu_entry|flm_fmu_xml|flm_describe_main|flm_design|flm_paper_designs|.*_objects)$")
# The master: the executable, its core library, the command-line helpers, every subcommand library
# and the study engine (the paper's own design libraries are design code, not master).
set(master "^(flm-cosim|flm_(master|cli|check|sweep|bench|study|paper)[a-z_0-9]*)$")
set(not_master "^flm_paper_(designs|reference)$")
set(fmi "^(flm_fmi[0-9]_headers|flm_fmu_core|flm_fmu_entry|flm_fmu_xml|flm_describe_main|flm_table1_variables|flm_controller_common|.*_objects|LibXml2::LibXml2)$")
set(solver "^(flm_cvode|SUNDIALS::.*)$")

set(master_libs)
foreach(t IN LISTS targets)
  if(t MATCHES "${master}" AND NOT t MATCHES "${not_master}")
    list(APPEND master_libs ${t})
  endif()
endforeach()
list(JOIN master_libs "|" master_alt)
if(master_alt)
  # Only the paper subcommand reaches model code, and only through its exact reference loops.
  forbid("^(${master_alt})$" "${model_code}"
         "the master links no model or design code (only flm_paper_reference may)" flm_paper_reference)
  # The reference loops belong to the paper subcommand: no core, study-engine or other subcommand
  # library takes them in.
  forbid("^(${master_alt})$" "^flm_paper_reference$"
         "only the paper subcommand (flm_paper_study, flm_paper_app, flm-cosim) uses the reference loops"
         flm_paper_study flm_paper_app flm-cosim)
endif()
forbid("^flm_design$" "^(flm_plant_model|flm_paper_designs|flm_master)$|${fmi}|${solver}"
       "the design library has no FMI, no plant model, no solver and no master")
forbid("^flm_paper_designs$" "^flm_master$|${fmi}|${solver}"
       "the paper's designs have no FMI, no solver and no master")
forbid("^flm_plant_model$" "^flm_master$|${fmi}|${solver}"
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
