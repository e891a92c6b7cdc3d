#!/usr/bin/env bash
# The Debian package, checked the way a user meets it: CPack builds it from
# the build folder, dpkg-deb -x unpacks it into a temporary root, and from
# there the packaged bis lists and loads its own plugins, sweeps its own
# smoke experiment to the committed golden result, and an out-of-tree plugin
# (examples/custom_controller) builds against the packaged CMake files and
# runs. The declared dependencies (dpkg-deb -I) must be exactly the Debian
# packages of the libraries the packaged ELF files link (readelf's NEEDED,
# resolved by ldd, owned per dpkg -S), plus the SDK's Eigen. The control
# file names a Maintainer, and /usr/share/doc/bis/copyright is in Debian's
# machine-readable format with stanzas that match LICENSE, the original's
# licence and the pinned three.js.
#   check_package.sh BUILD_DIR SOURCE_DIR
# Leaves the unpacked root in BUILD_DIR/tests/scratch/package/root for the
# CI template's test (tests/package/check_ci_template.sh).
set -euo pipefail
build_dir=$1
source_dir=$2
work=$build_dir/tests/scratch/package
rm -rf "$work"
mkdir -p "$work"
fail() {
  echo "check_package: $*" >&2
  exit 1
}
# Show a step's log only when it fails.
step() {
  local log=$1
  shift
  "$@" > "$log" 2>&1 || { cat "$log"; fail "step failed: $*"; }
}

step "$work/cpack.log" cpack -G DEB -B "$work/deb" --config "$build_dir/CPackConfig.cmake"
debs=("$work"/deb/*.deb)
[ ${#debs[@]} -eq 1 ] || fail "expected one .deb, got: ${debs[*]}"
deb=${debs[0]}
version=$(dpkg-deb -f "$deb" Version)
arch=$(dpkg-deb -f "$deb" Architecture)
[ "$(basename "$deb")" = "bis_${version}_${arch}.deb" ] ||
  fail "package file $(basename "$deb"), expected bis_${version}_${arch}.deb"
[ "$arch" = "$(dpkg --print-architecture)" ] || fail "architecture $arch"

dpkg-deb -x "$deb" "$work/root"
prefix=$work/root/usr
bis=$prefix/bin/bis

# What the package holds.
for f in bin/bis include/bis/plugin_abi.h include/bis/plugin.hpp \
  include/bis/qp.hpp lib/cmake/bis/bisConfig.cmake \
  lib/cmake/bis/bisConfigVersion.cmake lib/cmake/bis/bisTargets.cmake \
  lib/cmake/bis/BisPlugin.cmake share/bis/scenarios/smoke.experiment \
  share/bis/scenarios/table1.experiment share/bis/scenarios/original/LICENSE \
  share/doc/bis/CHANGELOG.md share/doc/bis/versioning.md; do
  [ -e "$prefix/$f" ] || fail "the package has no /usr/$f"
done
for p in "$build_dir"/lib/bis/plugins/*.so; do
  [ -e "$prefix/lib/bis/plugins/$(basename "$p")" ] ||
    fail "bundled plugin $(basename "$p") is not in the package"
done
# (No `| grep -q` in this script: under pipefail, grep's early exit can fail
# the writer with SIGPIPE.)
stray=$(cd "$work/root" && find . -path '*/tests/*' -o -name '*bench*')
[ -z "$stray" ] || fail "test or benchmark files in the package: $stray"

# The licence, as Debian wants it: a Maintainer with an address in the
# control file, and /usr/share/doc/bis/copyright in the machine-readable
# format whose stanzas still describe the tree (cmake/debian/copyright).
maintainer=$(dpkg-deb -f "$deb" Maintainer)
name_address='^[^<>]+ <[^<>@ ]+@[^<> ]+>$'
[[ "$maintainer" =~ $name_address ]] ||
  fail "the control file's Maintainer is '$maintainer', not 'Name <address>'"
copyright=$prefix/share/doc/bis/copyright
[ -f "$copyright" ] && [ ! -L "$copyright" ] ||
  fail "the package has no /usr/share/doc/bis/copyright"
[ "$(stat -c %a "$copyright")" = 644 ] ||
  fail "/usr/share/doc/bis/copyright has mode $(stat -c %a "$copyright")"
format=https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/
[ "$(sed -n 1p "$copyright")" = "Format: $format" ] ||
  fail "the copyright file's first line is not the copyright format 1.0's"
# Each stanza on one line: "Files: a b Copyright: c License: d Comment: e".
stanzas=$(awk 'BEGIN { RS = "" } { gsub(/\n /, " "); gsub(/\n/, " "); print }' \
  "$copyright")
field() {  # the value of field $2 in stanza $1
  sed -E "s/^(.* )?$2: //; s/ [A-Z][A-Za-z-]*: .*//" <<< "$1"
}
files_of() {  # the Files stanza whose patterns include $1
  local s
  while read -r s; do
    read -ra pats <<< "$(field "$s" Files)"
    for p in "${pats[@]}"; do
      [ "$p" = "$1" ] && { echo "$s"; return; }
    done
  done < <(grep '^Files: ' <<< "$stanzas")
  fail "the copyright file has no Files stanza for $1"
}
notice() {  # a licence text with its lines joined, paragraphs by one space
  sed 's/ \. / /g' | tr -s ' \n' '  ' | sed 's/^ //; s/ $//'
}
project=$(files_of '*')
[ "Copyright (c) $(field "$project" Copyright)" = \
  "$(sed -n 3p "$source_dir/LICENSE")" ] ||
  fail "Files: *'s Copyright is not LICENSE's"
