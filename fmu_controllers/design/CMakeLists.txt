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
