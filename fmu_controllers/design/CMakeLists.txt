# Control-design library, namespace flm::design: Riccati (Hamiltonian sign function), LQR (Eq. 4-7),
# H-infinity norm and synthesis (Eq. 9-15, Glover-Doyle central controller), the paper's designs.
# No FMI, no I/O; every failure is an exception.
add_library(flm_design STATIC
  src/checks.cpp
  src/hamiltonian_care.cpp
  src/lqr.cpp
  src/hinf_norm.cpp
  src/hinf_synthesis.cpp
  src/flm_designs.cpp)
set_target_properties(flm_design PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(flm_design PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flm_design PUBLIC Eigen3::Eigen flm_plant_model PRIVATE flm_warnings)
