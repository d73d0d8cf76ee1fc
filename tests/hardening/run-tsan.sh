#!/usr/bin/env bash
# ThreadSanitizer stage (tests/run-all.sh --tsan): a tree that builds only the FMUs, the
# concurrency test (8 instances of each FMU in 8 threads through one dlopen handle) and the two
# protocol suites, and runs the concurrency test and the suites' test of instances in two threads
# (FMI 2.0 and 3.0, every FMU: the test harness's own shared state is checked there too).
#   bash tests/hardening/run-tsan.sh BUILD_DIR
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:-$root/build-tsan}
launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
echo "== configure (ThreadSanitizer, FLM_TEST_DIRS=hardening: it brings the protocol folder)"
(cd "$root" && cmake --preset tsan -B "$build" "${launcher[@]}")
echo "== build (the FMUs, concurrency_test, protocol_test, protocol3_test)"
cmake --build "$build" --target concurrency_test protocol_test protocol3_test -j"$(nproc)"
echo "== concurrency test under ThreadSanitizer"
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
ctest --test-dir "$build" -L concurrency --output-on-failure -j1 --timeout 600
echo "== the protocol suites' instances in two threads under ThreadSanitizer"
for suite in protocol_test protocol3_test; do
  "$build/tests/hardening/protocol/$suite" --gtest_filter='*instances_side_by_side_and_in_threads*' --gtest_brief=1
done
