#!/usr/bin/env bash
# Installs what is missing, then configures and builds bis (Release) in
# build/. Safe to re-run: each step skips what is already done.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"
jobs=${BIS_BUILD_JOBS:-$(nproc)}
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DBIS_WITH_MPI=ON
cmake --build "$root/build" -j "$jobs"
