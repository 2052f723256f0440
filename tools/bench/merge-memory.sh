#!/usr/bin/env bash
# Peak memory (maximum resident set, GNU time) and wall time of `dqlcs merge` over the two shards
# of a sweep of few and of many seeds, and their ratio: merge reads one run at a time, so its
# memory must stay flat in the number of runs.
# Usage: tools/bench/merge-memory.sh [path/to/dqlcs] [few] [many] [scenario]
#   defaults: build/release/tools/dqlcs 100 2000 scenarios/thesis/approach_goal.toml
set -euo pipefail
dqlcs=${1:-build/release/tools/dqlcs}
few=${2:-100}
many=${3:-2000}
scenario=${4:-scenarios/thesis/approach_goal.toml}
[ -x /usr/bin/time ] || { echo "needs GNU time (Debian: time)"; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
measure() {
  for i in 0 1; do "$dqlcs" sweep "$scenario" --seeds "1-$1" --shard "$i/2" --out "$out/$1-$i" >/dev/null; done
  /usr/bin/time -f "%M %e" "$dqlcs" merge "$out/$1-0" "$out/$1-1" --out "$out/merged-$1" 2>&1 >/dev/null | tail -1
}
read -r kb_few s_few <<<"$(measure "$few")"
read -r kb_many s_many <<<"$(measure "$many")"
printf '%-6s %10s %8s\n' runs peak_KB wall_s
printf '%-6s %10s %8s\n' "$few" "$kb_few" "$s_few"
printf '%-6s %10s %8s\n' "$many" "$kb_many" "$s_many"
awk -v a="$kb_few" -v b="$kb_many" 'BEGIN { printf "peak memory ratio %s/%s runs: %.3f\n", "'"$many"'", "'"$few"'", b / a }'
