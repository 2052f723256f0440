#!/bin/sh
# Issue #9's measurement of the thesis's first conclusion (§7: "Q-learning is an acceptable
# alternative to the BBA as the apportionment of credit component"): each thesis task learnt by
# its QLCS (scenarios/thesis/*.toml, as shipped) and by Holland's bucket brigade at the point
# tools/measure/bba-search.sh chose on seeds 1001-1100 (scenarios/examples/bba_*.toml), and at
# the bucket brigade's defaults, over the same seeds: final performance (last 20 trials' mean
# cycles), learning speed (the whole curve's mean cycles, auc; and the trials until the running
# mean of 10 falls to 15 cycles, which approach and locate reach by trial 10 either way) and the
# goal rate. One `dqlcs compare` table per task and metric (about 10 minutes at 1-1000 on two cores).
# Usage: tools/measure/bba-vs-q.sh [DQLCS] [SEEDS]   (defaults: build/release/tools/dqlcs, 1-1000)
set -eu
dqlcs=${1:-build/release/tools/dqlcs}
seeds=${2:-1-1000}
for task in approach_goal locate_goal monolithic; do
  q=scenarios/thesis/$task.toml
  for metric in last20 auc criterion goal_rate; do
    "$dqlcs" compare "$q" "scenarios/examples/bba_$task.toml" "$q@learner.learner=bba" \
      --seeds "$seeds" --metric "$metric" 2>/dev/null
  done
done
