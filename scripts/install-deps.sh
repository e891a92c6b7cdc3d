#!/usr/bin/env bash
# Installs the Debian 12 packages that bis needs to build, test and benchmark,
# then the pinned three.js (web/package.json, web/package-lock.json) into
# web/node_modules, which the build embeds in the replay page.
# Idempotent: packages already installed are skipped, and npm runs only when
# web/node_modules lacks the pinned three; run as root (or via sudo).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

packages=(
  build-essential cmake ninja-build pkg-config git
  dpkg-dev file
  clang-format
  doxygen
  clang libclang-rt-14-dev
  libeigen3-dev
  libboost-dev libboost-filesystem-dev
  libfcl-dev libccd-dev liboctomap-dev
  libprotobuf-dev protobuf-compiler
  libgflags-dev
  nlohmann-json3-dev
  libpagmo-dev
  liburdfdom-dev liborocos-kdl-dev libkdl-parser-dev libtinyxml2-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  python3-dev pybind11-dev python3-numpy python3-pytest python3-pandas
  libopenmpi-dev openmpi-bin
  time
  chromium
  zlib1g-dev
)
# npm for three.js. Only when there is none: nodesource's nodejs bundles its
# own npm and conflicts with Debian's npm package.
if ! command -v npm >/dev/null 2>&1; then
  packages+=(npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# three.js at the version web/package.json pins, unless it is there already.
web=$root/web
version_of() { node -p 'require(process.argv[1]).version' "$1"; }
pinned=$(node -p 'require(process.argv[1]).dependencies.three' \
  "$web/package.json")
installed=""
if [ -f "$web/node_modules/three/package.json" ]; then
  installed=$(version_of "$web/node_modules/three/package.json")
fi
if [ "$installed" = "$pinned" ]; then
  echo "install-deps: three $pinned already in web/node_modules"
else
  echo "install-deps: fetching three $pinned into web/node_modules (npm ci)"
  npm_ci=(npm ci --prefix "$web" --no-audit --no-fund)
  if [ "$(id -u)" -eq 0 ] && [ -n "${SUDO_USER:-}" ] &&
    [ "$SUDO_USER" != root ]; then
    # Run via sudo: node_modules belongs to the user who asked, not root.
    sudo -u "$SUDO_USER" -H "${npm_ci[@]}"
  else
    "${npm_ci[@]}"
  fi
fi
