#pragma once
// The parse step's sections, one room a concern (scenario.cpp's read_document walks them):
// each reads its tables into the ScenarioSpec, reporting through the TableReader. Internal to dsl.
#include "reader.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dqlcs::dsl::sections {

// scenario_devices.cpp
/// [world]: beacons, circles and walls (the room).
void read_world(TableReader& r, ScenarioSpec& s);
/// [robot]: the base, the E-stop and the sensor groups.
void read_robot(TableReader& r, ScenarioSpec& s);
/// [timing]: the execution cycle's phases, the modem and its faults (§5.3).
void read_timing(TableReader& r, devices::TimingDef& t);
/// [bus]: the classifier bus between robots.
void read_bus(TableReader& r, devices::BusDef& b);

// scenario_learners.cpp
/// [actions].rotation or .translation: an action table, or nullopt when the key is absent.
std::optional<Located<std::vector<ActionSpec>>> read_action_table(TableReader& r, std::string_view key);
/// [labels] (or a module's labels): names for a module's condition values.
void read_labels(TableReader& r, ModuleSpec& m);
/// [learner] (in_modules false) or one entry of [[modules]], with its learner kind's keys.
void read_module(TableReader& r, ModuleSpec& m, bool in_modules);
/// [architecture]: dol or peer, and the peers.
void read_architecture(TableReader& r, ScenarioSpec& s);
/// [expert]: rules given by hand.
void read_expert(TableReader& r, ScenarioSpec& s);
/// A module's table `base` without the keys of its old learner kind when `over` names another.
void drop_other_kind(toml::table& base, const toml::table& over);

// scenario_sessions.cpp
/// [costs] (Table 6.1): the terms of a trial's cost.
CostsSpec read_costs(TableReader& r);
/// [goal]: the clauses that end a trial at the goal.
Located<std::vector<GoalClauseSpec>> read_goal(TableReader& r);
/// The starts of [trials] or a session.
void read_starts(TableReader& r, Located<std::vector<StartSpec>>& starts);
/// [sharing]: when and how robots share classifiers (§4.2.1).
void read_sharing(TableReader& r, devices::SharingDef& d);
/// [[robots]]: a group's robots, each with its starts and tables of its own.
void read_robots(TableReader& top, ScenarioSpec& s);
/// A trial count (1 to 10^7) at `key`.
void read_trial_count(TableReader& r, std::string_view key, Located<std::int64_t>& count);
/// max_cycles: a trial's cycle limit.
void read_max_cycles(TableReader& r, std::uint32_t& max_cycles);
/// One entry of [[sessions]].
void read_session(TableReader& r, SessionSpec& s);

// scenario_document.cpp
/// The scenario's document: `text` parsed, its includes merged, `overrides` applied; nullopt
/// (with the errors) when one of those fails.
std::optional<toml::table> build_document(std::string_view text, const std::string& file,
                                          const std::vector<Override>& overrides, std::vector<IncludedFile>& includes,
                                          std::vector<Diagnostic>& errors);
/// Robot `index` of [[robots]] as a scenario of its own, cut from a fresh copy of the document.
void own_document(toml::table& doc, std::size_t index, Diags& d);

} // namespace dqlcs::dsl::sections
