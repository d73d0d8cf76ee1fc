# FMI cross-check artifacts: for each FMU, the exporter's folder of the public
# cross-check layout under
#   build/crosscheck/fmus/2.0/cs/linux64/flm-fmu/<version>/<modelIdentifier>/
# with <id>.fmu (copy of build/fmus/<id>.fmu), <id>_in.csv (when the FMU has inputs),
# <id>_ref.csv (flm-cosim simulate with those inputs), <id>_ref.opt and ReadMe.txt.
# Target `crosscheck`, part of the default build: all models together take about a second.
# The per-model settings (inputs, times, step, output grid, RelTol) are in models.cmake.
# Not in sanitizer trees: the references are simulations run at build time, and the release tree
# already makes and tests them (tests/crosscheck is skipped there too).
if(NOT FLM_SANITIZE STREQUAL "")
  return()
endif()

set(FLM_CROSSCHECK_DIR ${PROJECT_BINARY_DIR}/crosscheck/fmus/2.0/cs/linux64/flm-fmu/${PROJECT_VERSION}
    CACHE INTERNAL "Exporter folder of the cross-check layout")
set_property(GLOBAL PROPERTY FLM_CROSSCHECK_MODELS "")

add_executable(flm-crosscheck-inputs make_inputs.cpp)
target_link_libraries(flm-crosscheck-inputs PRIVATE flm_warnings)
set_target_properties(flm-crosscheck-inputs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

set(flm_crosscheck_outputs "")

# flm_crosscheck_model(<modelIdentifier>
#   DESCRIPTION text  INPUTS_TEXT text  RELTOL_TEXT text
#   STOP_TIME s  STEP_SIZE s  OUTPUT_INTERVAL s  HOLD s  REL_TOL x
#   OUTPUTS var...  SIGNALS "name=expr"...)   (expr: see make_inputs.cpp; no SIGNALS: no _in.csv)
function(flm_crosscheck_model id)
  cmake_parse_arguments(PARSE_ARGV 1 X ""
    "DESCRIPTION;INPUTS_TEXT;RELTOL_TEXT;STOP_TIME;STEP_SIZE;OUTPUT_INTERVAL;HOLD;REL_TOL" "OUTPUTS;SIGNALS")
  if(NOT TARGET ${id}_fmu)
    return()
  endif()
  set(fmu ${FLM_FMU_OUTPUT_DIR}/${id}.fmu)
  set(dir ${FLM_CROSSCHECK_DIR}/${id})
  set(stage ${CMAKE_CURRENT_BINARY_DIR}/stage/${id})
  set(start 0)
  set(version ${PROJECT_VERSION})

  # _ref.opt and ReadMe.txt depend on the settings only: written at configure time, copied at build.
  file(CONFIGURE OUTPUT ${stage}/${id}_ref.opt CONTENT
"StartTime, ${start}
StopTime, ${X_STOP_TIME}
StepSize, ${X_STEP_SIZE}
RelTol, ${X_REL_TOL}
OutputIntervalLength, ${X_OUTPUT_INTERVAL}
" @ONLY)
  string(REPLACE ";" ", " output_list "${X_OUTPUTS}")
  string(REPLACE ";" "," output_variables "${X_OUTPUTS}")
  if(X_SIGNALS)
    set(input_section
"Inputs (${id}_in.csv)
  ${X_INPUTS_TEXT}
  Every input is piecewise constant: sampled every ${X_HOLD} s and held. At each change the file
  has two rows with the same time (old value, then new value), so linear interpolation between
  rows (the cross-check rule; at a repeated time the later row applies) and a zero-order hold
  (the last row at or before t) describe the same signal. All change times lie on the StepSize
  grid, so a master stepping with StepSize feeds the FMU exactly this signal.")
    set(input_option " --input-file ${id}_in.csv")
  else()
    set(input_section "Inputs
  The FMU has no inputs, so there is no ${id}_in.csv.")
    set(input_option "")
  endif()
  file(CONFIGURE OUTPUT ${stage}/ReadMe.txt CONTENT
"${id}: FMI 2.0 co-simulation FMU exported by flm-fmu ${version}, platform linux64

Model
  ${X_DESCRIPTION}
  All parameters are at their start values (modelDescription.xml).

${input_section}

Reference (${id}_ref.csv)
  Variables: ${output_list} (every output of the FMU).
  Computed by flm-cosim ${version}, the flm-fmu project's FMI 2.0 co-simulation master:
    flm-cosim simulate ${id}.fmu${input_option} --start-time ${start} --stop-time ${X_STOP_TIME}
              --step-size ${X_STEP_SIZE} --output-interval ${X_OUTPUT_INTERVAL}
              --output-variables ${output_variables}
  Fixed communication step StepSize; at each communication point the inputs are set, then the
  outputs are read, then fmi2DoStep is called. fmi2SetupExperiment is called without a tolerance
  (the FMU's own solver settings). The outputs are recorded every ${X_OUTPUT_INTERVAL} s, a coarse grid
  that keeps every CSV under 1 MB.

Options (${id}_ref.opt)
  StartTime ${start}, StopTime ${X_STOP_TIME}, StepSize ${X_STEP_SIZE} s (fixed communication step),
  RelTol ${X_REL_TOL}: ${X_RELTOL_TEXT}

Compliance checker
  The FMI Compliance Checker log that the cross-check rules (section 9.1.2) ask for is not
  produced here: the FMI Compliance Checker was not run on this FMU. It was checked by the
  project's own tests instead (the FMI 2.0 call-sequence and argument suite on the unzipped
  artifact, XSD validation of modelDescription.xml, and a replay of these files through a
  loader independent of flm-cosim, tests/crosscheck).

Produced by
  Tool flm-fmu ${version} (FMUs and the flm-cosim master), platform linux64
  (${CMAKE_SYSTEM_NAME} ${CMAKE_SYSTEM_PROCESSOR}, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}).
" @ONLY)

  set(outputs ${dir}/${id}.fmu ${dir}/${id}_ref.csv ${dir}/${id}_ref.opt ${dir}/ReadMe.txt)
  set(input_commands "")
  set(input_args "")
  if(X_SIGNALS)
    list(APPEND outputs ${dir}/${id}_in.csv)
    set(signal_args "")
    foreach(s ${X_SIGNALS})
      list(APPEND signal_args --signal "${s}")
    endforeach()
    set(input_commands COMMAND $<TARGET_FILE:flm-crosscheck-inputs> --output ${dir}/${id}_in.csv
        --start ${start} --stop ${X_STOP_TIME} --hold ${X_HOLD} ${signal_args})
    set(input_args --input-file ${dir}/${id}_in.csv)
  endif()
  add_custom_command(OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${dir}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
    ${input_commands}
    COMMAND $<TARGET_FILE:flm-cosim> simulate ${fmu} ${input_args} --start-time ${start}
            --stop-time ${X_STOP_TIME} --step-size ${X_STEP_SIZE} --output-interval ${X_OUTPUT_INTERVAL}
            --output-variables ${output_variables} --output-file ${stage}/${id}_raw.csv
    COMMAND ${CMAKE_COMMAND} -DRAW=${stage}/${id}_raw.csv -DOUTPUT=${dir}/${id}_ref.csv
            -P ${CMAKE_CURRENT_SOURCE_DIR}/quote_header.cmake
    COMMAND ${CMAKE_COMMAND} -E copy ${fmu} ${stage}/${id}_ref.opt ${stage}/ReadMe.txt ${dir}/
    DEPENDS flm-cosim flm-crosscheck-inputs ${id}_fmu ${fmu} ${stage}/${id}_ref.opt ${stage}/ReadMe.txt
            ${CMAKE_CURRENT_SOURCE_DIR}/quote_header.cmake
    COMMENT "Cross-check files for ${id}"
    VERBATIM)
  set(flm_crosscheck_outputs ${flm_crosscheck_outputs} ${outputs} PARENT_SCOPE)
  set_property(GLOBAL APPEND PROPERTY FLM_CROSSCHECK_MODELS ${id})
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/models.cmake)

add_custom_target(crosscheck ALL DEPENDS ${flm_crosscheck_outputs})
