#!/usr/bin/env bash
# The Debian package made by examples/build-dist.sh, checked without installing it (never dpkg -i on
# the test machine): unpacked with dpkg-deb -x into a scratch root, its Depends read, its files
# listed, and `flm-cosim paper` run from the scratch root, which must find its systems and data
# relative to its own executable and write the same metrics.csv as the build tree's flm-cosim.
#   bash tests/package/deb_test.sh [DEB]      (default: build-dist/flm-fmu_*_amd64.deb)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
deb=${1:-$(ls "$root"/build-dist/flm-fmu_*_amd64.deb 2>/dev/null | awk 'NR == 1')}
fail() { echo "deb_test: FAIL: $*" >&2; exit 1; }
[ -n "$deb" ] && [ -f "$deb" ] || fail "no package (run bash examples/build-dist.sh first)"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

echo "== $deb"
dpkg-deb -f "$deb" Package Version Architecture Depends Recommends
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libc6 libxml2 libzip4 libstdc++6; do
  grep -q "\b$lib\b" <<< "$depends" || fail "Depends ($depends) does not name $lib"
done
[ "$(dpkg-deb -f "$deb" Architecture)" = amd64 ] || fail "architecture is not amd64"

dpkg-deb -x "$deb" "$scratch/root"
usr=$scratch/root/usr
[ -x "$usr/bin/flm-cosim" ] || fail "no usr/bin/flm-cosim"
n_fmus=$(ls "$usr/share/flm-fmu/fmus/"*.fmu | wc -l)
n_ssp=$(ls "$usr/share/flm-fmu/paper/"*.ssp | wc -l)
[ "$n_fmus" -ge 8 ] || fail "only $n_fmus FMUs in usr/share/flm-fmu/fmus"
[ "$n_ssp" -eq 24 ] || fail "$n_ssp paper systems in usr/share/flm-fmu/paper, expected 24"
[ -f "$usr/share/flm-fmu/paper/paper_values.csv" ] || fail "no paper_values.csv"
for f in README.md CHANGELOG.md LICENSE docs/paper-notes.md; do
  [ -f "$usr/share/doc/flm-fmu/$f" ] || fail "no usr/share/doc/flm-fmu/$f"
done
for fmu in "$usr/share/flm-fmu/fmus/"*.fmu; do
  # grep reads the whole listing (no -q): under pipefail, a grep that stops at its first match makes
  # unzip die of SIGPIPE and the pipeline fail although the entry is there.
  unzip -Z1 "$fmu" | grep '^binaries/win64/' > /dev/null || fail "$(basename "$fmu") has no win64 binary"
  unzip -Z1 "$fmu" | grep '^documentation/licenses/' > /dev/null || fail "$(basename "$fmu") has no licences"
done
echo "   $n_fmus FMUs (linux64 + win64), $n_ssp paper systems, docs and licences"

echo "== flm-cosim paper from the unpacked package"
(cd "$scratch" && "$usr/bin/flm-cosim" paper --no-figures --jobs "$(nproc)" --out "$scratch/from-deb" > "$scratch/paper.log" 2>&1) ||
  { tail -20 "$scratch/paper.log" >&2; fail "flm-cosim paper from the package failed"; }
[ "$(grep -vc '^#' "$scratch/from-deb/metrics.csv")" -eq 25 ] || fail "metrics.csv from the package has not 24 rows"
if [ -x "$root/build/bin/flm-cosim" ]; then
  "$root/build/bin/flm-cosim" paper --no-figures --jobs "$(nproc)" --out "$scratch/from-build" > /dev/null 2>&1 ||
    fail "flm-cosim paper from build/ failed"
  cmp "$scratch/from-deb/metrics.csv" "$scratch/from-build/metrics.csv" ||
    fail "metrics.csv from the package differs from the build tree's"
  echo "   metrics.csv identical to the build tree's"
fi
echo "deb_test: ok"
