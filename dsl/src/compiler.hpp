#pragma once
// The compile step's one Compiler: ScenarioSpec -> ScenarioModel, a pass a concern. Its member
// functions live in rooms (compile.cpp runs the passes; compile_robots, compile_arena,
// compile_modules, compile_costs and compile_sessions each hold one concern). Internal to dsl.
#include "reader.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dqlcs::dsl::compiling {

class Compiler {
public:
  Compiler(const ScenarioSpec& s, std::vector<Diagnostic>& out) : s_(s), out_(out), d_(s.file, out, &s.includes) {}

  // compile.cpp
  void check_file_name(const Located<std::string>& name, std::string_view what);
  ScenarioModel run();

  // compile_robots.cpp
  std::shared_ptr<const ScenarioModel> own_model(const RobotSpec& rs);
  void robots(ScenarioModel& m);
  void unlike_modules(const ScenarioModel& m);
  void sharing(ScenarioModel& m);
  void check_groups();
  void peer_group(ScenarioModel& m);

  // compile_arena.cpp
  void motion_per_cycle(ScenarioModel& m);
  static double detector_view(const ScenarioModel& m, int frequency);
  void check_world();
  void check_start(const devices::StartPose& st, const SourceLoc& at, const std::string& who);
  void check_start(const devices::StartPose& st, const SourceLoc& at, const std::string& who,
                   const devices::RobotDef& robot);
  void trial_duration(const ScenarioModel& m);

  // compile_modules.cpp
  std::optional<SensorRef> sensor(const Located<std::string>& name, std::vector<std::string> also = {});
  void no_module(const Located<std::string>& name, std::string_view where);
  std::optional<ActionTable> table(const std::optional<Located<std::vector<ActionSpec>>>& spec, Axis axis,
                                   std::string_view key);
  std::optional<ActionCodec> codec(const Located<std::vector<Located<std::string>>>& names, const std::string& where);
  void modules(ScenarioModel& m);
  void graph(ScenarioModel& m);
  bool acyclic(const ScenarioModel& m);
  void xcs_bounds(const ModuleDef& d, const ModuleSpec& ms);
  void rule_bounds(const ScenarioModel& m);
  std::optional<std::uint32_t> root(const ScenarioModel& m);
  bool condition_fits(const Located<std::string>& text, std::uint8_t bits, bool allow_hash);
  void labels(ScenarioModel& m);
  void expert(ScenarioModel& m);
  static std::uint32_t raw_bits(const Architecture& a, std::uint32_t u);
  static bool label_matches(std::string_view pattern, std::string_view label);

  // compile_costs.cpp
  CostModel costs(const CostsSpec& c, ScenarioModel& m);
  void estop_outweighs(const CostsSpec& c, const CostModel& model, ScenarioModel& m);
  GoalTest goal(const Located<std::vector<GoalClauseSpec>>& spec);

  // compile_sessions.cpp
  void session(const SessionSpec& ss, const std::string& name, ScenarioModel& m);
  std::optional<std::uint32_t> driving_module(const SessionSpec& ss, const ScenarioModel& m);
  [[nodiscard]] std::vector<bool> active_modules(std::optional<std::uint32_t> driver, const ScenarioModel& m) const;
  std::vector<bool> learners(const SessionSpec& ss, const std::vector<bool>& active, const ScenarioModel& m);
  void delegation(const SessionSpec& ss, std::optional<std::uint32_t> driver, const std::vector<bool>& active,
                  SessionLearning& how, const ScenarioModel& m);
  std::vector<StartBlock> start_blocks(const SessionSpec& ss, std::uint32_t n, ScenarioModel& m);
  void sessions(ScenarioModel& m);

  /// A translation that carries the robot, in one execution cycle, more than this fraction of
  /// the way from a start pose to the nearest object is worth a warning (ours): the learner sees
  /// the world once a cycle, and such a step can run into what it has not yet seen.
  static constexpr double kStepWarning = 0.5;
  std::uint32_t width(SensorRef r) const { return sensor_width(r, range_bits_); }
  const ScenarioSpec& s_;
  std::vector<Diagnostic>& out_;
  Diags d_;
  std::vector<Diagnostic> own_warnings_; ///< the robots' own scenarios' (own_model)
  std::uint8_t range_bits_ = 3;
  std::vector<const CostsSpec*> warned_costs_; ///< the [costs] tables estop_outweighs has looked at
  ActionCodec tables_;                         ///< both declared tables, whichever modules use them
};

} // namespace dqlcs::dsl::compiling
