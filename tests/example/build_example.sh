#!/usr/bin/env bash
# Installs bis to a temporary prefix, builds examples/custom_controller
# against the installed package (find_package(bis CONFIG REQUIRED)) and runs
# the installed `bis run` with the example's plugin.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$build_dir/tests/scratch/example
rm -rf "$work"
mkdir -p "$work"
# Show a step's log only when it fails.
step() {
  local log=$1
  shift
  "$@" > "$log" 2>&1 || { cat "$log"; exit 1; }
}
step "$work/install.log" cmake --install "$build_dir" --prefix "$work/prefix"
step "$work/configure.log" cmake -S "$source_dir/examples/custom_controller" \
  -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release
step "$work/build.log" cmake --build "$work/build"
"$work/prefix/bin/bis" plugins --plugins="$work/build/cautious_ssa.so" \
  > "$work/plugins.txt"
grep -q "cautious_ssa 1.0.0" "$work/plugins.txt" ||
  { echo "cautious_ssa not listed:"; cat "$work/plugins.txt"; exit 1; }
"$work/prefix/bin/bis" run --plugins="$work/build/cautious_ssa.so" \
  --controller=cautious_ssa --param speed_gain=2 --robot=ball3d \
  --out="$work/result.binpb"
