#!/usr/bin/env bash
# clang-tidy 14 with the repository's .clang-tidy on the sources of the FMU framework
# (modelDescription/) and the master (master/); any finding fails. Needs a configured tree for its
# compile_commands.json.
#   bash tests/tidy.sh [BUILD_DIR]          (default build/; tests/run-all.sh's release stage)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build}
[ -f "$build/compile_commands.json" ] || { echo "tidy: $build/compile_commands.json missing: configure first" >&2; exit 2; }
mapfile -t files < <(cd "$root" && git ls-files 'modelDescription/*.cpp' 'master/*.cpp')
echo "== clang-tidy on ${#files[@]} files"
start=$(date +%s)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
(cd "$root" && printf '%s\n' "${files[@]}" |
  xargs -P "$(nproc)" -n 4 clang-tidy -p "$build" --quiet > "$log" 2>/dev/null) || status=$?
if [ "$status" -ne 0 ] || grep -q -E '(warning|error):' "$log"; then
  grep -E -A3 '(warning|error):' "$log" >&2 || cat "$log" >&2
  echo "tidy: clang-tidy found problems (see above)" >&2
  exit 1
fi
echo "tidy: clean ($(($(date +%s) - start)) s)"
