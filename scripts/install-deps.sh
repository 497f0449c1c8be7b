#!/usr/bin/env bash
# Installs the Debian packages nsprc needs to build, test and plot. Idempotent: does nothing when
# every package is already installed. Needs root (or sudo) only when something is missing.
#
#   scripts/install-deps.sh             the build, the tests, the plots
#   scripts/install-deps.sh sanitizers  and the AddressSanitizer and UBSan runtimes (GCC's)
#   scripts/install-deps.sh fuzzers     and clang with libFuzzer and llvm-symbolizer
set -euo pipefail

packages=(
  build-essential cmake
  libsundials-dev libeigen3-dev libcli11-dev nlohmann-json3-dev libtomlplusplus-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
)
for group in "$@"; do
  case "$group" in
    sanitizers) packages+=(libasan8 libubsan1) ;;
    fuzzers) packages+=(clang-14 libclang-rt-14-dev llvm-14) ;;
    *) echo "error: unknown package group '$group' (sanitizers, fuzzers)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "Installing: ${missing[*]}"
as_root=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "error: run as root (or install sudo) to install ${missing[*]}" >&2; exit 1; }
  as_root=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
