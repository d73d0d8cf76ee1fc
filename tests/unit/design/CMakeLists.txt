# Unit tests of flm::design (STYLE.md 6.7): Riccati, LQR, H-infinity norm and synthesis, zero-order hold,
# and the paper's designs (flm_paper_designs, which some of the generic tests also use as test cases).
add_executable(flm_design_tests
  test_support.hpp
  step_response.hpp
  hamiltonian_care_test.cpp
  lqr_test.cpp
  hinf_norm_test.cpp
  hinf_synthesis_test.cpp
  zoh_test.cpp
  flm_designs_test.cpp)
target_link_libraries(flm_design_tests PRIVATE flm_paper_designs GTest::gtest_main flm_warnings)
gtest_discover_tests(flm_design_tests TEST_PREFIX "design." PROPERTIES LABELS unit)
