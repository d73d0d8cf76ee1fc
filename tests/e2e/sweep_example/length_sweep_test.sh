#!/usr/bin/env bash
# examples/sweep/run-length-sweep.sh on three lengths (0.30, 0.40, 0.50 m). At 0.30 m the loop of
# flm_hinf_designed (designed at 0.65 m) is unstable: its V_m grows past the plant's admitted 120 V.
# The script must finish (that run is a diverged row, a result) and its summary must count the
# diverged run apart from the settled ones (it used to fail at its default range, and to read a
# diverged row's empty fields as a settling time of 0 s).
#   length_sweep_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1
build=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
VARY=plant.L=0.3:0.5:3 JOBS=2 BUILD=$build bash "$src/examples/sweep/run-length-sweep.sh" "$out/sweep" > "$out/log" 2>&1 ||
  { cat "$out/log"; echo "FAIL: run-length-sweep.sh exited non-zero"; exit 1; }
summary=$out/sweep/summary.txt
expect() {
  grep -qxF -- "$1" "$summary" || { cat "$summary"; echo "FAIL: summary lacks the line: $1"; exit 1; }
}
expect "Hinf-designed: 3 lengths, 1 diverged: 0.30"
expect "LQR: 3 lengths, 0 diverged"
grep -q '^Hinf-designed: largest settling time of the settled ones [1-9]' "$summary" ||
  { cat "$summary"; echo "FAIL: the settled runs' largest settling time is not a positive time"; exit 1; }
grep -q ',diverged,' "$out/sweep/Hinf-designed/sweep.csv" || { echo "FAIL: no diverged row"; exit 1; }
[ -s "$out/sweep/length-sweep.png" ] || { echo "FAIL: no figure"; exit 1; }
echo "PASS"
