#!/usr/bin/env bash
# The README's main command: install the Debian packages, build, and run the paper's study.
#   bash examples/run-paper.sh [--out DIR]      (default results/)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out="$root/results"
if [ "${1:-}" = "--out" ] && [ -n "${2:-}" ]; then out=$2; fi

bash "$root/.ci/install-deps.sh"
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" -j"$(nproc)"
cosim="$root/build/bin/flm-cosim"
if "$cosim" --help 2>&1 | grep -q '^ *paper'; then
  "$cosim" paper --out "$out"
else
  # Until the paper's scenarios land (issue 8): show the FMUs the build made.
  for fmu in "$root"/build/fmus/*.fmu; do
    echo "== $fmu"
    "$cosim" info "$fmu" | head -n 12
  done
fi
