#!/usr/bin/env bash
# Medians of five runs of the hold pattern in dqlcs's scheduler, a bare binary heap and SystemC,
# for 16, 1024 and 65536 pending events, with the ratios to dqlcs. Needs libsystemc-dev (then
# CMake builds dqlcs_bench_systemc).
# Usage: tools/bench/hold-vs-systemc.sh [path/to/dqlcs_bench_systemc] [events]
set -euo pipefail
bin=${1:-build/release/tools/dqlcs_bench_systemc}
events=${2:-2000000}
export SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1
median() { sort -g | sed -n 3p; } # the third of five
printf '%-8s %12s %12s %12s %12s %14s\n' pending dqlcs_ns heap_ns systemc_ns heap/dqlcs systemc/dqlcs
for n in 16 1024 65536; do
  runs=$(for r in 1 2 3 4 5; do "$bin" "$n" "$events"; done | grep '^pending=')
  d=$(sed -E 's/.*dqlcs_ns=([0-9.]+).*/\1/' <<<"$runs" | median)
  h=$(sed -E 's/.*heap_ns=([0-9.]+).*/\1/' <<<"$runs" | median)
  s=$(sed -E 's/.*systemc_ns=([0-9.]+).*/\1/' <<<"$runs" | median)
  awk -v n="$n" -v d="$d" -v h="$h" -v s="$s" 'BEGIN { printf "%-8s %12.2f %12.2f %12.2f %12.2f %14.2f\n", n, d, h, s, h/d, s/d }'
done
