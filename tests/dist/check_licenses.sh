#!/usr/bin/env bash
# check_licenses.sh REPO FMU...: every FMU carries documentation/licenses/ with our LICENSE (as
# LICENSE.txt, byte for byte) and the notice of each library whose code is in its binaries: Eigen
# (MPL-2.0) where the linux64 binary has Eigen code, SUNDIALS (BSD-3-Clause) where it has CVODE,
# winpthreads where it has a win64 DLL; and no notice for a library that is not in it. Its
# modelDescription.xml has the copyright and license attributes.
set -euo pipefail
repo=$1
shift
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failed=0
for fmu in "$@"; do
  id=$(basename "$fmu" .fmu)
  dir=$scratch/$id
  mkdir -p "$dir"
  unzip -q "$fmu" -d "$dir"
  problems=()
  cmp -s "$repo/LICENSE" "$dir/documentation/licenses/LICENSE.txt" ||
    problems+=("documentation/licenses/LICENSE.txt differs from LICENSE or is missing")
  expected=(LICENSE.txt)
  so=$dir/binaries/linux64/$id.so
  symbols=$(nm -C "$so")
  # Eigen is header-only: its code may be inlined entirely, leaving no Eigen:: symbol. The notice is
  # required where a symbol shows Eigen code, and allowed (not proven absent) where none does.
  if grep -q ' Eigen::' <<<"$symbols" || [ -f "$dir/documentation/licenses/Eigen-MPL-2.0.txt" ]; then
    expected+=(Eigen-MPL-2.0.txt)
  fi
  if grep -q ' CVode' <<<"$symbols"; then expected+=(SUNDIALS-BSD-3-Clause.txt); fi
  if [ -f "$dir/binaries/win64/$id.dll" ]; then expected+=(winpthreads.txt); fi
  for name in "${expected[@]}"; do
    [ "$name" = LICENSE.txt ] && continue
    cmp -s "$repo/modelDescription/licenses/$name" "$dir/documentation/licenses/$name" ||
      problems+=("documentation/licenses/$name is missing or differs")
  done
  actual=$(cd "$dir/documentation/licenses" 2>/dev/null && ls -1 | LC_ALL=C sort | tr '\n' ' ')
  wanted=$(printf '%s\n' "${expected[@]}" | LC_ALL=C sort | tr '\n' ' ')
  [ "$actual" = "$wanted" ] || problems+=("documentation/licenses/ holds '$actual', expected '$wanted'")
  head_tag=$(grep -o '<fmiModelDescription [^>]*>' "$dir/modelDescription.xml")
  grep -q ' copyright="Copyright (c) [0-9]*, the flm-fmu authors"' <<<"$head_tag" || problems+=("no copyright attribute")
  grep -q ' license="BSD-2-Clause' <<<"$head_tag" || problems+=("no BSD-2-Clause license attribute")
  if [ ${#problems[@]} -gt 0 ]; then
    printf 'FAIL: %s: %s\n' "$id" "${problems[@]}"; failed=1
  else
    echo "ok: $id: documentation/licenses/ = $actual; copyright and license attributes"
  fi
done
exit $failed
