#!/usr/bin/env bash
# Installs what is missing, builds bis and runs the main job: the paper's
# benchmark swept in full and its hybrid-score leaderboard.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh"
cd "$root"
build/bin/bis leaderboard "$@"
