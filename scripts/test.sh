#!/usr/bin/env bash
# Installs what is missing, builds bis and runs the whole test suite, then
# runs it again under AddressSanitizer, LeakSanitizer and UBSan
# (scripts/test-sanitizers.sh, in build-asan/: about 20 more minutes from
# scratch on two cores, a few when incremental). BIS_SKIP_SANITIZERS=1 skips
# that second pass for a quick local loop.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/build.sh"
ctest --test-dir "$root/build" -j "$(nproc)" --output-on-failure
if [ "${BIS_SKIP_SANITIZERS:-0}" != "1" ]; then
  "$root/scripts/test-sanitizers.sh"
fi
