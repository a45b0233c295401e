#!/usr/bin/env bash
# Installs the Debian packages scm needs (only those missing), then configures and builds
# scm in ./build (Release). Idempotent: a second run installs nothing and rebuilds only
# what changed. Run as root on Debian 12 (or with sudo available).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(g++ cmake ninja-build pkg-config
  libembree-dev libtbb-dev libeigen3-dev libassimp-dev
  libopenvdb-dev libboost-iostreams-dev zlib1g-dev python3-imath
  libbenchmark-dev libgtest-dev libgmock-dev
  nlohmann-json3-dev libcli11-dev libpng-dev libfftw3-dev
  libopenvdb-tools python3-matplotlib
  python3-dev pybind11-dev python3-pytest python3-distributed
  libgdal-dev gdal-bin libmujoco-dev)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "scm setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