original=$(files_of 'scenarios/original/scenario_*.binpb')
[ "Copyright (c) $(field "$original" Copyright)" = \
  "$(sed -n 3p "$source_dir/scenarios/original/LICENSE")" ] ||
  fail "the original's stanza has not scenarios/original/LICENSE's copyright"
three=$(files_of web/node_modules/three/build/three.module.min.js)
three_pin=$(sed -n 's/.*"three": *"\([^"]*\)".*/\1/p' \
  "$source_dir/web/package.json")
[[ "$three" == *"three.js $three_pin,"* ]] ||
  fail "the three.js stanza does not name the pinned version $three_pin"
want=$(sed -n 's/^Copyright © //p' \
  "$source_dir/web/node_modules/three/LICENSE")
[ "$(field "$three" Copyright)" = "$want" ] ||
  fail "the three.js stanza's Copyright is not its LICENSE's ('$want')"
grep -aq "SPDX-License-Identifier: MIT" "$bis" ||
  fail "the packaged bis does not carry three.js's licence header"
# Every pattern still matches a file of the tree (three.js's after npm ci),
# and every licence a stanza names has its text (Expat's: LICENSE's notice,
# word for word).
while read -r s; do
  read -ra pats <<< "$(field "$s" Files)"
  for p in "${pats[@]}"; do
    [ "$p" = '*' ] || compgen -G "$source_dir/$p" > /dev/null ||
      fail "the copyright file's Files pattern $p matches nothing"
  done
  name=$(field "$s" License)
  text=$(grep -E "^License: $name " <<< "$stanzas") ||
    fail "the copyright file names licence $name without its text"
  [ "$name" != Expat ] || [ "$(notice <<< "${text#License: "$name" }")" = \
    "$(sed 1,3d "$source_dir/LICENSE" | notice)" ] ||
    fail "the text of licence $name is not LICENSE's permission notice"
done < <(grep '^Files: ' <<< "$stanzas")

# The packaged bis, from the unpacked root.
"$bis" --version > "$work/version.txt"
first=$(sed -n 1p "$work/version.txt")
[[ "$first" == "bis $version "* ]] ||
  fail "bis --version says '$first', package $version"
"$bis" plugins > "$work/plugins.txt"
for name in ball3d arm4dof ssa sss bfm nullspace heuristic_human; do
  grep -q "^  $name " "$work/plugins.txt" ||
    fail "bis plugins does not list $name"
done
step "$work/smoke.log" "$bis" sweep --jobs=2 \
  --experiment="$prefix/share/bis/scenarios/smoke.experiment" \
  --out="$work/smoke.binpb"
# Its plugins are the package's, not the build tree's.
grep -aq "$prefix/lib/bis/plugins/" "$work/smoke.binpb" ||
  fail "the sweep's provenance names no plugin under $prefix/lib/bis/plugins"
if grep -aq "$build_dir/lib/bis/plugins/" "$work/smoke.binpb"; then
  fail "the packaged bis loaded plugins from the build tree"
fi
step "$work/smoke_diff.log" "$bis" diff \
  "$source_dir/results/golden/smoke.binpb" "$work/smoke.binpb"

# The Python module (in a build with it) from the package's dist-packages.
python=0
if [ -d "$build_dir/python/bis" ]; then
  python=1
  for f in __init__.py __init__.pyi py.typed; do
    [ -e "$prefix/lib/python3/dist-packages/bis/$f" ] ||
      fail "the package has no /usr/lib/python3/dist-packages/bis/$f"
  done
  [ -e "$prefix/lib/bis/python/bis_python_bridge.so" ] ||
    fail "the package has no Python bridge (/usr/lib/bis/python)"
fi
[ $python -eq 0 ] || PYTHONPATH=$prefix/lib/python3/dist-packages /usr/bin/python3 -c "
import bis, sys
r = bis.load(sys.argv[1])
assert bis.__file__.startswith(sys.argv[2]), bis.__file__
assert len(r.episodes) == len(r) > 0
" "$work/smoke.binpb" "$prefix/" > "$work/python.log" 2>&1 ||
  { cat "$work/python.log"; fail "import bis from the package failed"; }
# A Python controller through the packaged bridge.
[ $python -eq 0 ] || step "$work/python_run.log" "$bis" run \
  --python="$source_dir/examples/python_controller/ssa.py:Ssa" \
  --controller=py_ssa --robot=scara --out="$work/python_run.binpb"

# A third-party plugin against the packaged SDK.
step "$work/example_configure.log" cmake -S \
  "$source_dir/examples/custom_controller" -B "$work/example" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release
grep -q "$prefix/lib/cmake/bis" "$work/example/CMakeCache.txt" ||
  fail "the example did not find the packaged bis"
step "$work/example_build.log" cmake --build "$work/example"
"$bis" plugins --plugins="$work/example/cautious_ssa.so" > "$work/example.txt"
grep -q "^  cautious_ssa 1.0.0" "$work/example.txt" ||
  fail "cautious_ssa is not listed"
step "$work/example_run.log" "$bis" run \
  --plugins="$work/example/cautious_ssa.so" --controller=cautious_ssa \
  --param speed_gain=2 --robot=ball3d --out="$work/example.binpb"

# Declared dependencies against what the ELF files link.
depends=$(dpkg-deb -f "$deb" Depends)
[ -n "$depends" ] || fail "the package declares no dependency"
declared=$(echo "$depends" | tr ',|' '\n\n' | sed 's/(.*)//; s/ //g' |
  grep . | sort -u)
owner() {  # the Debian package of a library file, trying /usr-merged paths
  local path=$1 real
  real=$(readlink -f "$path")
  for p in "$path" "$real" "${real#/usr}" "/usr$real"; do
    if dpkg -S "$p" > /dev/null 2>&1; then
      dpkg -S "$p" 2> /dev/null | head -1 | cut -d: -f1
      return
    fi
  done
  fail "no Debian package owns $path"
}
linked=$(
  find "$work/root" -type f | while read -r f; do
    [[ $(file -b "$f") == ELF* ]] || continue
    needed=$(readelf -d "$f" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
    for lib in $needed; do
      # "libx.so.1 => /path (addr)", or "/path/ld-linux.so.2 (addr)".
      path=$(ldd "$f" | awk -v l="$lib" '
        $1 == l { print $3; exit }
        $1 ~ ("/" l "$") { print $1; exit }')
      [ -n "$path" ] && [ "$path" != "not" ] ||
        fail "$f: $lib is not found by ldd"
      owner "$path"
    done
  done | sort -u
)
[ -n "$linked" ] || fail "no linked library found"
for p in $linked; do
  grep -qx "$p" <<< "$declared" ||
    fail "the package links a library of $p but does not depend on it" \
      "(Depends: $depends)"
done
grep -q "find_dependency(Eigen3" "$prefix/lib/cmake/bis/bisConfig.cmake" ||
  fail "bisConfig.cmake no longer needs Eigen3: revisit Depends"
# What no ELF file shows: the SDK's Eigen, and the Python module's
# interpreter (the one its file name is built for) and NumPy.
unlinked=libeigen3-dev
if [ $python -eq 1 ]; then
  unlinked=$(printf '%s\n' libeigen3-dev python3 python3-numpy)
  module=$(cd "$prefix/lib/python3/dist-packages/bis" && ls _bis.cpython-*.so)
  tag=${module#_bis.cpython-}
  tag=${tag%%-*}  # e.g. 311
  want="python3 (>= ${tag:0:1}.${tag:1}), python3 (<< ${tag:0:1}.$((${tag:1} + 1)))"
  [[ "$depends" == *"$want"* ]] ||
    fail "the module is built for Python ${tag:0:1}.${tag:1}: Depends lacks '$want' ($depends)"
fi
for p in $unlinked; do
  grep -qx "$p" <<< "$declared" || fail "Depends lacks $p ($depends)"
done
for p in $declared; do
  grep -qx "$p" <<< "$unlinked" && continue
  grep -qx "$p" <<< "$linked" ||
    fail "Depends names $p, which no packaged file links (Depends: $depends)"
done
dpkg-deb -I "$deb" > "$work/info.txt"
echo "package: $deb"
grep -E '^ (Package|Version|Architecture|Depends):' "$work/info.txt"
