#!/usr/bin/env bash
# ThreadSanitizer stage (tests/run-all.sh --tsan): a tree that builds only the FMUs and the
# concurrency test (8 instances of each FMU in 8 threads through one dlopen handle), then runs it.
#   bash tests/hardening/run-tsan.sh BUILD_DIR
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:-$root/build-tsan}
launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
echo "== configure (ThreadSanitizer, FLM_TEST_DIRS=hardening)"
(cd "$root" && cmake --preset tsan -B "$build" "${launcher[@]}")
echo "== build (the FMUs and concurrency_test only)"
cmake --build "$build" --target concurrency_test -j"$(nproc)"
echo "== concurrency test under ThreadSanitizer"
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
ctest --test-dir "$build" -L concurrency --output-on-failure -j1 --timeout 600
