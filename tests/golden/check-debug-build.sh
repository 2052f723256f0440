#!/usr/bin/env bash
# Builds dqlcs in a separate tree - Debug by default, or another build type and compiler - and
# checks that it reproduces tests/golden/ byte for byte: Debug and Release, g++ and clang++ must
# not differ in any output.
# Usage: check-debug-build.sh SOURCE_DIR BUILD_DIR [BUILD_TYPE] [CXX]
set -euo pipefail
src=$1
build=$2
type=${3:-Debug}
cxx=${4:-}
compiler=()
[ -z "$cxx" ] || compiler=(-DCMAKE_CXX_COMPILER="$cxx")
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="$type" "${compiler[@]}" -DDQLCS_BUILD_TESTS=OFF \
      -DDQLCS_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" --target dqlcs >/dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cd "$src"
status=0
for s in $(cat tests/golden/scenarios.txt); do
  "$build/tools/dqlcs" run "scenarios/thesis/$s.toml" --seed 7 --trajectory --quiet --out "$out/$s" >/dev/null
  if ! diff <(ls "tests/golden/$s") <(ls "$out/$s") >/dev/null; then
    echo "$type build ($cxx) writes other files than tests/golden/$s:"
    diff <(ls "tests/golden/$s") <(ls "$out/$s") || true
    status=1
  fi
  for f in tests/golden/$s/*; do
    if ! cmp -s "$f" "$out/$s/$(basename "$f")"; then
      echo "$type build ($cxx) differs from $f"
      status=1
    fi
  done
done
[ $status -eq 0 ] && echo "$type build ${cxx:+with $cxx }reproduces every golden file"
exit $status
