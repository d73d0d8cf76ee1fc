#!/usr/bin/env bash
# check_pe.sh FMU...: every FMU's binaries/win64/<id>.dll is a 64-bit (AMD64) PE DLL without a time
# stamp that exports exactly the 34 FMI 2.0 and the 64 FMI 3.0 functions one binary serves (the
# FMI2_Export and FMI3_Export declarations of fmi2Functions.h and fmi3Functions.h) and imports only
# system DLLs: KERNEL32.dll, msvcrt.dll or the UCRT's api-ms-win-crt-*.dll. Reads the tables with x86_64-w64-mingw32-objdump -p.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
objdump=x86_64-w64-mingw32-objdump
if ! command -v "$objdump" >/dev/null; then
  echo "check_pe: $objdump is missing (bash .ci/install-deps.sh dist)"
  [ "${CI:-}" = true ] && exit 1
  exit 77
fi
mapfile -t wanted < <( (sed -n 's/^FMI2_Export fmi2[A-Za-z]*TYPE \(fmi2[A-Za-z]*\);$/\1/p' \
  "$here/../../modelDescription/fmi2/include/fmi2/fmi2Functions.h"
  sed -n 's/^FMI3_Export fmi3[A-Za-z0-9]*TYPE \(fmi3[A-Za-z0-9]*\);$/\1/p' \
  "$here/../../modelDescription/fmi3/include/fmi3/fmi3Functions.h") | LC_ALL=C sort)
[ ${#wanted[@]} -eq 98 ] || { echo "FAIL: the headers declare ${#wanted[@]} functions, not 34 + 64"; exit 1; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failed=0
for fmu in "$@"; do
  id=$(basename "$fmu" .fmu)
  dll=$scratch/$id.dll
  if ! unzip -p "$fmu" "binaries/win64/$id.dll" >"$dll" || [ ! -s "$dll" ]; then
    echo "FAIL: $fmu has no binaries/win64/$id.dll"; failed=1; continue
  fi
  table=$("$objdump" -p "$dll")
  problems=()
  grep -q 'file format pei-x86-64' <<<"$table" || problems+=("not a PE32+ AMD64 image")
  grep -q '^Magic.*PE32+' <<<"$table" || problems+=("no PE32+ optional header")
  sed -n '/^Characteristics/,/^$/p' <<<"$table" | grep -x $'\tDLL' > /dev/null || problems+=("not marked as a DLL")
  grep -q '^Time/Date.*1970' <<<"$table" || problems+=("carries a time stamp (rebuilds differ)")
  mapfile -t imports < <(sed -n 's/^\tDLL Name: //p' <<<"$table")
  for lib in "${imports[@]}"; do
    case "${lib,,}" in
      kernel32.dll|msvcrt.dll|api-ms-win-crt-*.dll) ;;
      *) problems+=("imports $lib") ;;
    esac
  done
  mapfile -t exported < <(sed -n '/^\[Ordinal\/Name Pointer\] Table/,/^$/s/^\t\[ *[0-9]*\] //p' <<<"$table" |
    LC_ALL=C sort)
  if [ "${exported[*]}" != "${wanted[*]}" ]; then
    problems+=("exports differ from the 34 FMI 2.0 and 64 FMI 3.0 functions: $(diff <(printf '%s\n' "${wanted[@]}") \
      <(printf '%s\n' "${exported[@]}") | grep '^[<>]' | tr '\n' ' ')")
  fi
  if [ ${#problems[@]} -gt 0 ]; then
    printf 'FAIL: %s: %s\n' "$id.dll" "${problems[@]}"; failed=1
  else
    echo "ok: $id.dll: PE32+ AMD64 DLL, ${#exported[@]} exports (the FMI 2.0 and 3.0 sets), imports ${imports[*]}"
  fi
done
exit $failed
