#!/usr/bin/env bash
# Peak memory (maximum resident set, GNU time) and wall time of one long `dqlcs run` and
# `dqlcs timing` at few and at many trials, and their ratio. What grows with a run is streamed
# to its files (trials.csv, trajectory.csv, path.csv) or counted as it goes (timing), so memory
# grows only by the 40 bytes a trial's record takes (summary.json and the learning curve are
# computed from them) and, for timing, by the distinct durations of the range-dependent phases.
# Usage: tools/bench/run-memory.sh [path/to/dqlcs] [few] [many] [scenario]
#   defaults: build/release/tools/dqlcs 20000 200000 scenarios/thesis/approach_goal.toml
set -euo pipefail
dqlcs=${1:-build/release/tools/dqlcs}
few=${2:-20000}
many=${3:-200000}
scenario=${4:-scenarios/thesis/approach_goal.toml}
[ -x /usr/bin/time ] || { echo "needs GNU time (Debian: time)"; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
measure() { # trials, then the command's arguments
  local n=$1
  shift
  /usr/bin/time -f "%M %e" "$dqlcs" "$@" 2>&1 >/dev/null | tail -1
}
printf '%-46s %8s %10s %8s %8s %10s %8s %7s\n' command trials peak_KB wall_s trials peak_KB wall_s ratio
row() { # label, then the command's arguments with TRIALS for the trial count
  local label=$1
  shift
  read -r kb_few s_few <<<"$(measure "$few" "${@//TRIALS/$few}")"
  read -r kb_many s_many <<<"$(measure "$many" "${@//TRIALS/$many}")"
  awk -v l="$label" -v f="$few" -v a="$kb_few" -v sa="$s_few" -v m="$many" -v b="$kb_many" -v sb="$s_many" \
    'BEGIN { printf "%-46s %8s %10s %8s %10s %8s %7.2f\n", l, f, a, sa, m, b, sb, b / a }'
}
row "run" run "$scenario" --trials TRIALS --out "$out/run" -q
row "run --trajectory --path" run "$scenario" --trials TRIALS --trajectory --path --out "$out/all" -q
row "run --trajectory --path --checkpoint-every 1000" run "$scenario" --trials TRIALS --trajectory --path \
  --checkpoint-every 1000 --out "$out/ckpt" -q
row "timing" timing "$scenario" --set trials.count=TRIALS --format json
