#!/usr/bin/env bash
# The CI check of a bis plugin: builds the plugin project against the
# installed bis package (find_package(bis CONFIG)), sweeps an experiment
# with it and compares the result with a committed golden result
# (`bis diff`). Exit 0: the same results; 1: results changed (the changed
# metrics are printed, one per line) or a step failed; 2: bad usage or an
# unreadable file.
#
#   check.sh [--update] PLUGIN_DIR EXPERIMENT GOLDEN
#
#   --update     write the sweep's result to GOLDEN instead of comparing
#                (the first time, and after an intended change)
#
# Environment:
#   BIS_PREFIX      where bis is installed (default: /usr, the package's
#                   prefix, or the prefix of the `bis` on PATH)
#   BIS_CI_WORK     work folder (default: a new temporary folder)
#   BIS_DIFF_FLAGS  extra `bis diff` flags, e.g. "--rtol=1e-9" when the
#                   golden was written by another compiler (default: exact)
set -euo pipefail
update=0
if [ "${1:-}" = "--update" ]; then
  update=1
  shift
fi
if [ $# -ne 3 ]; then
  echo "usage: check.sh [--update] PLUGIN_DIR EXPERIMENT GOLDEN" >&2
  exit 2
fi
plugin_dir=$1
experiment=$2
golden=$3
if [ -z "${BIS_PREFIX:-}" ]; then
  if [ -x /usr/bin/bis ]; then
    BIS_PREFIX=/usr
  elif command -v bis > /dev/null; then
    BIS_PREFIX=$(cd "$(dirname "$(command -v bis)")/.." && pwd)
  else
    echo "check.sh: bis is not installed (install the bis package, or set" \
      "BIS_PREFIX)" >&2
    exit 2
  fi
fi
# Absolute paths: cmake and bis run from other folders.
abs() {
  local dir
  dir=$(cd "$(dirname "$1")" 2> /dev/null && pwd) ||
    { echo "check.sh: $(dirname "$1"): no such folder" >&2; exit 2; }
  echo "$dir/$(basename "$1")"
}
[ -d "$BIS_PREFIX" ] || { echo "check.sh: $BIS_PREFIX: no such folder" >&2; exit 2; }
BIS_PREFIX=$(cd "$BIS_PREFIX" && pwd)
bis=$BIS_PREFIX/bin/bis
[ -x "$bis" ] || { echo "check.sh: $bis: not an executable" >&2; exit 2; }
[ -f "$plugin_dir/CMakeLists.txt" ] ||
  { echo "check.sh: $plugin_dir: no CMakeLists.txt" >&2; exit 2; }
[ -f "$experiment" ] || { echo "check.sh: $experiment: no such file" >&2; exit 2; }
if [ $update -eq 0 ] && [ ! -f "$golden" ]; then
  echo "check.sh: $golden: no such file (write it with --update)" >&2
  exit 2
fi
plugin_dir=$(cd "$plugin_dir" && pwd)
experiment=$(abs "$experiment")
golden=$(abs "$golden")
if [ -n "${BIS_CI_WORK:-}" ]; then
  mkdir -p "$BIS_CI_WORK"
  work=$(cd "$BIS_CI_WORK" && pwd)
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi

# Show a step's log only when it fails.
step() {
  local name=$1 log=$work/$1.log
  shift
  if ! "$@" > "$log" 2>&1; then
    cat "$log" >&2
    echo "check.sh: $name failed" >&2
    exit 1
  fi
}
"$bis" --version | sed -n 1p
step configure cmake -S "$plugin_dir" -B "$work/build" \
  -DCMAKE_PREFIX_PATH="$BIS_PREFIX" -DCMAKE_BUILD_TYPE=Release
step build cmake --build "$work/build" -j "$(nproc)"
# The plugins are the shared libraries that export bis's entry symbol.
plugins=$(find "$work/build" -name '*.so' -not -path '*/CMakeFiles/*' |
  sort | while read -r so; do
    if nm -D --defined-only "$so" 2> /dev/null |
      awk '$3 == "bis_plugin_library" { found = 1 } END { exit !found }'; then
      echo "$so"
    fi
  done | paste -sd, -)
[ -n "$plugins" ] ||
  { echo "check.sh: the build made no bis plugin (no .so exports bis_plugin_library)" >&2; exit 1; }

step sweep "$bis" sweep --plugins="$plugins" --experiment="$experiment" \
  --out="$work/result.binpb" --force
if [ $update -eq 1 ]; then
  cp "$work/result.binpb" "$golden"
  echo "check.sh: wrote $golden"
  exit 0
fi
status=0
# shellcheck disable=SC2086 # BIS_DIFF_FLAGS is a list of flags
"$bis" diff ${BIS_DIFF_FLAGS:-} "$golden" "$work/result.binpb" \
  > "$work/diff.txt" 2>&1 || status=$?
case $status in
  0)
    echo "check.sh: results equal $golden"
    ;;
  1)
    echo "check.sh: results differ from $golden:"
    cat "$work/diff.txt"
    # A GitHub Actions annotation; other services print it as a plain line.
    echo "::error file=$golden::$(tail -1 "$work/diff.txt") against the" \
      "golden result (check.sh --update after an intended change)"
    exit 1
    ;;
  *)
    cat "$work/diff.txt" >&2
    exit 2
    ;;
esac
