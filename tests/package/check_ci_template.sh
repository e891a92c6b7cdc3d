#!/usr/bin/env bash
# The CI template (examples/ci/check.sh) run against the Debian package that
# tests/package/check_package.sh unpacked: it passes with the example plugin
# unchanged, fails (exit 1, printing the changed metrics) after a deliberate
# change to the plugin, and refuses a missing golden file (exit 2).
#   check_ci_template.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build_dir=$1
source_dir=$2
prefix=$build_dir/tests/scratch/package/root/usr
work=$build_dir/tests/scratch/ci_template
rm -rf "$work"
mkdir -p "$work"
fail() {
  echo "check_ci_template: $*" >&2
  exit 1
}
[ -x "$prefix/bin/bis" ] || fail "no unpacked package at $prefix"
check=$source_dir/examples/ci/check.sh
experiment=$source_dir/examples/ci/ci.experiment
golden=$source_dir/examples/ci/golden.binpb
run_check() {  # run_check NAME PLUGIN_DIR [GOLDEN]: output in NAME.out
  local name=$1 plugin=$2 gold=${3:-$golden} status=0
  BIS_PREFIX=$prefix BIS_CI_WORK=$work/$name \
    "$check" "$plugin" "$experiment" "$gold" > "$work/$name.out" 2>&1 ||
    status=$?
  echo "$status"
}

# Unchanged: the committed golden result is reproduced exactly.
status=$(run_check unchanged "$source_dir/examples/custom_controller")
[ "$status" -eq 0 ] || {
  cat "$work/unchanged.out"
  fail "check.sh failed (exit $status) on the unchanged example; after an" \
    "intended change regenerate the golden: examples/ci/check.sh --update" \
    "examples/custom_controller examples/ci/ci.experiment" \
    "examples/ci/golden.binpb (with the packaged bis)"
}
grep -q "^check.sh: results equal" "$work/unchanged.out" ||
  fail "no 'results equal' line: $(cat "$work/unchanged.out")"

# A deliberate change: the speed-dependent margin doubled.
cp -r "$source_dir/examples/custom_controller" "$work/changed_src"
src=$work/changed_src/cautious_ssa.cc
sed -i 's/-(eta_ + speed_gain_ \* approach)/-(eta_ + 2 * speed_gain_ * approach)/' \
  "$src"
grep -q "2 \* speed_gain_" "$src" || fail "the deliberate change did not apply"
status=$(run_check changed "$work/changed_src")
[ "$status" -eq 1 ] || {
  cat "$work/changed.out"
  fail "check.sh gave exit $status on a changed plugin, expected 1"
}
grep -q "^check.sh: results differ from $golden:" "$work/changed.out" ||
  fail "no 'results differ' line: $(cat "$work/changed.out")"
# The changed metrics, one per line, with old and new values.
metrics=$(grep -cE '^(episode|aggregate) .*: [a-z_]+ [-0-9.e+]+ -> [-0-9.e+]+' \
  "$work/changed.out" || true)
[ "$metrics" -gt 0 ] || fail "no changed metric printed: $(cat "$work/changed.out")"
grep -q "speed_gain=1" "$work/changed.out" ||
  fail "the configurations the change moves are not named"
if grep -q "speed_gain=0}" "$work/changed.out"; then
  fail "speed_gain=0 differs, which the change cannot move"
fi
grep -q "^::error file=$golden::" "$work/changed.out" || fail "no annotation"

# A missing golden file is bad usage, not a difference.
status=$(run_check missing "$source_dir/examples/custom_controller" \
  "$work/no_such_golden.binpb")
[ "$status" -eq 2 ] || fail "exit $status for a missing golden, expected 2"
grep -q "no such file (write it with --update)" "$work/missing.out" ||
  fail "unclear message for a missing golden: $(cat "$work/missing.out")"
echo "check_ci_template: unchanged passes, changed fails with $metrics" \
  "changed metrics, missing golden refused"
