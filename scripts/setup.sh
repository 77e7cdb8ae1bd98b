#!/usr/bin/env bash
# Set-up on Debian 12: install the Debian packages the project needs (when
# missing), then configure and build (LAMMPS is built once and cached outside
# the clone, see cmake/PinnedLammps.cmake). Usage: scripts/setup.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}

packages=(build-essential cmake git xz-utils libopenmpi-dev openmpi-bin libfftw3-dev
          libpng-dev zlib1g-dev libgtest-dev libgmock-dev python3 python3-numpy
          python3-matplotlib python3-pytest)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  sudo=""
  if [ "$(id -u)" != 0 ]; then
    if command -v sudo >/dev/null; then sudo=sudo; else
      echo "setup: not root and no sudo: install these packages, then run again: ${missing[*]}" >&2
      exit 1
    fi
  fi
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" --parallel "$jobs"
echo "setup: done. To use the decks:  . $build/env.sh"
