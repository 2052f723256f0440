#!/bin/sh
# Issue #9's measurement of rule discovery for the QLCS on scenarios/examples/full_sensors_ga.toml
# (monolithic docking on all 21 sensor bits, where every rule would be 33 554 432 classifiers).
# 1. A small search on seeds 1001-1020, none of the comparison's: ga_period in {5, 25} and
#    mutation in {0.02, 0.05} at the scenario's cover_hash (0.33) and capacity (2000); the
#    median of the last 100 trials' mean cycles at each point. The scenario ships the best
#    (ga_period 25, mutation 0.05).
# 2. The comparison over seeds 1-300 on the last 100 trials: the scenario as shipped against
#    the same list without the genetic step (ga_period = 0: covering alone, with '#'), and
#    against exact covering on an unbounded list (cover_hash = 0, capacity = 0: rules = "cover"
#    as the other scenarios have it, which keeps every state it meets, about 7000 classifiers
#    here); then exact covering within the bound, with and without the genetic step; then the
#    goal rate of the shipped scenario against the unbounded exact list.
# About 35 minutes on two cores.
# Usage: tools/measure/discovery.sh [DQLCS] [SEEDS]   (defaults: build/release/tools/dqlcs, 1-300)
set -eu
dqlcs=${1:-build/release/tools/dqlcs}
seeds=${2:-1-300}
f=scenarios/examples/full_sensors_ga.toml
exact="$f@learner.ga_period=0@learner.cover_hash=0@learner.capacity=0"
"$dqlcs" compare "$f@learner.ga_period=5@learner.mutation=0.02" "$f@learner.ga_period=5@learner.mutation=0.05" \
  "$f@learner.ga_period=25@learner.mutation=0.02" "$f@learner.ga_period=25@learner.mutation=0.05" \
  --seeds 1001-1020 --metric last100 --bootstrap 1 2>/dev/null | sed -n '1,/^pair/p' | grep -v '^pair'
"$dqlcs" compare "$f" "$f@learner.ga_period=0" "$exact" --seeds "$seeds" --metric last100 2>/dev/null
"$dqlcs" compare "$f" "$f@learner.cover_hash=0" "$f@learner.cover_hash=0@learner.ga_period=0" \
  --seeds "$seeds" --metric last100 2>/dev/null
"$dqlcs" compare "$f" "$exact" --seeds "$seeds" --metric goal_rate 2>/dev/null
