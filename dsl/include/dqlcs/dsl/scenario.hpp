#pragma once
// TOML scenarios: text -> plain spec structs carrying source locations (parse) -> a validated,
// read-only ScenarioModel (compile). Errors are values: `path:line:col: error: message`.
// Every key is documented in docs/scenario-reference.md.
#include "dqlcs/core/classifier.hpp"
#include "dqlcs/core/experiment.hpp"
#include "dqlcs/core/monolithic_agent.hpp"
#include "dqlcs/core/qlcs.hpp"
#include "dqlcs/devices/robot_world.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dqlcs::dsl {

struct SourceLoc {
  std::uint32_t line = 0; ///< 1-based; 0 when unknown
  std::uint32_t column = 0;
};

struct Diagnostic {
  std::string file;
  SourceLoc loc;
  std::string message;
  /// "file:line:col: error: message"
  [[nodiscard]] std::string to_string() const;
};

template <class T>
struct Located {
  T value{};
  SourceLoc loc;
};

// ------------------------------------------------------------------ spec (what the file says)

struct ActionSpec {
  Located<std::string> label;
  Located<std::string> command;  ///< "T+", "T-", "R+" or "R-"
  Located<std::string> velocity; ///< four hex digits
};

struct PenaltySpec {
  SourceLoc loc;
  std::string name;
  Located<std::string> sensor;
  std::optional<Located<double>> per_unit;
  std::optional<Located<std::int64_t>> when;
  std::optional<Located<double>> cost;
};

struct GoalClauseSpec {
  SourceLoc loc;
  Located<std::string> sensor;
  std::optional<Located<std::int64_t>> equals, at_least, at_most;
};

struct StartSpec {
  SourceLoc loc;
  std::string name;
  Located<std::pair<std::int64_t, std::int64_t>> trials; ///< first, last (inclusive, 1-based)
  devices::StartPose pose;
};

struct ExpertRuleSpec {
  Located<std::string> condition; ///< over {0,1,#}
  Located<std::string> action;    ///< an action label as the rule tables print it
};

struct ScenarioSpec {
  std::string file;
  Located<std::string> name;
  std::string description;
  std::uint64_t seed = 1;

  devices::WorldMap map;
  devices::RobotDef robot;
  std::vector<SourceLoc> group_locs;
  SourceLoc groups_loc;
  devices::TimingDef timing;

  std::optional<Located<std::vector<ActionSpec>>> rotation, translation;

  Located<std::string> module;
  Located<std::vector<Located<std::string>>> inputs;
  Located<std::vector<Located<std::string>>> action_tables;
  QlcsParams qlcs;
  Located<std::string> rules{"all", {}};

  double estop_cost = 1000.0;
  std::vector<PenaltySpec> penalties;
  Located<std::vector<GoalClauseSpec>> goal;

  Located<std::int64_t> trials{1, {}};
  std::uint32_t max_cycles = 50;
  Located<std::vector<StartSpec>> starts;

  std::string condition_template;
  std::vector<std::pair<Located<std::string>, std::string>> condition_labels;
  std::vector<ExpertRuleSpec> expert;
};

// ------------------------------------------------------------------ model (validated)

struct ScenarioModel {
  std::string file;
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  devices::WorldModel world;
  TaskSpec task;
  QlcsParams qlcs;
  std::string module;       ///< the learning module's name (rules-<module>.csv)
  bool cover = false;       ///< rules = "cover": start empty, cover unseen states
  ExperimentPlan plan;
  std::vector<std::string> input_names;  ///< "middle.range", ... in condition order
  std::string condition_template;        ///< e.g. "goal is {middle.range} units away"
  std::map<std::uint32_t, std::string> condition_labels;
  std::vector<std::pair<Condition, std::uint32_t>> expert; ///< scripted policy: first match wins

  /// "If <condition reading>, <action label>" (Tables 6.3, 6.4).
  [[nodiscard]] std::string interpretation(std::uint32_t state, std::uint32_t action) const;
  /// Sets the seed of the scenario and of its world.
  void set_seed(std::uint64_t s) {
    seed = s;
    world.seed = s;
  }
};

template <class T>
struct Result {
  std::optional<T> value;
  std::vector<Diagnostic> errors;
  [[nodiscard]] bool ok() const { return value.has_value() && errors.empty(); }
};

/// A value set from outside the file, e.g. {"timing.modem_baud", "1200"} (dqlcs timing --vary).
/// The value is read as a TOML integer, float, boolean or else string, then checked like the file's.
struct Override {
  std::string key;   ///< dotted path of tables and the key
  std::string value; ///< its text
};
/// "timing.modem_baud=1200" -> Override; nullopt without '=' or a key.
std::optional<Override> parse_override(std::string_view text);

/// Parse step: syntax, types, ranges and unknown keys (after applying `overrides`).
Result<ScenarioSpec> parse_scenario(std::string_view text, const std::string& file,
                                    const std::vector<Override>& overrides = {});
/// Compile step: names, sizes and consistency; yields the model a run reads.
Result<ScenarioModel> compile_scenario(const ScenarioSpec& spec);
/// Both steps on a text.
Result<ScenarioModel> load_scenario(std::string_view text, const std::string& file,
                                    const std::vector<Override>& overrides = {});
/// Both steps on a file; a missing or unreadable file is an error value too.
Result<ScenarioModel> load_scenario_file(const std::string& path, const std::vector<Override>& overrides = {});

/// Names a sensor "group.kind" resolves to, e.g. "middle.range".
std::optional<SensorRef> resolve_sensor(const devices::RobotDef& robot, std::string_view name);

} // namespace dqlcs::dsl
