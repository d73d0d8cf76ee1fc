#!/usr/bin/env bash
# run_in_old_root.sh ROOT UNPACKED HOST_BUILD HOST_DRIVER: every distribution FMU (unpacked in
# UNPACKED/<id>) is loaded and stepped inside the old-glibc root ROOT by flm_fmu_driver built there
# with the root's own C compiler (fmu_driver.c), and the printed outputs are compared with the same
# driver built on the host (HOST_DRIVER) running the host tree's binary (HOST_BUILD/fmus/<id>.fmu)
# and the distribution binary: all three must be identical, digit for digit.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$1 unpacked=$2 host=$3 host_driver=$4
steps=200
if [ ! -x "$root/usr/bin/gcc" ]; then
  echo "run_in_old_root: no old-glibc root at $root (bash examples/build-dist.sh makes it)"
  [ "${CI:-}" = true ] && exit 1
  exit 77
fi
in_root() { chroot "$root" /usr/bin/env -i PATH=/usr/bin:/bin HOME=/root LC_ALL=C "$@"; }
work=/build/driver-test
rm -rf "$root$work"
mkdir -p "$root$work/include" "$root$work/fmus"
trap 'rm -rf "$root$work"' EXIT
cp "$here/fmu_driver.c" "$root$work/"
cp -r "$here/../../modelDescription/fmi2/include/fmi2" "$root$work/include/"
in_root gcc -std=c99 -O2 -Wall -Wextra -Wpedantic -Werror -I$work/include $work/fmu_driver.c -o $work/flm_fmu_driver -ldl
glibc=$(in_root ldd --version | awk 'NR == 1 {print $NF}')
scratch=$(mktemp -d)
trap 'rm -rf "$root$work" "$scratch"' EXIT
failed=0
for dir in "$unpacked"/*/; do
  id=$(basename "$dir")
  flat=$dir/flat_description.txt
  guid=$(sed -n 's/^guid //p' "$flat")
  step=$(sed -n 's/^default_step //p' "$flat")
  inputs=$(awk '$1 == "var" && $3 == "Real" && $4 == "input" {print $2}' "$flat" | paste -sd, -)
  outputs=$(awk '$1 == "var" && $3 == "Real" && $4 == "output" {print $2}' "$flat" | paste -sd, -)
  args=("$guid" "$step" "$steps" "${inputs:--}" "${outputs:--}")
  cp "$dir/binaries/linux64/$id.so" "$root$work/fmus/$id.so"
  unzip -p "$host/fmus/$id.fmu" "binaries/linux64/$id.so" >"$scratch/$id-host.so"
  if ! in_root $work/flm_fmu_driver "$work/fmus/$id.so" "${args[@]}" >"$scratch/$id.root.txt"; then
    echo "FAIL: $id: the distribution binary does not run inside the root (glibc $glibc)"; failed=1; continue
  fi
  "$host_driver" "$dir/binaries/linux64/$id.so" "${args[@]}" >"$scratch/$id.dist.txt" || {
    echo "FAIL: $id: the distribution binary does not run on the host"; failed=1; continue; }
  "$host_driver" "$scratch/$id-host.so" "${args[@]}" >"$scratch/$id.host.txt" || {
    echo "FAIL: $id: the host tree's binary does not run on the host"; failed=1; continue; }
  lines=$(wc -l <"$scratch/$id.root.txt")
  if [ "$lines" -ne "$steps" ]; then
    echo "FAIL: $id: $lines of $steps steps inside the root"; failed=1
  elif cmp -s "$scratch/$id.root.txt" "$scratch/$id.host.txt" && cmp -s "$scratch/$id.root.txt" "$scratch/$id.dist.txt"; then
    echo "ok: $id: $steps steps inside the root (glibc $glibc) identical to the host tree's binary on the host"
  else
    worst=$(paste -d' ' "$scratch/$id.root.txt" "$scratch/$id.host.txt" | awk '{n = NF / 2; for (i = 2; i <= n; ++i) {
      d = $i - $(i + n); if (d < 0) d = -d; if (d > m) m = d }} END {printf "%.3g", m}')
    echo "FAIL: $id: results inside the root differ from the host's (largest difference $worst)"; failed=1
  fi
done
exit $failed
