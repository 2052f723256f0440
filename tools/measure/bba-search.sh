#!/bin/sh
# Issue #9's parameter search for Holland's bucket brigade on the robot (learner = "bba"): a small
# grid, run on seeds that the comparison (tools/measure/bba-vs-q.sh, seeds 1-1000) does not use,
# so that choosing the best point does not flatter it there. Grid: bid b of eq. 3.3 in
# {0.05, 0.1, 0.2, 0.4}; goal_payoff in {100, 1000}; payoff_offset K of payoff = K − cost in
# {0, 50}; bid_tax (which discounts, as γ does: S = (R + b·S')/(b + tax)) in {0, 0.05};
# environment_suppliers (§3.6.2's chain through the world, or §3.4's supplier 0) both ways: 64
# points, on the approach, locate and monolithic tasks. Each point's median of the metric over
# the seeds is printed per task, with the Q-learner's first, in the order of the sum of a point's
# three ranks; then each task's best point: the lowest median there, ties broken by that sum.
# scenarios/examples/bba_<task>.toml take their task's best point. The best sum of ranks is not
# used: the point it picks is approach's best and 2.3 cycles behind monolithic's best there.
# Every point with environment_suppliers = false, which pays a rule for its own step only,
# fails the monolithic task (its median seed times out in all of the last 20 trials) and does
# worse than the chained points on approach and locate. About 15 minutes on two cores.
# Usage: tools/measure/bba-search.sh [DQLCS] [SEEDS] [METRIC]   (defaults: build/release/tools/dqlcs, 1001-1100, last20)
set -eu
dqlcs=${1:-build/release/tools/dqlcs}
seeds=${2:-1001-1100}
metric=${3:-last20}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for task in approach_goal locate_goal monolithic; do
  file=scenarios/thesis/$task.toml
  set -- "$file"
  for bid in 0.05 0.1 0.2 0.4; do
    for goal in 100 1000; do
      for offset in 0 50; do
        for tax in 0 0.05; do
          for env in true false; do
            set -- "$@" "$file@learner.learner=bba@learner.bid=$bid@learner.goal_payoff=$goal@learner.payoff_offset=$offset@learner.bid_tax=$tax@learner.environment_suppliers=$env"
          done
        done
      done
    done
  done
  # Only the rows of the Q-learner against each point are read: the medians of both.
  "$dqlcs" compare "$@" --seeds "$seeds" --metric "$metric" --bootstrap 1 --format csv 2>/dev/null |
    awk -F, -v task="$task" 'NR > 1 && $2 == task { if (!q) { print task ",qlcs," $6; q = 1 } print task "," $3 "," $7 }' \
      >"$tmp/$task.csv"
done
# The point's name without its task: "learner-bba-bid-0_1-…".
cat "$tmp"/*.csv | awk -F, '
  { point = $2; sub("^[a-z_]*-", "", point); if ($2 == "qlcs") point = "qlcs"; med[$1 "," point] = $3; points[point] = 1; tasks[$1] = 1 }
  END {
    for (t in tasks) {
      n = 0
      for (p in points) if (p != "qlcs") { v[++n] = med[t "," p]; name[n] = p }
      for (i = 1; i <= n; ++i) { r = 1; for (j = 1; j <= n; ++j) if (v[j] < v[i]) ++r; rank[t "," name[i]] = r }
    }
    printf "%-90s %9s %9s %9s %5s\n", "point", "approach", "locate", "mono", "ranks"
    printf "%-90s %9.2f %9.2f %9.2f\n", "qlcs (the thesis scenario as it is)", med["approach_goal,qlcs"], med["locate_goal,qlcs"], med["monolithic,qlcs"]
    for (p in points) if (p != "qlcs") {
      s = rank["approach_goal," p] + rank["locate_goal," p] + rank["monolithic," p]
      sum[p] = s
      printf "%-90s %9.2f %9.2f %9.2f %5d\n", p, med["approach_goal," p], med["locate_goal," p], med["monolithic," p], s | "sort -k5,5n -k2,2n"
    }
    close("sort -k5,5n -k2,2n")
    print ""
    split("approach_goal locate_goal monolithic", order, " ")
    for (k = 1; k <= 3; ++k) {
      t = order[k]
      best = ""
      for (p in points) if (p != "qlcs")
        if (best == "" || med[t "," p] < med[t "," best] || (med[t "," p] == med[t "," best] && (sum[p] < sum[best] || (sum[p] == sum[best] && p < best)))) best = p
      printf "best for %-14s %s (%.2f; the QLCS %.2f)\n", t ":", best, med[t "," best], med[t ",qlcs"]
    }
  }'
