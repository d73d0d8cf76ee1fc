#!/usr/bin/env bash
# The fuzz stage: a clang tree that builds only the libFuzzer targets, a seed corpus generated from
# the project's own files, each target run for a fixed time; fails on any crash, leak or timeout.
#   bash tests/fuzz/run.sh BUILD_DIR          (tests/run-all.sh --fuzz uses <root>/build-fuzz)
# Environment: FLM_FUZZ_SECONDS (default 30 per target), FLM_FUZZ_TARGETS (default all five),
# FLM_FUZZ_TREES (built trees whose FMUs/SSPs/CSVs seed the corpus; default <root>/build).
# Artifacts of a finding: BUILD_DIR/fuzz-artifacts/<target>/ (crash-*, leak-*, timeout-*, oom-*);
# reproduce with BUILD_DIR/tests/fuzz/bin/fuzz_<target> <file>, then save the file under
# tests/fuzz/regressions/<target>/ (see tests/fuzz/README.md).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:?usage: bash tests/fuzz/run.sh BUILD_DIR}
seconds=${FLM_FUZZ_SECONDS:-30}
read -r -a targets <<< "${FLM_FUZZ_TARGETS:-model_description archive ssp input_csv fmu_state}"
read -r -a trees <<< "${FLM_FUZZ_TREES:-$root/build}"

launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
echo "== configure (clang-14, libFuzzer + ASan + UBSan)"
(cd "$root" && cmake --preset fuzz -B "$build" "${launcher[@]}" > /dev/null)
echo "== build (target fuzzers only)"
start=$(date +%s)
cmake --build "$build" --target fuzzers -j"$(nproc)"
echo "build: $(($(date +%s) - start)) s"

echo "== seed corpus"
corpus=$build/fuzz-corpus
bash "$root/tests/fuzz/make_corpus.sh" "$root" "$build" "$corpus" "${trees[@]}"

declare -A dict=([model_description]=xml [archive]=zip [ssp]=ssd [input_csv]=csv)
# Leaks are findings; UBSan stops at the first report (the targets use -fno-sanitize-recover).
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=0
summary=()
for t in "${targets[@]}"; do
  bin=$build/tests/fuzz/bin/fuzz_$t
  work=$build/fuzz-work/$t
  artifacts=$build/fuzz-artifacts/$t
  log=$build/fuzz-logs/$t.log
  mkdir -p "$work" "$artifacts" "$(dirname "$log")"
  rm -f "$artifacts"/*
  opts=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1
        -artifact_prefix="$artifacts/")
  if [ -n "${dict[$t]:-}" ]; then
    opts+=(-dict="$root/tests/fuzz/dict/${dict[$t]}.dict")
  elif [ "$t" = fmu_state ]; then
    opts+=(-dict="$corpus/fmu_state.dict")
  fi
  echo "== fuzz_$t (${seconds} s)"
  rc=0
  "$bin" "${opts[@]}" "$work" "$corpus/$t" > "$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<< "$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<< "$last")
  units=$(find "$work" -type f | wc -l)
  findings=$(find "$artifacts" -type f | wc -l)
  line=$(printf '%-18s executions %-9s cov %-6s ft %-6s corpus %-5s findings %s (exit %s)' \
    "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$units" "$findings" "$rc")
  echo "$line"
  summary+=("$line")
  if [ "$rc" -ne 0 ] || [ "$findings" -ne 0 ]; then
    failed=1
    echo "---- fuzz_$t failed; the end of its log ($log):"
    tail -60 "$log"
    ls -l "$artifacts"
  fi
done

echo "== fuzz summary (${seconds} s per target)"
printf '%s\n' "${summary[@]}"
exit "$failed"
