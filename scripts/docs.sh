#!/usr/bin/env bash
# Builds the SDK's API reference (docs/Doxyfile: the headers of
# platform/include/bis/, with docs/sdk-guide.md as the front page) into
# OUTDIR/html, default build/docs. Fails, listing every warning, when
# Doxygen warns at all (an undocumented entity, a broken reference); on
# success prints the path of index.html. Needs doxygen 1.9 or later.
#   scripts/docs.sh [OUTDIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$root/build/docs}
if ! command -v doxygen > /dev/null; then
  echo "docs.sh: doxygen not found (Debian: apt-get install doxygen)" >&2
  exit 1
fi
version=$(sed -n 's/^project(bis VERSION \([0-9][0-9.]*\).*/\1/p' \
  "$root/CMakeLists.txt")
if [ -z "$version" ]; then
  echo "docs.sh: no 'project(bis VERSION x.y.z' line in CMakeLists.txt" >&2
  exit 1
fi
mkdir -p "$out"
out=$(cd "$out" && pwd)
# Doxygen splits an expanded $(VAR) at blanks, whatever the quoting.
case "$root$out" in
  *[[:space:]]*)
    echo "docs.sh: Doxygen cannot take paths with blanks: '$root', '$out'" >&2
    exit 1
    ;;
esac
export BIS_SOURCE_DIR=$root BIS_DOCS_OUT=$out BIS_VERSION=$version
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# With QUIET = YES Doxygen prints nothing but warnings (shown as "error:"
# under FAIL_ON_WARNINGS), so any output at all fails the build.
status=0
(cd "$root" && doxygen docs/Doxyfile) > "$log" 2>&1 || status=$?
if [ "$status" -ne 0 ] || [ -s "$log" ]; then
  cat "$log" >&2
  count=$(grep -c -E '(warning|error):' "$log" || true)
  echo "docs.sh: doxygen failed (exit $status, $count warnings)" >&2
  exit 1
fi
echo "$out/html/index.html"
