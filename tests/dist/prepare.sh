#!/usr/bin/env bash
# prepare.sh UNPACK_TOOL DIST_DIR HOST_BUILD OUT: unpacks every FMU of DIST_DIR/fmus into
# OUT/unpacked/<id> (with flat_description.txt, for the win64 suites) and writes the FMU lists of
# the suites: OUT/fmus-linux64.txt (the archives) and OUT/fmus-win64.txt (the unpacked folders as
# wine's Z: paths), each line "id path hints" with the protocol hints of the host tree.
set -euo pipefail
unpack=$1 dist=$2 host=$3 out=$4
rm -rf "$out/unpacked"
mkdir -p "$out/unpacked" "$out/results/win64" "$out/results/linux64"
: >"$out/fmus-linux64.txt"
: >"$out/fmus-win64.txt"
count=0
for fmu in "$dist"/fmus/*.fmu; do
  id=$(basename "$fmu" .fmu)
  "$unpack" "$fmu" "$out/unpacked/$id"
  hints=$(cat "$host/fmu_staging/$id/protocol_hints.txt" 2>/dev/null || true)
  echo "$id $fmu $hints" >>"$out/fmus-linux64.txt"
  echo "$id Z:$out/unpacked/$id $hints" >>"$out/fmus-win64.txt"
  count=$((count + 1))
done
[ "$count" -gt 0 ] || { echo "prepare: no FMU in $dist/fmus (run bash examples/build-dist.sh)"; exit 1; }
echo "prepare: $count FMUs unpacked into $out/unpacked"
