#!/usr/bin/env bash
# Builds dqlcs in a separate tree - Debug by default, or another build type and compiler - and
# checks that it reproduces tests/golden/ byte for byte: Debug and Release, g++ and clang++ must
# not differ in any output.
# With "all" last, the whole tree is built (tests and benchmarks too, under warnings-as-errors).
# Usage: check-debug-build.sh SOURCE_DIR BUILD_DIR [BUILD_TYPE] [CXX] [all]
set -euo pipefail
src=$1
build=$2
type=${3:-Debug}
cxx=${4:-}
whole=${5:-}
compiler=()
[ -z "$cxx" ] || compiler=(-DCMAKE_CXX_COMPILER="$cxx")
if [ "$whole" = all ]; then
  cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="$type" "${compiler[@]}" >/dev/null
  cmake --build "$build" >/dev/null
else
  cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="$type" "${compiler[@]}" -DDQLCS_BUILD_TESTS=OFF \
        -DDQLCS_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$build" --target dqlcs >/dev/null
fi
# Run exactly as tools/regen-golden.sh does (summary.json records the command line), in a
# scratch folder that sees the scenarios through a link, so the golden files are never touched.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ln -s "$(cd "$src" && pwd)/scenarios" "$work/scenarios"
dqlcs=$(cd "$build/tools" && pwd)/dqlcs
status=0
# check LIST [--trajectory]: every scenario of LIST run as regen-golden.sh runs it, and compared.
check() {
  for f in $(cat "$src/tests/golden/$1"); do
    s=$(basename "$f")
    (cd "$work" && "$dqlcs" run "scenarios/$f.toml" --seed 7 ${2:-} --quiet --out "tests/golden/$s" >/dev/null)
    out="$work/tests/golden"
    if ! diff <(ls "$src/tests/golden/$s") <(ls "$out/$s") >/dev/null; then
      echo "$type build ($cxx) writes other files than tests/golden/$s:"
      diff <(ls "$src/tests/golden/$s") <(ls "$out/$s") || true
      status=1
    fi
    for g in "$src"/tests/golden/$s/*; do
      if ! cmp -s "$g" "$out/$s/$(basename "$g")"; then
        echo "$type build ($cxx) differs from $g"
        status=1
      fi
    done
  done
}
check scenarios.txt --trajectory
check groups.txt # group runs have no trajectory yet
[ $status -eq 0 ] && echo "$type build ${cxx:+with $cxx }reproduces every golden file"
exit $status
