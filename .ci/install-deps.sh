#!/usr/bin/env bash
# Installs what flm-fmu needs on a fresh Debian 12 machine (Debian packages only).
# Safe to run again: apt-get skips what is already there.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libsundials-dev libxml2-dev libxml2-utils
  libzip-dev zipcmp zipmerge ziptool zip unzip
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox clang-format binutils
  clang-14 libclang-rt-14-dev   # libFuzzer and ThreadSanitizer trees (tests/fuzz, tests/hardening)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages present"
  exit 0
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
