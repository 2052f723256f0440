#!/usr/bin/env bash
# Peak memory (maximum resident set, GNU time) and wall time of `dqlcs sweep --out` over few and
# over many seeds, and their ratio: a sweep streams its runs, so memory must stay flat in the
# number of seeds (target: the many-seed sweep within 10% of the few-seed one).
# Usage: tools/bench/sweep-memory.sh [path/to/dqlcs] [few] [many] [scenario...]
#   defaults: build/release/tools/dqlcs 100 1000 monolithic.toml seek_goal_modular.toml
set -euo pipefail
dqlcs=${1:-build/release/tools/dqlcs}
few=${2:-100}
many=${3:-1000}
shift $(( $# < 3 ? $# : 3 ))
scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=(scenarios/thesis/monolithic.toml scenarios/thesis/seek_goal_modular.toml)
[ -x /usr/bin/time ] || { echo "needs GNU time (Debian: time)"; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
measure() {
  /usr/bin/time -f "%M %e" "$dqlcs" sweep "${scenarios[@]}" --seeds "1-$1" --jobs 2 --out "$out/$1" 2>&1 >/dev/null | tail -1
}
read -r kb_few s_few <<<"$(measure "$few")"
read -r kb_many s_many <<<"$(measure "$many")"
printf '%-6s %10s %8s\n' seeds peak_KB wall_s
printf '%-6s %10s %8s\n' "$few" "$kb_few" "$s_few"
printf '%-6s %10s %8s\n' "$many" "$kb_many" "$s_many"
awk -v a="$kb_few" -v b="$kb_many" 'BEGIN { printf "peak memory ratio %s/%s seeds: %.3f\n", "'"$many"'", "'"$few"'", b / a }'
