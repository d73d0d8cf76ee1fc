#!/usr/bin/env bash
# Installs the Debian packages that one part of flm-fmu needs on a fresh Debian 12 machine.
#   bash .ci/install-deps.sh [SET...]      (default: main)
# Sets:
#   main    what the main command builds and runs: the FMUs, flm-cosim, the paper's study and figures
#   test    the test command's release tree on top of main: GoogleTest, Google Benchmark, formatting
#   clang   the clang-14 trees (libFuzzer, ThreadSanitizer)
#   dist    the distribution build: mingw-w64 cross compilers, wine, debootstrap for the old-glibc root
#   slurm   a private single-node Slurm cluster for the cluster test
# Safe to run again: packages already installed are skipped without calling apt.
set -euo pipefail

packages_of() {
  case "$1" in
    main) echo build-essential cmake ninja-build pkg-config \
               libeigen3-dev libsundials-dev libxml2-dev libzip-dev zipcmp zipmerge ziptool zip \
               gnuplot-nox ;;
    test) echo googletest libgtest-dev libgmock-dev libbenchmark-dev clang-format clang-tidy \
               binutils unzip git libxml2-utils ;;
    clang) echo clang-14 libclang-rt-14-dev ;;
    dist) echo g++-mingw-w64-x86-64-posix binutils-mingw-w64-x86-64 wine wine64 debootstrap \
               dpkg-dev ;;
    slurm) echo slurmctld slurmd slurm-client munge ;;
    *) echo "install-deps: unknown set '$1' (main, test, clang, dist, slurm)" >&2; return 2 ;;
  esac
}

sets=("$@")
[ ${#sets[@]} -gt 0 ] || sets=(main)
packages=()
for set in "${sets[@]}"; do
  list=$(packages_of "$set") || exit 2
  # shellcheck disable=SC2206
  packages+=($list)
done

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi

# The distribution build builds SUNDIALS from its Debian source package (apt-get source), which
# needs deb-src entries: the same URIs and suites as the existing binary ones.
if [[ " ${sets[*]} " == *" dist "* ]] &&
   ! grep -rqsE '^(Types:.*deb-src|deb-src )' /etc/apt/sources.list /etc/apt/sources.list.d/; then
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources |
      $sudo tee /etc/apt/sources.list.d/flm-fmu-deb-src.sources >/dev/null
  else
    sed -n 's/^deb /deb-src /p' /etc/apt/sources.list | $sudo tee /etc/apt/sources.list.d/flm-fmu-deb-src.list >/dev/null
  fi
  echo "install-deps: added deb-src entries for the Debian source packages"
  $sudo apt-get update -q
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep 'install ok installed' >/dev/null || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages of '${sets[*]}' present"
  exit 0
fi
echo "install-deps (${sets[*]}): installing ${missing[*]}"
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
