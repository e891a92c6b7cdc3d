#!/usr/bin/env bash
# Builds a libFuzzer target in its own clang configuration and runs it for
# a bounded number of inputs (and time) over its seed corpus.
#   fuzz/run_fuzz.sh [BUILD_DIR] [RUNS] [PLUGIN_DIR] [TARGET]
# BUILD_DIR defaults to build-fuzz, RUNS to 20000, PLUGIN_DIR (the bundled
# plugins the experiments are checked against) to build/lib/bis/plugins.
# TARGET is one of
#   inputs (the default): bis_fuzz_inputs over tests/fuzz/corpus and the
#          malformed fixtures;
#   urdf:  bis_fuzz_urdf over the bundled robots/*.urdf and
#          tests/fixtures/urdf, for at most BIS_FUZZ_SECONDS seconds
#          (default 20).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build-fuzz}
runs=${2:-20000}
plugins=${3:-$root/build/lib/bis/plugins}
target=${4:-inputs}
jobs=${BIS_FUZZ_BUILD_JOBS:-2}

case "$target" in
  inputs)
    seeds=("$root/tests/fuzz/corpus" "$root/tests/fixtures/inputs/scenarios"
           "$root/tests/fixtures/inputs/experiments")
    bounds=() ;;
  urdf)
    seeds=("$root/robots" "$root/tests/fixtures/urdf")
    bounds=(-max_total_time="${BIS_FUZZ_SECONDS:-20}") ;;
  *)
    echo "run_fuzz.sh: unknown target '$target' (inputs or urdf)" >&2
    exit 2 ;;
esac

if [ ! -f "$build/CMakeCache.txt" ]; then
  # -O1 with line tables: libFuzzer's recommended level, and enough for
  # the sanitizers' stack traces; a third less compile time than -O2 -g.
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=None \
    "-DCMAKE_C_FLAGS=-O1 -gline-tables-only -DNDEBUG" \
    "-DCMAKE_CXX_FLAGS=-O1 -gline-tables-only -DNDEBUG" \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DBIS_FUZZ=ON \
    -DBIS_BUILD_TESTS=OFF -DBIS_BUILD_BENCHMARKS=OFF >/dev/null
fi
cmake --build "$build" --target "bis_fuzz_$target" -j "$jobs" >/dev/null

corpus=$(mktemp -d)
trap 'rm -rf "$corpus"' EXIT
export BIS_FUZZ_PLUGIN_DIR=$plugins
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
"$build/bin/bis_fuzz_$target" -runs="$runs" ${bounds[@]+"${bounds[@]}"} \
  -max_len=8192 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  "$corpus" "${seeds[@]}"
