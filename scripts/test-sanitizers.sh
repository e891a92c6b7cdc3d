#!/usr/bin/env bash
# Builds bis with AddressSanitizer, LeakSanitizer and UBSan in build-asan/
# and runs the whole test suite there: about 20 minutes from scratch on 2
# cores (15 of them the build), a few when incremental. scripts/test.sh runs it after the normal
# suite; extra arguments go to ctest (e.g. -L reliability). Any sanitizer
# report fails the test that triggered it.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"
jobs=${BIS_BUILD_JOBS:-$(nproc)}
# -O1: the sanitizers' recommended level; builds in half the time of -O2.
cmake -S "$root" -B "$root/build-asan" -G Ninja -DCMAKE_BUILD_TYPE=None \
  -DCMAKE_C_FLAGS=-O1 -DCMAKE_CXX_FLAGS=-O1 -DBIS_SANITIZE=ON \
  -DBIS_BUILD_BENCHMARKS=OFF -DBIS_WITH_MPI=ON
cmake --build "$root/build-asan" -j "$jobs"
# handle_segv/handle_abort=0: the fault fixtures crash on purpose inside
# isolated workers, and the host must see the real signal (CRASHED, "killed
# by signal 11"), not ASan's exit code. halt_on_error: the first report
# fails the test. LeakSanitizer runs in every process but those of mpirun
# (tests/host/distributed_test.cc says why).
export ASAN_OPTIONS="handle_segv=0:handle_abort=0:detect_leaks=1:halt_on_error=1:abort_on_error=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# The headless-Chromium tests run in the normal pass only: what they check
# is the browser drawing pages that bis wrote, and Chromium is not
# instrumented; writing those pages stays covered here by the report and
# replay tests that run in-process. Replay3d and Glance are not built here
# (tests/host/CMakeLists.txt); ReportBrowser shares its program with those
# report tests. The whole robustness track (RobustnessTrack: 117,000
# episodes, 75 s in the normal pass) runs there only too: its parts (the
# search, the sweeps, the degradation, the page) run here in their own
# smaller tests.
ctest --test-dir "$root/build-asan" -j "$(nproc)" --output-on-failure \
  -E '^(ReportBrowser|Replay3d|RobustnessTrack)\.' "$@"
