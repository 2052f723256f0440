#!/bin/sh
# Issue #10's measurement of Gaff's DLCS (§4.2.1): three robots learning monolithic docking
# (scenarios/examples/gaff_three_robots.toml), with and without sharing classifiers over the
# bus, in one arena or each in a room of its own ([group] arena = "separate"), against one robot
# alone (scenarios/thesis/monolithic.toml: robot a of the group is that robot at the same seed,
# and in a separate arena without sharing it runs exactly as it), and with robot b down for
# trials 31-60 (scenarios/examples/gaff_breakdown.toml).
# 1. Robot a over seeds 1-1000, in the shared arena: alone, the group without sharing
#    (sharing.at_trial_end = false: no bus traffic), the group with sharing; the trials to the
#    criterion (a running mean of 10 trials at 15 cycles), the last 20 trials, the goal rate.
# 2. Robot a over seeds 1-1000, each robot in a separate arena: alone vs sharing. What sharing
#    does, apart from what meeting other robots does.
# 3. Robots b and c over seeds 1-300 (they start elsewhere: no alone-counterpart): the shared
#    arena without sharing vs with sharing, criterion.
# 4. Does one robot down slow the others? Robots a and c over seeds 1-300, gaff_three_robots vs
#    gaff_breakdown: criterion and last 20.
# 5. BBA vs Q in the group (Gaff's system used the bucket brigade; "a later attempt to add
#    Q-learning ... failed to produce significant improvements"): robot a over seeds 1-1000,
#    gaff_three_robots (QLCS) vs gaff_bba (the bucket brigade of bba_monolithic), both sharing.
# 6. The bucket brigade's group over seeds 1-300: without vs with sharing; alone
#    (bba_monolithic) vs the group with sharing.
# 6b. The bucket brigade's merge: replace_if_better takes the strongest of the robots' strengths,
#    so merges bring strength in (summary.json's economy "shared"); average is the control.
# 7. A breakdown in simulated time: robots a and c over seeds 1-300, every robot up vs robot b
#    down from 6000 s to 9000 s of the group's clock (about group trials 31-61 at seed 7; it
#    breaks down in the group trial running at 6000 s).
# About an hour on two cores.
# Usage: tools/measure/gaff.sh [DQLCS] [SEEDS] [SMALL_SEEDS]   (defaults: build/release/tools/dqlcs, 1-1000, 1-300)
set -eu
dqlcs=${1:-build/release/tools/dqlcs}
seeds=${2:-1-1000}
small=${3:-1-300}
g=scenarios/examples/gaff_three_robots.toml
bd=scenarios/examples/gaff_breakdown.toml
alone=scenarios/thesis/monolithic.toml
echo "== 1. robot a: alone, the group without sharing, the group with sharing (seeds $seeds)"
for metric in criterion last20 goal_rate; do
  "$dqlcs" compare "$alone" "$g@sharing.at_trial_end=false" "$g" --seeds "$seeds" --metric "$metric" 2>/dev/null
done
echo "== 2. robot a, each robot in a separate arena: alone vs sharing (seeds $seeds)"
for metric in criterion last20 goal_rate; do
  "$dqlcs" compare "$alone" "$g@group.arena=separate" --seeds "$seeds" --metric "$metric" 2>/dev/null
done
for robot in b c; do
  echo "== 3. robot $robot: the group without sharing vs with sharing (seeds $small)"
  "$dqlcs" compare "$g@sharing.at_trial_end=false@measure.robot=$robot" "$g@measure.robot=$robot" \
    --seeds "$small" --metric criterion 2>/dev/null
done
for robot in a c; do
  echo "== 4. robot $robot: every robot up vs robot b down for trials 31-60 (seeds $small)"
  for metric in criterion last20; do
    "$dqlcs" compare "$g@measure.robot=$robot" "$bd@measure.robot=$robot" --seeds "$small" --metric "$metric" \
      2>/dev/null
  done
done
echo "== 5. robot a: the QLCS group vs the bucket brigade's group, both sharing (seeds $seeds)"
bba=scenarios/examples/gaff_bba.toml
for metric in criterion last20 goal_rate; do
  "$dqlcs" compare "$g" "$bba" --seeds "$seeds" --metric "$metric" 2>/dev/null
done
echo "== 6. robot a, the bucket brigade: alone, the group without sharing, the group with sharing (seeds $small)"
for metric in criterion last20; do
  "$dqlcs" compare scenarios/examples/bba_monolithic.toml "$bba@sharing.at_trial_end=false" "$bba" --seeds "$small" \
    --metric "$metric" 2>/dev/null
done
echo "== 6b. robot a, the bucket brigade's group: merge by replace_if_better (the file) vs average (seeds $small)"
for metric in criterion last20; do
  "$dqlcs" compare "$bba" "$bba@sharing.merge=average" --seeds "$small" --metric "$metric" 2>/dev/null
done
for robot in a c; do
  echo "== 7. robot $robot: every robot up vs robot b down from 6000 s to 9000 s of the group's clock (seeds $small)"
  for metric in criterion last20; do
    "$dqlcs" compare "$g@measure.robot=$robot" \
      "$g@measure.robot=$robot@robots.b.down.from_s=6000@robots.b.down.to_s=9000" --seeds "$small" --metric "$metric" \
      2>/dev/null
  done
done
