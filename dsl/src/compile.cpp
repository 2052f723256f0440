// Compile step: ScenarioSpec -> ScenarioModel. Resolves sensor and module names and action
// labels, checks sizes (action tables fill their bits, conditions fit), the module graph (no
// cycles, one robot-driving root), sessions and trial coverage. The Compiler (compiler.hpp) runs
// its passes in the order run() gives; each concern is a room of its own (compile_*.cpp).
#include "compiler.hpp"

#include "dqlcs/dsl/names.hpp"

#include "dqlcs/core/sensor_packet.hpp"
#include "dqlcs/devices/protocol.hpp"
#include "dqlcs/devices/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dqlcs::dsl::compiling {

/// A name that becomes part of a file name (out/<scenario>/, rules-<module>.csv) must stay one.
void Compiler::check_file_name(const Located<std::string>& name, std::string_view what) {
  if (!is_file_name(name.value))
    d_.error(name.loc, fmt::format("{} {} names output files: use {}", what, quoted(name.value), kFileNameRule));
}

ScenarioModel Compiler::run() {
  ScenarioModel m;
  m.file = s_.file;
  m.includes = s_.includes;
  m.source = s_.source;
  m.overrides = s_.overrides;
  m.effective = s_.effective;
  check_file_name(s_.name, "scenario.name");
  m.name = s_.name.value;
  m.description = s_.description;
  m.seed = s_.seed;
  m.world.map = s_.map;
  m.world.robot = s_.robot;
  m.world.timing = s_.timing;
  m.world.seed = s_.seed;
  check_world();
  check_groups();
  range_bits_ = s_.robot.groups.empty() ? 3 : s_.robot.groups.front().sonar.range_bits;
  tables_.rotation = table(s_.rotation, Axis::rotation, "rotation");
  tables_.translation = table(s_.translation, Axis::translation, "translation");
  modules(m);
  if (d_.count() == 0) graph(m);
  if (d_.count() == 0) sessions(m);
  if (d_.count() == 0) trial_duration(m);
  if (d_.count() == 0) labels(m);
  if (d_.count() == 0) expert(m);
  if (d_.count() == 0) robots(m);
  if (d_.count() == 0) sharing(m);
  if (d_.count() == 0) motion_per_cycle(m);
  add_unsaid(m.warnings, std::move(own_warnings_));
  return m;
}

} // namespace dqlcs::dsl::compiling

namespace dqlcs::dsl {
namespace {

std::optional<SensorKind> kind_of(std::string_view k) {
  if (k == "range") return SensorKind::range;
  if (k == "goal1") return SensorKind::goal1;
  if (k == "goal2") return SensorKind::goal2;
  if (k == "obstacle") return SensorKind::obstacle;
  return std::nullopt;
}

} // namespace

using compiling::Compiler;

std::optional<SensorRef> resolve_sensor(const devices::RobotDef& robot, std::string_view name) {
  const auto dot = name.rfind('.');
  if (dot == std::string_view::npos) return std::nullopt;
  const auto kind = kind_of(name.substr(dot + 1));
  if (!kind) return std::nullopt;
  for (std::size_t i = 0; i < robot.groups.size(); ++i)
    if (robot.groups[i].name == name.substr(0, dot)) return SensorRef{static_cast<std::uint8_t>(i), *kind};
  return std::nullopt;
}

Result<ScenarioModel> compile_scenario(const ScenarioSpec& spec) {
  Result<ScenarioModel> r;
  Compiler c(spec, r.errors);
  ScenarioModel m = c.run();
  if (r.errors.empty()) r.value = std::move(m);
  return r;
}

} // namespace dqlcs::dsl
