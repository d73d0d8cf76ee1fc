#!/usr/bin/env bash
# The distribution build: every FMU of build/fmus/ with binaries for linux64 (built in a Debian
# bullseye root for an old glibc floor) and win64 (cross-built with Debian's mingw-w64), one
# modelDescription.xml made by the host build, and the licence notices.
#   bash examples/build-dist.sh          -> build-dist/fmus/<id>.fmu, build-dist/flm-fmu_<version>_amd64.deb
# Needs the Debian packages of `.ci/install-deps.sh main dist` (run it first, as root) and root
# rights (debootstrap, chroot). Nothing is downloaded but Debian packages: the bullseye root, the
# SUNDIALS source package (built for win64 and in the root) and bookworm's Eigen headers for the
# root. Everything is cached under build-dist/ (the root in build-dist/bullseye-root).
# Folders: build/ (host tree; configured with the release preset if it does not exist),
# build-dist/win64 (preset win64), build-dist/bullseye-root, build-dist/fmus (the result).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
host=$root/build
dist=$root/build-dist
jobs=${FLM_DIST_JOBS:-$(nproc)}
chroot_dir=$dist/bullseye-root
fmu_time=@946684800 # every archive entry's time: 2000-01-01, so that two builds give the same bytes

t_start=$(date +%s)
phase() { echo "== build-dist: $* ($(($(date +%s) - t_start)) s)"; }
fail() { echo "build-dist: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || fail "needs root (debootstrap and chroot for the old-glibc root)"
for tool in x86_64-w64-mingw32-g++-posix debootstrap dpkg-source zip unzip cmake ninja; do
  command -v "$tool" >/dev/null || fail "$tool is missing: run bash .ci/install-deps.sh main dist"
done
mkdir -p "$dist/src"

# The Debian mirror of this machine's sources (the root and the source packages come from it).
mirror=$(sed -n 's/^URIs: *\([^ ]*\).*/\1/p' /etc/apt/sources.list.d/debian.sources 2>/dev/null | awk 'NR == 1')
[ -n "$mirror" ] || mirror=$(sed -n 's/^deb \(\[[^]]*\] \)\{0,1\}\([^ ]*\) .*/\2/p' /etc/apt/sources.list 2>/dev/null | awk 'NR == 1')
[ -n "$mirror" ] || fail "no Debian mirror found in /etc/apt/sources.list.d/debian.sources or /etc/apt/sources.list"

# ---- the old-glibc root (in the background: mostly download while the cross tree compiles) ----
make_root() {
  if [ -f "$chroot_dir/.flm-root-ready" ]; then return 0; fi
  rm -rf "$chroot_dir"
  debootstrap --variant=minbase --include=g++,cmake,ninja-build bullseye "$chroot_dir" "$mirror" \
    >"$dist/debootstrap.log" 2>&1 || { tail -20 "$dist/debootstrap.log" >&2; return 1; }
  touch "$chroot_dir/.flm-root-ready"
}
if [ ! -f "$chroot_dir/.flm-root-ready" ]; then
  phase "creating the Debian bullseye root in the background (log: build-dist/debootstrap.log)"
fi
make_root &
root_job=$!
trap 'kill "$root_job" 2>/dev/null || true' EXIT

# ---- the host tree: modelDescription.xml, documentation and the list of FMUs ----
phase "host FMUs (build/)"
if [ ! -f "$host/CMakeCache.txt" ]; then
  (cd "$root" && cmake --preset release >/dev/null)
fi
nice -n 10 cmake --build "$host" -j"$jobs" --target flm_fmus
mapfile -t ids < <(cd "$host/fmus" && ls -1 ./*.fmu | sed 's|^\./||; s|\.fmu$||')
[ ${#ids[@]} -gt 0 ] || fail "no FMU in build/fmus"

# ---- SUNDIALS from its Debian source package ----
sundials_src=$dist/src/sundials
if [ ! -f "$sundials_src/CMakeLists.txt" ]; then
  phase "SUNDIALS source package"
  (cd "$dist/src" && rm -rf sundials ./*.dsc ./*.tar.* &&
     apt-get source --download-only sundials >/dev/null 2>"$dist/src/apt-source.log" ||
     fail "apt-get source sundials failed (deb-src entries: bash .ci/install-deps.sh dist); see build-dist/src/apt-source.log")
  (cd "$dist/src" && dpkg-source --no-check -x ./sundials_*.dsc sundials >/dev/null)
fi
sundials_version=$(sed -n 's/^set(PACKAGE_VERSION_\(MAJOR\|MINOR\|PATCH\) "\([0-9]*\)")/\2/p' "$sundials_src/CMakeLists.txt" |
  paste -sd.)
[ "$sundials_version" = 6.4.1 ] || fail "the SUNDIALS source package is version '$sundials_version', not 6.4.1"
# CVODE with the serial N_Vector, dense matrix and linear solver and the fixed-point solver; static;
# no Fortran, MPI, threads or examples. $1 = build folder, $2 = install prefix, rest: extra options.
sundials_options=(-DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=OFF -DBUILD_STATIC_LIBS=ON
  -DBUILD_ARKODE=OFF -DBUILD_CVODE=ON -DBUILD_CVODES=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF
  -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF -DBUILD_FORTRAN_MODULE_INTERFACE=OFF
  -DENABLE_MPI=OFF -DENABLE_OPENMP=OFF -DENABLE_PTHREAD=OFF -DCMAKE_POSITION_INDEPENDENT_CODE=ON)

# ---- win64: SUNDIALS and the FMU binaries, cross-built ----
toolchain=$root/cmake/toolchains/x86_64-w64-mingw32-posix.cmake
win_sundials=$dist/win64-sundials
if [ ! -f "$win_sundials/install/lib/cmake/sundials/SUNDIALSConfig.cmake" ]; then
  phase "SUNDIALS 6.4.1 for win64"
  rm -rf "$win_sundials"
  cmake -S "$sundials_src" -B "$win_sundials/build" -G Ninja --toolchain "$toolchain" \
    -DCMAKE_INSTALL_PREFIX="$win_sundials/install" "${sundials_options[@]}" >"$dist/win64-sundials.log" 2>&1
  nice -n 10 cmake --build "$win_sundials/build" -j"$jobs" >>"$dist/win64-sundials.log" 2>&1
  cmake --install "$win_sundials/build" >>"$dist/win64-sundials.log" 2>&1
fi
phase "win64 FMU binaries (build-dist/win64)"
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
(cd "$root" && cmake --preset win64 -DSUNDIALS_DIR="$win_sundials/install/lib/cmake/sundials" "${launcher[@]}" >/dev/null)
nice -n 10 cmake --build "$dist/win64" -j"$jobs" --target flm_fmus

# ---- linux64: SUNDIALS and the FMU binaries inside the bullseye root ----
phase "waiting for the bullseye root"
wait "$root_job" || fail "debootstrap of the bullseye root failed (build-dist/debootstrap.log)"
trap - EXIT
in_root() { chroot "$chroot_dir" /usr/bin/env -i PATH=/usr/bin:/bin HOME=/root LC_ALL=C "$@"; }
# Eigen 3.4 (bullseye has 3.3.9): bookworm's header package, unpacked into the root.
if [ ! -f "$chroot_dir/usr/share/eigen3/cmake/Eigen3ConfigVersion.cmake" ] ||
   ! grep -q '"3.4' "$chroot_dir/usr/share/eigen3/cmake/Eigen3ConfigVersion.cmake"; then
  phase "Eigen 3.4 headers into the root"
  (cd "$dist/src" && rm -f libeigen3-dev_*.deb && apt-get download libeigen3-dev >/dev/null 2>&1) ||
    fail "apt-get download libeigen3-dev failed"
  dpkg-deb -x "$dist"/src/libeigen3-dev_*.deb "$chroot_dir"
fi
if [ ! -f "$chroot_dir/opt/sundials/lib/cmake/sundials/SUNDIALSConfig.cmake" ]; then
  phase "SUNDIALS 6.4.1 in the root"
  rm -rf "$chroot_dir/build/sundials-src" "$chroot_dir/build/sundials"
  mkdir -p "$chroot_dir/build"
  cp -a "$sundials_src" "$chroot_dir/build/sundials-src"
  in_root cmake -S /build/sundials-src -B /build/sundials -G Ninja -DCMAKE_INSTALL_PREFIX=/opt/sundials \
    "${sundials_options[@]}" >"$dist/root-sundials.log" 2>&1
  in_root nice -n 10 cmake --build /build/sundials -j"$jobs" >>"$dist/root-sundials.log" 2>&1
  in_root cmake --install /build/sundials >>"$dist/root-sundials.log" 2>&1
fi
phase "linux64 FMU binaries in the root (glibc $(in_root ldd --version | awk 'NR == 1 {print $NF}'))"
# The FMU part of the source tree, copied in (the root never sees the rest of the machine).
rm -rf "$chroot_dir/build/src"
mkdir -p "$chroot_dir/build/src"
(cd "$root" && tar cf - CMakeLists.txt LICENSE cmake modelDescription fmu_plant fmu_controllers) |
  tar xf - -C "$chroot_dir/build/src"
in_root cmake -S /build/src -B /build/fmus -G Ninja -DCMAKE_BUILD_TYPE=Release -DFLM_FMU_BINARIES_ONLY=ON \
  -DFLM_GLIBC_COMPAT=ON -DSUNDIALS_DIR=/opt/sundials/lib/cmake/sundials >"$dist/root-fmus.log" 2>&1 ||
  { tail -20 "$dist/root-fmus.log" >&2; fail "configuring the FMUs in the root failed (build-dist/root-fmus.log)"; }
in_root nice -n 10 cmake --build /build/fmus -j"$jobs" --target flm_fmus >>"$dist/root-fmus.log" 2>&1 ||
  { tail -30 "$dist/root-fmus.log" >&2; fail "building the FMUs in the root failed (build-dist/root-fmus.log)"; }

# ---- the distribution FMUs ----
phase "packaging ${#ids[@]} FMUs into build-dist/fmus"
rm -rf "$dist/fmus" "$dist/pack"
mkdir -p "$dist/fmus"
for id in "${ids[@]}"; do
  pack=$dist/pack/$id
  so=$chroot_dir/build/fmus/fmu_staging/$id/binaries/linux64/$id.so
  dll=$dist/win64/fmu_staging/$id/binaries/win64/$id.dll
  [ -f "$so" ] || fail "$id: no linux64 binary from the root ($so)"
  [ -f "$dll" ] || fail "$id: no win64 binary from the cross tree ($dll)"
  mkdir -p "$pack"
  unzip -q "$host/fmus/$id.fmu" -d "$pack"
  grep -q "modelIdentifier=\"$id\"" "$pack/modelDescription.xml" || fail "$id: build/fmus/$id.fmu names another model"
  mkdir -p "$pack/binaries/win64" "$pack/documentation/licenses"
  cp "$so" "$pack/binaries/linux64/$id.so"
  cp "$dll" "$pack/binaries/win64/$id.dll"
  cp "$root/modelDescription/licenses/winpthreads.txt" "$pack/documentation/licenses/winpthreads.txt"
  mapfile -t entries < <(cd "$pack" && find . -type f | sed 's|^\./||' | LC_ALL=C sort)
  (cd "$pack" && touch -d "$fmu_time" "${entries[@]}" && TZ=UTC zip -X -D -q "$dist/fmus/$id.fmu" "${entries[@]}")
done
rm -rf "$dist/pack"

# ---- the Debian package: flm-cosim, these FMUs, the paper's systems, docs and licences ----
phase "Debian package (cpack) into build-dist/"
(cd "$root" && cmake -S . -B "$host" -DFLM_INSTALL_FMU_DIR="$dist/fmus" >/dev/null)
nice -n 10 cmake --build "$host" -j"$jobs" --target flm-cosim flm_paper_ssp
rm -f "$dist"/flm-fmu_*.deb
(cd "$host" && cpack -G DEB >"$dist/cpack.log" 2>&1) || { tail -20 "$dist/cpack.log" >&2; fail "cpack failed (build-dist/cpack.log)"; }
deb=$(ls "$dist"/flm-fmu_*_amd64.deb 2>/dev/null | awk 'NR == 1')
[ -n "$deb" ] || fail "cpack made no flm-fmu_<version>_amd64.deb in build-dist/"
phase "done"
for id in "${ids[@]}"; do
  printf '   %-22s %8d bytes: %s\n' "$id.fmu" "$(stat -c %s "$dist/fmus/$id.fmu")" \
    "$(unzip -Z1 "$dist/fmus/$id.fmu" | grep '^binaries/' | tr '\n' ' ')"
done
printf '   %-22s %8d bytes\n' "$(basename "$deb")" "$(stat -c %s "$deb")"
