#!/usr/bin/env bash
# The README's main command: install the Debian packages the study needs, build the FMUs and
# flm-cosim (no tests: CMake preset `release`), and run the paper's study.
#   bash examples/run-paper.sh [--out DIR]      (default results/)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out="$root/results"
if [ "${1:-}" = "--out" ] && [ -n "${2:-}" ]; then out=$2; fi

bash "$root/.ci/install-deps.sh" main
(cd "$root" && cmake --preset release > /dev/null)
cmake --build "$root/build" -j"$(nproc)"
"$root/build/bin/flm-cosim" paper --out "$out"
