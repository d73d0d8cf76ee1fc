#!/usr/bin/env bash
# The benchmarks in one command: builds what they need (release tree), runs `flm-cosim bench` (its
# table: master overhead on the null FMU, CSV streaming, peak memory of a long run, `flm-cosim paper`
# as shipped, with the figures and with each plant solver, sweep throughput and scaling, sweep memory)
# and the Google Benchmark program fmu_step_bench (each FMU's fmi2DoStep with changing inputs), and
# prints one summary, also written to <build>/bench/summary.txt.
#   bash tests/bench/run.sh [--quick] [BUILD_DIR]     (default BUILD_DIR: build/, configured if needed)
# --quick: smaller sizes (a smoke run; figures are noisier). Figures are measurements on this
# machine at this moment: the summary names the machine and its load. Nothing here asserts a time.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
quick=0
build="$root/build"
for arg in "$@"; do
  case "$arg" in
    --quick) quick=1 ;;
    -h|--help) sed -n '2,8p' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) echo "usage: bash tests/bench/run.sh [--quick] [BUILD_DIR]" >&2; exit 2 ;;
    *) build=$(realpath -m "$arg") ;;
  esac
done

if [ ! -f "$build/CMakeCache.txt" ] || ! grep -q '^FLM_BUILD_BENCHMARKS:BOOL=ON' "$build/CMakeCache.txt"; then
  (cd "$root" && cmake --preset release-tests -B "$build" > /dev/null)
fi
type=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")
sanitize=$(sed -n 's/^FLM_SANITIZE:[A-Z]*=//p' "$build/CMakeCache.txt")
if [ "$type" != Release ] || [ -n "$sanitize" ]; then
  echo "tests/bench/run.sh: $build is a '$type' tree with FLM_SANITIZE='$sanitize'; benchmarks need a" \
       "Release tree without sanitizers" >&2
  exit 2
fi
echo "== build (benchmark targets in $build)"
cmake --build "$build" --target flm-cosim flm_bench_null flm_paper_ssp fmu_step_bench -j"$(nproc)"

out="$build/bench"
mkdir -p "$out"
bench_args=()
gbench_args=()
if [ "$quick" = 1 ]; then
  bench_args+=(--steps 200000 --repeat 3 --long-steps 1000000 --sweep-runs 2 --memory-runs 100,1000 --long-run-time 20)
  gbench_args+=(--benchmark_min_time=0.1)
fi

echo "== flm-cosim bench"
"$build/bin/flm-cosim" bench "${bench_args[@]}" | tee "$out/flm-cosim-bench.txt"
echo "== fmu_step_bench (Google Benchmark)"
"$build/tests/bench/fmu_step_bench" "${gbench_args[@]}" | tee "$out/fmu_step_bench.txt"

{
  echo "flm-fmu benchmarks, $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "machine: $(nproc) CPUs (nproc), $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | awk 'NR == 1')," \
       "load average $(cut -d' ' -f1-3 /proc/loadavg) (at the end)"
  echo
  sed -n '/^| measurement/,/^$/p' "$out/flm-cosim-bench.txt"
  echo
  sed -n '/^FMU steps/,$p' "$out/fmu_step_bench.txt"
} > "$out/summary.txt"
echo
echo "== summary ($out/summary.txt)"
cat "$out/summary.txt"
