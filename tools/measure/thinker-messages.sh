#!/bin/sh
# Issue #8's measurement of what a thinker tells the combiner: the modular system of
# seek_goal_modular.toml with each way a frozen thinker breaks ties (sessions.seek.frozen_ties)
# and with the locate thinker's, or both thinkers', message widened to action and condition
# (modules.<thinker>.message), against the monolithic and holistic systems, on every metric over
# the same seeds; then fine-tuning the whole hierarchy with and without delegation. The two
# choices worth keeping are example files (scenarios/examples/modular_unused_strings.toml,
# modular_locate_message.toml); the others are FILE@KEY=VALUE variants. Prints one `dqlcs
# compare` table per metric (about 10 minutes at 1-1000 on two cores).
# Usage: tools/measure/thinker-messages.sh [DQLCS] [SEEDS]   (defaults: build/release/tools/dqlcs, 1-1000)
set -eu
dqlcs=${1:-build/release/tools/dqlcs}
seeds=${2:-1-1000}
modular=scenarios/thesis/seek_goal_modular.toml
variants="$modular $modular@sessions.seek.frozen_ties=fixed_random scenarios/examples/modular_unused_strings.toml
  scenarios/examples/modular_locate_message.toml
  $modular@modules.locate.message=action_and_condition@modules.approach.message=action_and_condition"
for metric in last20 auc criterion goal_rate relapse; do
  "$dqlcs" compare $variants scenarios/thesis/monolithic.toml scenarios/thesis/holistic.toml --seeds "$seeds" \
    --metric "$metric"
  echo
done
# Fine-tuning the hierarchy: the thinkers learn on in the seek session, without and with delegation.
learn='@sessions.seek.learn=["combiner","approach","locate"]'
for metric in last20 auc criterion goal_rate relapse; do
  "$dqlcs" compare "$modular$learn" "$modular$learn@sessions.seek.delegate=0.1" \
    "$modular$learn@sessions.seek.delegate=0.3" "$modular" scenarios/thesis/monolithic.toml --seeds "$seeds" \
    --metric "$metric"
  echo
done
# The combiner's aliasing exists for the modular variants only; the last two columns judge it by
# seek_goal_modular.toml's [expert] (the rotation each raw state needs).
for probe in probe.aliased_decisions probe.conditions probe.conflicted_decisions probe.expert_agreement; do
  "$dqlcs" compare $variants --seeds "$seeds" --metric "$probe"
  echo
done
