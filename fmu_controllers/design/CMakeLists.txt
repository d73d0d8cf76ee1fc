# Control-design library, namespace flm::design: Riccati (Hamiltonian sign function), LQR (Eq. 4-7),
# H-infinity norm and synthesis (Eq. 9-15, Glover-Doyle central controller), zero-order hold.
# Generic linear-systems code: no FMI, no plant, no I/O; every failure is an exception.
add_library(flm_design STATIC
  src/checks.cpp
  src/hamiltonian_care.cpp
  src/lqr.cpp
  src/hinf_norm.cpp
  src/hinf_synthesis.cpp
  src/zoh.cpp)
target_include_directories(flm_design PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_design PUBLIC Eigen3::Eigen PRIVATE flm_warnings)
# One translation unit: the files share Eigen's dense decompositions (eigenvalues, Schur, SVD, LU, QR)
# and dynamic-size products, which a unity build instantiates and optimises once instead of in every file.
# Measured (CCACHE_DISABLE=1, -j1, user + sys CPU on the shared 2-core machine): the five files 314 s
# compiled apart, 168 s as one. (-O1 instead of -O3 saves about 10 %, -O2 nothing: the cost is in the
# instantiations, not the optimiser.)
# zoh.cpp stays apart: the plant FMU needs only the zero-order hold, and a static library's unity object
# would bring every design routine into its binary.
set_target_properties(flm_design PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
set_source_files_properties(src/zoh.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
