# What `cmake --install` puts where (GNUInstallDirs), and the Debian package made from it by CPack:
#   bin/flm-cosim
#   share/flm-fmu/fmus/<id>.fmu          the FMUs (FLM_INSTALL_FMU_DIR: this tree's, or the
#                                        distribution build's build-dist/fmus with win64 binaries)
#   share/flm-fmu/paper/                 the paper's systems (<run_id>.ssp) and paper_values.csv,
#                                        found by `flm-cosim paper` relative to its executable
#   share/doc/flm-fmu/                   README, CHANGELOG, LICENSE, docs/, third-party notices
# `cpack -G DEB` (examples/build-dist.sh runs it) writes build-dist/flm-fmu_<version>_amd64.deb.
include(GNUInstallDirs)

set(FLM_INSTALL_FMU_DIR "${FLM_FMU_OUTPUT_DIR}" CACHE PATH
    "Folder whose <id>.fmu files are installed (default: this tree's build/fmus)")

install(TARGETS flm-cosim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

get_property(flm_fmus GLOBAL PROPERTY FLM_FMUS)
foreach(id ${flm_fmus})
  install(FILES ${FLM_INSTALL_FMU_DIR}/${id}.fmu DESTINATION ${CMAKE_INSTALL_DATADIR}/flm-fmu/fmus)
endforeach()

install(DIRECTORY ${FLM_PAPER_SSP_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/flm-fmu/paper
        FILES_MATCHING PATTERN "*.ssp" PATTERN "paper_values.csv" PATTERN "stage" EXCLUDE
        PATTERN "CMakeFiles" EXCLUDE PATTERN "golden_run" EXCLUDE)

install(FILES README.md CHANGELOG.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)

# The Debian package.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME flm-fmu)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "flm-fmu")
set(CPACK_PACKAGE_CONTACT "flm-fmu developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Flexible-link manipulator study as FMI co-simulation FMUs, with the flm-cosim master")
set(CPACK_PACKAGE_DESCRIPTION
    "The plant and controllers of a flexible-link manipulator study (LQR and PD/H-infinity control)
as FMI co-simulation FMUs for linux64 and win64, and flm-cosim, a small master that runs FMUs and
SSP systems, the paper's study, parameter sweeps and a compliance checker.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT) # flm-fmu_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Depends of flm-cosim from its shared libraries (dpkg-shlibdeps, package dpkg-dev).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Figures of `flm-cosim paper` (it runs without them when gnuplot is missing: --no-figures).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS gnuplot-nox)
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_SOURCE_DIR}/build-dist)
set(CPACK_PACKAGE_CHECKSUM SHA256)
include(CPack)
