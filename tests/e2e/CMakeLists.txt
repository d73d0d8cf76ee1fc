# End-to-end tests of flm-cosim subcommands that live in their own libraries (label e2e).
# (tests/e2e/master is added by tests/unit/master/CMakeLists.txt, with the fixtures it needs.)
add_subdirectory(paper)
# 200,000 variables through info, simulate and check.
add_subdirectory(large_model)
# examples/sweep/run-length-sweep.sh on three lengths.
add_subdirectory(sweep_example)
