# The paper's 24 runs as SSP archives, generated from one template at build time:
#   build/examples/paper/<run_id>.ssp  (SystemStructure.ssd + resources/{flm_step,<controller>,flm_plant}.fmu)
#   build/examples/paper/fmi3/<run_id>.ssp  (the same with the FMI 3.0 FMUs)
# plus a copy of paper_values.csv next to them; `flm-cosim paper` finds both relative to itself
# (bin/../examples/paper) and runs exactly these files.
set(FLM_PAPER_CONTROLLERS "LQR=flm_lqr;PD=flm_pd;PD-Hinf=flm_pd_hinf;Hinf-designed=flm_hinf_designed")
set(FLM_PAPER_LENGTHS "050=0.50;075=0.75;100=1.00")
set(template ${CMAKE_CURRENT_SOURCE_DIR}/paper_run.ssd.in)
set(script ${CMAKE_CURRENT_SOURCE_DIR}/make_paper_ssp.cmake)
set(FLM_PAPER_SSP_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "Folder of the paper's generated .ssp files")

# The same 24 systems on the FMI 3.0 twins of the FMUs (build/fmus/fmi3/): build/examples/paper/fmi3/
# <run_id>.ssp, run by `flm-cosim paper --fmi 3`.
set(outputs)
foreach(fmi 2 3)
  if(fmi EQUAL 3)
    set(ssp_dir ${CMAKE_CURRENT_BINARY_DIR}/fmi3)
    set(fmu_dir ${FLM_FMU_OUTPUT_DIR}/fmi3)
    set(target_suffix _fmu3)
  else()
    set(ssp_dir ${CMAKE_CURRENT_BINARY_DIR})
    set(fmu_dir ${FLM_FMU_OUTPUT_DIR})
    set(target_suffix _fmu)
  endif()
foreach(pair ${FLM_PAPER_CONTROLLERS})
  string(REPLACE "=" ";" pair "${pair}")
  list(GET pair 0 controller)
  list(GET pair 1 controller_fmu)
  foreach(len ${FLM_PAPER_LENGTHS})
    string(REPLACE "=" ";" len "${len}")
    list(GET len 0 tag)
    list(GET len 1 L_m)
    foreach(dist 0 1)
      if(dist)
        set(run_id ${controller}_L${tag}_dist)
      else()
        set(run_id ${controller}_L${tag}_nodist)
      endif()
      set(ssp ${ssp_dir}/${run_id}.ssp)
      add_custom_command(OUTPUT ${ssp}
        COMMAND ${CMAKE_COMMAND} -DRUN_ID=${run_id} -DCONTROLLER=${controller} -DCONTROLLER_FMU=${controller_fmu}
                -DL_M=${L_m} -DDIST=${dist} -DTEMPLATE=${template} -DFMU_DIR=${fmu_dir}
                -DSTAGE=${CMAKE_CURRENT_BINARY_DIR}/stage/fmi${fmi}/${run_id} -DOUTPUT=${ssp} -P ${script}
        DEPENDS ${template} ${script} flm_step${target_suffix} ${controller_fmu}${target_suffix}
                flm_plant${target_suffix} ${fmu_dir}/flm_step.fmu ${fmu_dir}/${controller_fmu}.fmu
                ${fmu_dir}/flm_plant.fmu
        COMMENT "Generating paper run ${run_id}.ssp (FMI ${fmi}.0)"
        VERBATIM)
      list(APPEND outputs ${ssp})
    endforeach()
  endforeach()
endforeach()
endforeach()
set(values ${CMAKE_CURRENT_BINARY_DIR}/paper_values.csv)
add_custom_command(OUTPUT ${values}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/paper_values.csv ${values}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/paper_values.csv
  COMMENT "Copying paper_values.csv")
add_custom_target(flm_paper_ssp ALL DEPENDS ${outputs} ${values})

# Golden metrics.csv (tests/e2e/paper compares every row with it): regenerated ONLY by this explicit
# target, never by a test:  cmake --build build --target paper_golden_update
if(TARGET flm-cosim)
  add_custom_target(paper_golden_update
    COMMAND $<TARGET_FILE:flm-cosim> paper --jobs 2 --no-figures --out ${CMAKE_CURRENT_BINARY_DIR}/golden_run
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_BINARY_DIR}/golden_run/metrics.csv
            ${CMAKE_CURRENT_SOURCE_DIR}/golden/metrics.csv
    DEPENDS flm-cosim flm_paper_ssp
    COMMENT "Regenerating examples/paper/golden/metrics.csv from a full flm-cosim paper run"
    VERBATIM)
endif()
