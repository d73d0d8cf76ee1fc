#!/usr/bin/env bash
# Checks one FMU binary: it exports exactly fmi2* functions, and it needs nothing beyond the
# C runtime (no SUNDIALS, libxml2 or libstdc++: those are linked statically or not at all).
set -euo pipefail
so=$1
exported=$(nm -D --defined-only "$so" | awk '{print $3}' | sort)
bad=$(grep -v '^fmi2' <<<"$exported" || true)
if [ -n "$bad" ]; then
  echo "FAIL: $so exports non-fmi2 symbols:"; echo "$bad"; exit 1
fi
count=$(grep -c '^fmi2' <<<"$exported")
needed=$(readelf -d "$so" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
for lib in $needed; do
  case "$lib" in
    libc.so.6|libm.so.6|libpthread.so.0|libdl.so.2|ld-linux-x86-64.so.2) ;;
    *) echo "FAIL: $so needs $lib"; exit 1 ;;
  esac
done
echo "ok: $so exports $count fmi2 functions and needs only: $(echo $needed)"
