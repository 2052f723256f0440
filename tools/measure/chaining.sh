#!/bin/sh
# Issue #9's measurement of the triggered chaining operator (§3.7.3) on the robot:
# scenarios/examples/bba_chaining.toml (monolithic docking by the bucket brigade, a board of two,
# chaining = 0.1) against the same economy without it (scenarios/examples/bba_monolithic.toml,
# which a board of two without chaining runs draw for draw alike) and the thesis's QLCS.
# 1. A small search on seeds 1001-1100, none of the comparison's: chaining in {0.01, 0.1, 1}
#    at board_size 2; the median of the last 20 trials' mean cycles. The scenario ships the best.
# 2. The comparison over seeds 1-1000: last 20 trials, the whole curve (auc), the trials to the
#    criterion and the goal rate.
# 3. The control over seeds 1-1000 (chaining_couples = false): the same operator, but C2' is a
#    plain copy of C2 that does not read C1''s message, so that what the coupling does is told
#    from what a copy of a profitable classifier does.
# About 25 minutes on two cores.
# Usage: tools/measure/chaining.sh [DQLCS] [SEEDS]   (defaults: build/release/tools/dqlcs, 1-1000)
set -eu
dqlcs=${1:-build/release/tools/dqlcs}
seeds=${2:-1-1000}
b=scenarios/examples/bba_monolithic.toml@learner.board_size=2
"$dqlcs" compare "$b@learner.chaining=0.01" "$b@learner.chaining=0.1" "$b@learner.chaining=1" \
  --seeds 1001-1100 --metric last20 --bootstrap 1 2>/dev/null | sed -n '1,/^pair/p' | grep -v '^pair'
for metric in last20 auc criterion goal_rate; do
  "$dqlcs" compare scenarios/examples/bba_chaining.toml scenarios/examples/bba_monolithic.toml \
    scenarios/thesis/monolithic.toml --seeds "$seeds" --metric "$metric" 2>/dev/null
done
f=scenarios/examples/bba_chaining.toml
for metric in last20 auc criterion goal_rate; do
  "$dqlcs" compare "$f" "$f@learner.chaining_couples=false" --seeds "$seeds" --metric "$metric" 2>/dev/null
done
