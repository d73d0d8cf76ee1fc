#!/usr/bin/env bash
# check_glibc.sh FLOOR FMU...: every FMU's binaries/linux64/<id>.so needs no glibc symbol version
# above FLOOR (e.g. 2.17) and no shared library beyond the C runtime (tests/protocol/check_binary.sh:
# libc, libm, ld-linux; exports only fmi2*). Prints the highest GLIBC_x.y each binary needs and
# the symbols that need more than the floor.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
floor=$1
shift
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
newer() { [ "$1" != "$2" ] && [ "$(printf '%s\n%s\n' "$1" "$2" | sort -V | tail -1)" = "$1" ]; }
failed=0
highest_all=0
for fmu in "$@"; do
  id=$(basename "$fmu" .fmu)
  so=$scratch/$id.so
  if ! unzip -p "$fmu" "binaries/linux64/$id.so" >"$so" || [ ! -s "$so" ]; then
    echo "FAIL: $fmu has no binaries/linux64/$id.so"; failed=1; continue
  fi
  needs=$(objdump -T "$so" | sed -n 's/.*GLIBC_\([0-9.]*\)[ )].*/\1/p' | sort -uV)
  highest=$(tail -1 <<<"$needs")
  newer "$highest" "$highest_all" && highest_all=$highest
  if newer "$highest" "$floor"; then
    too_new=$(objdump -T "$so" | awk -v f="$floor" '/GLIBC_/ {print}' | while read -r line; do
      v=$(sed -n 's/.*GLIBC_\([0-9.]*\)[ )].*/\1/p' <<<"$line")
      if newer "$v" "$floor"; then awk '{print $NF "@" v}' v="$v" <<<"$line"; fi
    done | tr '\n' ' ')
    echo "FAIL: $id.so needs GLIBC_$highest, above the floor $floor: $too_new"; failed=1
  else
    echo "ok: $id.so needs at most GLIBC_$highest (floor $floor)"
  fi
  bash "$here/../protocol/check_binary.sh" "$so" | sed "s|$scratch/||" || failed=1
done
echo "highest glibc version needed by any FMU: GLIBC_$highest_all"
exit $failed
