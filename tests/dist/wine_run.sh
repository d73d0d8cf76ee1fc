#!/usr/bin/env bash
# wine_run.sh PREFIX EXE [ARGS...]: runs a win64 test program under wine in the private prefix
# PREFIX (created on first use, ~15 s; never the user's ~/.wine), quietly. Without wine it fails
# under CI=true and skips (exit 77) otherwise.
set -euo pipefail
prefix=$1
shift
if ! command -v wine >/dev/null; then
  echo "wine_run: wine is missing (bash .ci/install-deps.sh dist)"
  [ "${CI:-}" = true ] && exit 1
  exit 77
fi
export WINEPREFIX=$prefix WINEDEBUG=-all WINEDLLOVERRIDES="mscoree,mshtml=" WINEARCH=win64
if [ ! -f "$prefix/system.reg" ]; then
  mkdir -p "$prefix"
  wineboot --init >/dev/null 2>&1 || { echo "wine_run: cannot create the wine prefix $prefix"; exit 1; }
fi
status=0
wine "$@" || status=$?
wineserver -w 2>/dev/null || true # the prefix's server ends with its last program
exit $status
