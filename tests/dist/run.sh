#!/usr/bin/env bash
# The distribution stage: bash tests/dist/run.sh
#   1. the Debian packages (.ci/install-deps.sh main test dist),
#   2. bash examples/build-dist.sh (build-dist/fmus: linux64 from the bullseye root + win64),
#   3. the tests of tests/dist built twice from one source, for linux64 (build-dist/tests-linux64)
#      and for win64 with mingw-w64 (build-dist/tests-win64),
#   4. ctest -L dist in build-dist/tests-linux64: PE tables, glibc floor, licences, every FMU
#      stepped inside the old-glibc root, the protocol suites, state replay and the paper's closed
#      loops under wine and on linux64, the closed loops compared between the two.
# Prints each phase's time. Under CI=true nothing is skipped: a missing wine or mingw fails.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
dist=$root/build-dist
jobs=$(nproc)
t0=$(date +%s)
times=()
mark() { local now; now=$(date +%s); times+=("$(printf '%-34s %5d s' "$1" $((now - t0)))"); t0=$now; }

bash "$root/.ci/install-deps.sh" main test dist
mark "Debian packages"
bash "$root/examples/build-dist.sh"
mark "build-dist.sh"

launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
echo "== dist tests: building for linux64 and win64"
cmake -S "$root/tests/dist" -B "$dist/tests-linux64" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" \
  -DFLM_DIST_WIN64_TESTS="$dist/tests-win64" >/dev/null
cmake -S "$root/tests/dist" -B "$dist/tests-win64" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" \
  --toolchain "$root/cmake/toolchains/x86_64-w64-mingw32-posix.cmake" >/dev/null
nice -n 10 cmake --build "$dist/tests-linux64" -j"$jobs"
nice -n 10 cmake --build "$dist/tests-win64" -j"$jobs"
mark "test programs (linux64 + win64)"

echo "== dist tests"
status=0
ctest --test-dir "$dist/tests-linux64" -L dist --output-on-failure -j"$jobs" || status=$?
mark "ctest -L dist"
echo "== dist stage phases"
printf '   %s\n' "${times[@]}"
exit $status
