flm_add_fmu(NAME flm_test_lag SOURCES test_lag.cpp PROTOCOL T=0.25 u=0.5)
