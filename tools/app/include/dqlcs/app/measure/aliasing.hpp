#pragma once
// What a combiner's conditions stand for (§5.3.1, §7): a thinker's message is its chosen action
// string, so one combiner condition may stand for several raw sensor states — states the combiner
// cannot tell apart. Measured over the final session of a run whose driving module reads other
// modules, from the learner updates (each credits one decision, made in `condition`, from the raw
// sensor bits `sensors`).
#include "dqlcs/app/measure/sweep.hpp"

#include "dqlcs/dsl/scenario.hpp"

#include <string>
#include <vector>

namespace dqlcs::app {

/// The probe's columns (seeds.csv `probe.<name>`; lower is better for the first, higher for the others):
///   aliased_decisions: the share of the final session's last `last` trials' driver decisions made
///     in a condition that stood, somewhere in the final session, for two or more raw states;
///   raw_states: distinct raw sensor states the driver decided in during the final session;
///   conditions: distinct driver conditions they fell into.
inline const std::vector<std::string> kAliasingColumns = {"aliased_decisions", "raw_states", "conditions"};
/// With an [expert] (what the driver should do in each raw state), two more:
///   conflicted_decisions: the share of those late decisions made in a condition that stood, in the
///     final session, for two raw states whose allowed actions have none in common (states no
///     expert rule matches are left out): aliasing that costs, as opposed to harmless merging;
///   expert_agreement: of the late decisions in raw states the expert covers, the share whose
///     action it allows.
inline const std::vector<std::string> kExpertColumns = {"conflicted_decisions", "expert_agreement"};

/// What an aliasing column means, for compare's heading; empty for another name.
std::string aliasing_meaning(const std::string& column);

/// For a scenario whose final session's driving module reads other modules: the probe; else a
/// spec without names (no columns).
ProbeSpec aliasing_probe(const dsl::ScenarioModel& m, std::uint32_t last);

} // namespace dqlcs::app
