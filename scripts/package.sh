#!/usr/bin/env bash
# Builds the Debian package bis_<version>_<arch>.deb (cmake/Packaging.cmake):
# installs what is missing and builds bis in build/ (scripts/build.sh), then
# runs CPack there. Prints the package's path.
#   scripts/package.sh [OUTDIR]     (default build/package)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$root/build/package}
"$root/scripts/build.sh"
mkdir -p "$out"
out=$(cd "$out" && pwd)
# CPack stages the install under OUTDIR/_CPack_Packages; the .deb lands in
# OUTDIR. dpkg-shlibdeps (dpkg-dev) computes the runtime dependencies.
(cd "$root/build" && cpack -G DEB -B "$out" > "$out/cpack.log") ||
  { cat "$out/cpack.log" >&2; exit 1; }
deb=$(ls -t "$out"/bis_*.deb | head -1)
echo "$deb"
