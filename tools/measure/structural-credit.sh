#!/bin/sh
# Issue #9's structural credit (§7: "assigning credit or punishment to classifiers that closely
# match the active classifier"; learner.structural_weight, structural_distance), measured as
# FILE@KEY=VALUE variants against the thesis's own settings over the same seeds: the monolithic
# system (one 1024-classifier learner) at weights 0.1, 0.3 and 0.6 within one symbol and at 0.3
# within two; the modular system with it on the combiner only, and on all three modules. One
# `dqlcs compare` table per metric (about 6 minutes at 1-1000 on two cores).
# Usage: tools/measure/structural-credit.sh [DQLCS] [SEEDS]   (defaults: build/release/tools/dqlcs, 1-1000)
set -eu
dqlcs=${1:-build/release/tools/dqlcs}
seeds=${2:-1-1000}
mono=scenarios/thesis/monolithic.toml
modular=scenarios/thesis/seek_goal_modular.toml
for metric in last20 criterion goal_rate; do
  "$dqlcs" compare $mono $mono@learner.structural_weight=0.1 $mono@learner.structural_weight=0.3 \
    $mono@learner.structural_weight=0.6 $mono@learner.structural_weight=0.3@learner.structural_distance=2 \
    --seeds "$seeds" --metric "$metric"
  "$dqlcs" compare $modular $modular@modules.combiner.structural_weight=0.3 \
    $modular@modules.combiner.structural_weight=0.3@modules.approach.structural_weight=0.3@modules.locate.structural_weight=0.3 \
    --seeds "$seeds" --metric "$metric"
done
