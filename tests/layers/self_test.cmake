# The layer rules on a known-bad graph (bad_graph.dot): check_layers.cmake must fail and report
# exactly the forbidden dependencies below, one line each, and none of the allowed ones (the paper
# subcommand's reference loops, the paper's designs on the plant model, the plant model on the
# design library's zero-order hold).
# Usage: cmake -DCHECK=check_layers.cmake -DDOT_FILE=bad_graph.dot -P self_test.cmake
cmake_minimum_required(VERSION 3.25)
set(expected
  "flm_master reaches flm_plant_model"
  "flm_master reaches flm_design"
  "flm_sweep reaches flm_plant_model"
  "flm_sweep reaches flm_design"
  "flm_study reaches flm_paper_reference"
  "flm_design reaches flm_fmi2_headers"
  "flm_paper_designs reaches SUNDIALS::cvode_static"
  "flm_paper_designs reaches flm_fmi2_headers"
  "flm_plant_model reaches SUNDIALS::cvode_static"
  "flm_plant_model reaches flm_fmi2_headers"
  "flm_fmu_core reaches Eigen3::Eigen"
  "library flm_sweep_app links the executable flm-cosim")

execute_process(COMMAND ${CMAKE_COMMAND} -DDOT_FILE=${DOT_FILE} -P ${CHECK}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
message("${out}")
if(rc EQUAL 0)
  message(FATAL_ERROR "check_layers.cmake passed ${DOT_FILE}, which has forbidden edges")
endif()
string(REPLACE "\n" ";" lines "${out}")
set(found)
foreach(line IN LISTS lines)
  if(line MATCHES "^ *([^ ]+ reaches [^ ]+): ")
    list(APPEND found "${CMAKE_MATCH_1}")
  elseif(line MATCHES "^ *(library [^ ]+ links the executable [^ ]+)$")
    list(APPEND found "${CMAKE_MATCH_1}")
  endif()
endforeach()
set(missing ${expected})
list(REMOVE_ITEM missing ${found})
set(unexpected ${found})
list(REMOVE_ITEM unexpected ${expected})
if(missing OR unexpected)
  list(JOIN missing "\n  " missing)
  list(JOIN unexpected "\n  " unexpected)
  message(FATAL_ERROR "the rules on ${DOT_FILE}:\nnot reported:\n  ${missing}\nreported but allowed:\n  ${unexpected}")
endif()
list(LENGTH found n)
message(STATUS "the rules report each of the ${n} forbidden dependencies of ${DOT_FILE}, and nothing else")
