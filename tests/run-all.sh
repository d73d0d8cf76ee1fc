#!/usr/bin/env bash
# The README's test command: install the Debian packages, build, and run every test.
#   bash tests/run-all.sh              release tree (build/), warnings as errors, format check
#   bash tests/run-all.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer tree (build-asan/)
#   bash tests/run-all.sh --fuzz       clang libFuzzer tree (build-fuzz/): each fuzzer for 30 s
#   bash tests/run-all.sh --tsan       ThreadSanitizer tree (build-tsan/): the FMUs and the concurrency test
#   bash tests/run-all.sh --slurm      a private single-node Slurm cluster runs examples/sweep's job array
#                                      (tests/slurm/run.sh; reuses build/, else builds flm-cosim there)
#   bash tests/run-all.sh --all        every stage, in that order (what .ci/run does; --stages lists them)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# Every stage, in the order --all and .ci/run run them (`--stages` prints the list).
all_stages="release --sanitize --fuzz --tsan --slurm"
mode=release
case "${1:-}" in
  "") ;;
  --sanitize) mode=sanitize ;;
  --fuzz) mode=fuzz ;;
  --tsan) mode=tsan ;;
  --slurm) mode=slurm ;;
  --stages) echo "$all_stages"; exit 0 ;;
  --all)
    for m in $all_stages; do
      if [ "$m" = release ]; then bash "$0"; else bash "$0" "$m"; fi
    done
    exit 0 ;;
  *) echo "usage: bash tests/run-all.sh [--sanitize|--fuzz|--tsan|--slurm|--all|--stages]" >&2; exit 2 ;;
esac

case "$mode" in
  fuzz|tsan) bash "$root/.ci/install-deps.sh" main test clang ;;
  slurm) bash "$root/.ci/install-deps.sh" main slurm ;;
  *) bash "$root/.ci/install-deps.sh" main test ;;
esac
jobs=$(nproc)

case "$mode" in
  fuzz) exec bash "$root/tests/fuzz/run.sh" "$root/build-fuzz" ;;
  tsan) exec bash "$root/tests/hardening/run-tsan.sh" "$root/build-tsan" ;;
  slurm) exec bash "$root/tests/slurm/run.sh" ;;
esac

if [ "$mode" = release ]; then
  echo "== format check (clang-format 14)"
  mapfile -t sources < <(cd "$root" && git ls-files '*.cpp' '*.hpp' '*.c' '*.h' 2>/dev/null || true)
  if [ ${#sources[@]} -gt 0 ]; then
    (cd "$root" && clang-format --dry-run -Werror "${sources[@]}")
  fi
  build="$root/build"
  (cd "$root" && cmake --preset release-tests)
else
  build="$root/build-asan"
  (cd "$root" && cmake --preset asan)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
echo "== build ($mode)"
cmake --build "$build" -j"$jobs"
echo "== tests ($mode)"
ctest --test-dir "$build" --output-on-failure -j"$jobs" --timeout 900
