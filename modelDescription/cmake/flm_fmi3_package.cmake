# flm_fmi3_package(NAME <modelIdentifier> DESCRIBE <describe tool target> DOCUMENTATION <index.html>
#                  [NOTICES <files...> NOTICE_NAMES <names...>] [FILES <archive path> <source file> ...])
#
# The FMI 3.0 co-simulation twin of an FMU that flm_add_fmu builds, from the same model and the
# same binary (it exports the fmi2* and the fmi3* functions):
#   build/fmus/fmi3/<NAME>.fmu = modelDescription.xml (FMI 3.0) + binaries/x86_64-linux/<NAME>.so
#                                + documentation/index.html + documentation/licenses/<NOTICE_NAMES>
#                                [+ FILES]
# The XML comes from the describe tool (--fmi3-xml) and is validated against the official FMI 3.0
# XSD when FLM_SHARED_DIR has it. The licences are those of the FMI 2.0 archive; FILES adds entries.

# Zips `FILES` (pairs of archive path and source file) into OUTPUT with fixed times and no extra
# fields, so that two builds give the same bytes (Info-ZIP; libzip's ZIP_CHECKCONS accepts it).
function(flm_zip_fmu)
  cmake_parse_arguments(Z "" "OUTPUT;STAGE;COMMENT" "FILES;DEPENDS" ${ARGN})
  set(entries "")
  set(copies "")
  list(LENGTH Z_FILES n)
  math(EXPR last "${n} - 1")
  foreach(i RANGE 0 ${last} 2)
    math(EXPR j "${i} + 1")
    list(GET Z_FILES ${i} entry)
    list(GET Z_FILES ${j} source)
    list(APPEND entries ${entry})
    get_filename_component(folder ${Z_STAGE}/${entry} DIRECTORY)
    list(APPEND copies COMMAND ${CMAKE_COMMAND} -E make_directory ${folder}
                       COMMAND ${CMAKE_COMMAND} -E copy ${source} ${Z_STAGE}/${entry})
  endforeach()
  get_filename_component(out_dir ${Z_OUTPUT} DIRECTORY)
  add_custom_command(OUTPUT ${Z_OUTPUT}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${Z_STAGE}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${Z_STAGE} ${out_dir}
    ${copies}
    COMMAND ${CMAKE_COMMAND} -E chdir ${Z_STAGE} touch -d @946684800 ${entries}
    COMMAND ${CMAKE_COMMAND} -E rm -f ${Z_OUTPUT}
    COMMAND ${CMAKE_COMMAND} -E chdir ${Z_STAGE} env TZ=UTC zip -X -D -q ${Z_OUTPUT} ${entries}
    DEPENDS ${Z_DEPENDS}
    COMMENT "${Z_COMMENT}")
endfunction()

function(flm_fmi3_package)
  cmake_parse_arguments(F "" "NAME;DESCRIBE;DOCUMENTATION" "NOTICES;NOTICE_NAMES;FILES" ${ARGN})
  set(id ${F_NAME})
  set(xml ${PROJECT_BINARY_DIR}/fmu_staging/fmi3/${id}/modelDescription.xml)
  get_filename_component(xml_dir ${xml} DIRECTORY)
  set(validate "")
  set(schema ${FLM_SHARED_DIR}/fmi3-schema/fmi3ModelDescription.xsd)
  if(EXISTS ${schema})
    set(validate COMMAND flm_xsd_validate ${schema} ${xml})
  endif()
  add_custom_command(OUTPUT ${xml}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${xml_dir}
    COMMAND ${F_DESCRIBE} --fmi3-xml ${xml} --model-identifier ${id} --version ${PROJECT_VERSION}
    ${validate}
    DEPENDS ${F_DESCRIBE} flm_xsd_validate
    COMMENT "Generating the FMI 3.0 modelDescription.xml for ${id}")

  set(licenses "")
  foreach(file name IN ZIP_LISTS F_NOTICES F_NOTICE_NAMES)
    list(APPEND licenses documentation/licenses/${name} ${file})
  endforeach()
  set(fmu ${FLM_FMU_OUTPUT_DIR}/fmi3/${id}.fmu)
  flm_zip_fmu(OUTPUT ${fmu} STAGE ${PROJECT_BINARY_DIR}/fmu_pack/fmi3/${id}
    FILES modelDescription.xml ${xml}
          binaries/x86_64-linux/${id}.so $<TARGET_FILE:${id}>
          documentation/index.html ${F_DOCUMENTATION}
          ${licenses}
          ${F_FILES}
    DEPENDS ${id} ${xml} ${F_DOCUMENTATION} ${F_NOTICES}
    COMMENT "Packaging fmi3/${id}.fmu")
  add_custom_target(${id}_fmu3 ALL DEPENDS ${fmu})
  if(TARGET flm_fmus)
    add_dependencies(flm_fmus ${id}_fmu3)
  endif()
endfunction()
