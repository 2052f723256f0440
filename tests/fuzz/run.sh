#!/usr/bin/env bash
# Fuzzes the scenario loader for SECONDS (default 60) from a corpus of every shipped scenario and
# every input that ever failed (tests/fuzz/regressions/). A crash writes the input to
# build/fuzz/crash-* and exits non-zero: add that file to tests/fuzz/regressions/ once fixed.
# The seed is fixed (FUZZ_SEED, default 1) so that CI fuzzes the same inputs on every machine.
# Usage: tests/fuzz/run.sh [SECONDS]   (after: cmake --preset fuzz && cmake --build --preset fuzz)
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
corpus=$(mktemp -d)
trap 'rm -rf "$corpus"' EXIT
find scenarios -name '*.toml' -exec cp {} "$corpus/" \;
cd build/fuzz # crash files land here, and relative includes resolve here
./tests/fuzz/scenario_fuzz -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
  -print_final_stats=1 "$corpus" ../../tests/fuzz/regressions
